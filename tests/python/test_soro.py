"""The soro Python package (docs/python.md): loading with the CLI's diagnostics, runs that write
what `soro run` writes, the state as numpy arrays, and clear exceptions for bad input."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import soro

SORO_BIN = os.environ.get("SORO_BIN", "soro")

# A small dynamic cantilever (GridMesh, corotational, a tip load) with a WriteState.
BEAM = """<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <GridMesh name="grid" max="40 10 10" n="4 1 1"/>
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.004"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint name="fixed" indices="@clamp.indices"/>
        <BoxROI name="tip" box="39.999 -1 -1 41 11 11"/>
        <ConstantForceField name="load" indices="@tip.indices" totalForce="0 0 -5"/>
        <EulerImplicitSolver name="solver" rayleighMass="0.1" rayleighStiffness="0.01"/>
        <WriteState name="state" filename="state.csv"/>
    </Node>
</Node>
"""


@pytest.fixture
def beam(tmp_path):
    path = tmp_path / "beam.xml"
    path.write_text(BEAM)
    return path


def test_a_python_run_writes_what_soro_run_writes(beam, tmp_path):
    # The same scene, overrides and samples: byte-identical output files.
    cli = tmp_path / "cli"
    subprocess.run([SORO_BIN, "run", str(beam), "--samples", "30", "--set", "Beam/fem.youngModulus=120",
                    "--output", str(cli), "--quiet"], check=True)
    sim = soro.Simulation(soro.load(str(beam), set={"Beam/fem.youngModulus": 120}))
    summary = sim.run(samples=30, output=str(tmp_path / "py"))
    assert summary["samples"] == 30
    assert (tmp_path / "py" / "state.csv").read_bytes() == (cli / "state.csv").read_bytes()


def test_time_sample_reset_and_the_state_as_arrays(beam, tmp_path):
    scene = soro.load(str(beam))
    assert scene.name == "beam" and scene.dt == 0.01
    sim = soro.Simulation(scene)
    rest = sim.positions("Beam/dofs")
    assert rest.shape == ((4 + 1) * (1 + 1) * (1 + 1), 3) and rest.dtype == np.float64
    assert sim.time == 0 and sim.sample == 0
    sim.run(samples=25, output=str(tmp_path / "out"))
    assert sim.sample == 25 and sim.time == pytest.approx(0.25)
    # The arrays are the last row block of the WriteState file (its own record of the state).
    rows = np.loadtxt(tmp_path / "out" / "state.csv", delimiter=",", skiprows=1)
    last = rows[rows[:, 0] == 25]
    np.testing.assert_array_equal(sim.positions("Beam/dofs"), last[:, 3:6])
    assert sim.positions("Beam/dofs")[:, 2].min() < -0.1  # the tip went down
    assert np.abs(sim.velocities("Beam/dofs")).max() > 0
    sim.reset()
    assert sim.time == 0
    np.testing.assert_array_equal(sim.positions("Beam/dofs"), rest)


def test_the_state_arrays_are_read_only_views_that_keep_their_sample(beam, tmp_path):
    # No copy: two reads at one sample view the same memory, owned by soro (the array's base).
    # A view held across samples keeps its sample's values (soro writes the next samples into a
    # new State while one is viewed), and outlives the run, the Simulation and the Scene.
    import gc

    sim = soro.Simulation(soro.load(str(beam)))
    sim.step(5, output=str(tmp_path / "out"))
    x, again, v = sim.positions("Beam/dofs"), sim.positions("Beam/dofs"), sim.velocities("Beam/dofs")
    assert np.shares_memory(x, again) and not x.flags.owndata and x.base is not None
    assert not x.flags.writeable and not v.flags.writeable and x.flags.c_contiguous
    with pytest.raises(ValueError, match="read-only"):
        x[0, 0] = 1.0
    x_kept, v_kept = x.copy(), v.copy()
    sim.step(5)
    now = sim.positions("Beam/dofs")
    assert not np.shares_memory(now, x) and np.abs(now - x).max() > 1e-3  # the beam moved on
    np.testing.assert_array_equal(x, x_kept)
    np.testing.assert_array_equal(v, v_kept)
    sim.finish()
    sim.reset()
    del sim, again, now
    gc.collect()
    np.testing.assert_array_equal(x, x_kept)
    np.testing.assert_array_equal(v, v_kept)


def test_scene_errors_carry_the_file_line_and_column_of_soro_check(beam):
    # A misspelt attribute: the exception's fields are those of the CLI's first line.
    bad = beam.with_name("bad.xml")
    bad.write_text(BEAM.replace('youngModulus="150"', 'youngModulos="150"'))
    cli = subprocess.run([SORO_BIN, "check", str(bad)], capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(soro.SceneError) as caught:
        soro.load(str(bad))
    e = caught.value
    assert cli.stderr.splitlines()[0] == f"{e.file}:{e.line}:{e.column}: error: {e.message}"
    assert e.file == str(bad) and e.line == 6 and "youngModulos" in e.message
    assert e.diagnostics[0] == str(e)


def test_bad_overrides_and_paths_raise_clear_exceptions(beam, tmp_path):
    with pytest.raises(soro.SceneError, match=r"attribute 'youngModulus': expected a number, got 'abc'") as caught:
        soro.load(str(beam), set={"Beam/fem.youngModulus": "abc"})
    assert caught.value.file == "set['Beam/fem.youngModulus']"
    with pytest.raises(soro.SceneError, match="no such file|not found"):
        soro.load(str(tmp_path / "missing.xml"))
    with pytest.raises(TypeError, match="attribute paths"):
        soro.load(str(beam), set={3: "1"})
    sim = soro.Simulation(soro.load(str(beam)))
    with pytest.raises(KeyError, match="no component 'Beam/nope'"):
        sim.positions("Beam/nope")
    with pytest.raises(TypeError, match="is a TetrahedronFEMForceField, not a MechanicalObject"):
        sim.positions("Beam/fem")
    for bad in ({"samples": 0}, {"duration": float("nan")}, {"duration": 1.0, "samples": 3}):
        with pytest.raises(ValueError):
            sim.run(output=str(tmp_path / "out"), **bad)


def test_a_failing_sample_raises_run_error_with_the_cli_message(beam, tmp_path):
    # A linear beam under a load far beyond what it can carry: an element inverts.
    scene = soro.load(str(beam), set={"Beam/fem.method": "small", "Beam/load.totalForce": "0 0 -1e6"})
    sim = soro.Simulation(scene)
    with pytest.raises(soro.RunError, match=r"is inverted in the solved state.*last good state \(sample \d+"):
        sim.run(samples=20, output=str(tmp_path / "out"))
    assert isinstance(soro.RunError("x"), RuntimeError)


def test_the_constraint_space_is_what_the_constraint_monitor_records(tmp_path):
    # The soro Diamond (scenes/diamond/diamond_effector.xml: four cables, an effector, a
    # ConstraintMonitor): the arrays at the last sample against the monitor's JSON line for it.
    import json

    scene = soro.load(str(pathlib.Path(os.environ["SORO_SOURCE_DIR"]) / "scenes" / "diamond" / "diamond_effector.xml"))
    sim = soro.Simulation(scene)
    with pytest.raises(ValueError, match="has no constraint space yet"):
        sim.constraint_space("Diamond/constraints")
    with pytest.raises(TypeError, match="not a ConstraintSolver"):
        sim.constraint_space("Diamond/dofs")
    sim.run(samples=5, output=str(tmp_path / "out"))
    c = sim.constraint_space("Diamond/constraints")
    record = [json.loads(line) for line in open(tmp_path / "out" / "constraints.jsonl")][-1]
    assert c["sample"] == record["sample"] == 5
    assert [path.rsplit("/", 1)[1] for path in c["actuators"]] == list(record["actuators"])  # the monitor: names where unique
    np.testing.assert_array_equal(c["W_aa"], np.array(record["W_aa"]))
    np.testing.assert_array_equal(c["W_ea"], np.array(record["W_ea"]))
    np.testing.assert_array_equal(c["lambda"], [a["lambda"] for a in record["actuators"].values()])
    np.testing.assert_array_equal(c["delta_a"], [a["delta"] for a in record["actuators"].values()])
    np.testing.assert_array_equal(c["cable_length"], [a["length"] for a in record["actuators"].values()])
    np.testing.assert_array_equal(c["delta_e"], np.concatenate([np.array(v) for v in record["effectors"].values()]))
    np.testing.assert_array_equal(c["J"], np.array(record["J"]))
    np.testing.assert_array_equal(c["singular_values_W_ea"], record["singular_values_W_ea"])
    # J against numpy: W_ea W_aa^-1 (W_aa is well conditioned here), and its singular values.
    np.testing.assert_allclose(c["J"], c["W_ea"] @ np.linalg.inv(c["W_aa"]), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(c["singular_values_J"], np.linalg.svd(c["J"], compute_uv=False), rtol=1e-12)


def test_the_constraint_space_arrays_are_views_that_keep_their_sample(tmp_path):
    # The Diamond's constraint space read twice at one sample: the same memory (no copy), read-only,
    # W in Eigen's column-major order. Held while the run goes on and after reset(), the arrays
    # keep the values of their sample, those the ConstraintMonitor wrote for it.
    import json

    sim = soro.Simulation(soro.load(str(pathlib.Path(os.environ["SORO_SOURCE_DIR"]) / "scenes" / "diamond" / "diamond_effector.xml")))
    sim.step(3, output=str(tmp_path / "out"))
    c, again = sim.constraint_space("Diamond/constraints"), sim.constraint_space("Diamond/constraints")
    for key in ("W_aa", "W_ea", "delta_a_free", "delta_e_free", "delta_a", "delta_e", "lambda", "cable_length", "effector_goal"):
        assert np.shares_memory(c[key], again[key]) and not c[key].flags.writeable and not c[key].flags.owndata, key
    assert c["W_ea"].flags.f_contiguous and c["W_ea"].shape == (3, 4)
    assert not c["J"].flags.writeable
    kept = {key: np.array(c[key]) for key in ("W_ea", "W_aa", "lambda", "delta_e")}
    sim.step(4)
    now = sim.constraint_space("Diamond/constraints")
    assert now["sample"] == 7 and not np.shares_memory(now["W_ea"], c["W_ea"])
    sim.finish()
    sim.reset()
    del sim, again, now
    record = [json.loads(line) for line in open(tmp_path / "out" / "constraints.jsonl")]
    at3 = next(r for r in record if r["sample"] == 3)
    assert record[-1]["sample"] == 7 and record[-1]["W_ea"] != at3["W_ea"]  # the space changed after sample 3
    np.testing.assert_array_equal(c["W_ea"], np.array(at3["W_ea"]))
    np.testing.assert_array_equal(c["W_aa"], np.array(at3["W_aa"]))
    for key, value in kept.items():
        np.testing.assert_array_equal(c[key], value)


def test_set_command_is_the_cables_own_value(tmp_path):
    # The Diamond's north cable at 3 mm set from Python, against the scene with value="3": the
    # same run, byte for byte (monitor and state files).
    path = str(pathlib.Path(os.environ["SORO_SOURCE_DIR"]) / "scenes" / "diamond" / "diamond_effector.xml")
    by_attribute = soro.Simulation(soro.load(path, set={"Diamond/North/north.value": 3}))
    by_attribute.run(samples=4, output=str(tmp_path / "attribute"))
    sim = soro.Simulation(soro.load(path))
    sim.set_command("Diamond/North/north", displacement=3.0)
    sim.run(samples=4, output=str(tmp_path / "python"))
    for name in ("constraints.jsonl", "diamond_effector.csv"):
        assert (tmp_path / "python" / name).read_bytes() == (tmp_path / "attribute" / name).read_bytes(), name
    # The scene's own command (20 mm, 1 mm per sample) gives another run.
    sim.reset()
    sim.clear_commands()
    sim.run(samples=4, output=str(tmp_path / "scene"))
    assert (tmp_path / "scene" / "constraints.jsonl").read_bytes() != (tmp_path / "python" / "constraints.jsonl").read_bytes()
    # Bad commands: named errors, and nothing is set.
    with pytest.raises(ValueError, match=r"the displacement for CableConstraint 'north' is not finite \(nan mm\)"):
        sim.set_command("Diamond/North/north", displacement=float("nan"))
    with pytest.raises(ValueError, match="exactly one"):
        sim.set_command("Diamond/North/north", displacement=1.0, force=2.0)
    with pytest.raises(TypeError, match="not a CableConstraint, CableActuator or SurfacePressureConstraint"):
        sim.set_command("Diamond/fem", force=1.0)
    with pytest.raises(KeyError):
        sim.set_command("Diamond/North/nope", force=1.0)


# A cantilever with a tetrahedral chamber (normals out of the air) under a pressure.
CAVITY_BEAM = """<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <GridMesh name="grid" max="100 10 10" n="10 2 2"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="150" poissonRatio="0.45"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <StaticSolver/>
        <ConstraintSolver name="constraints"/>
        <Node name="Cavity">
            <MechanicalObject name="points" position="50 4 4  52 4 4  50 6 4  50 4 7"/>
            <SurfacePressureConstraint name="cavity" triangles="0 2 1  0 1 3  0 3 2  1 2 3" value="0"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
"""


def test_set_command_drives_a_cavity_in_its_units(tmp_path):
    # A pressure set from Python is the cavity's lambda (kPa); the messages give the cavity's units.
    path = tmp_path / "cavity.xml"
    path.write_text(CAVITY_BEAM)
    sim = soro.Simulation(soro.load(str(path)))
    sim.set_command("Beam/Cavity/cavity", force=2.0)
    sim.run(samples=1, output=str(tmp_path / "out"))
    c = sim.constraint_space("Beam/constraints")
    assert c["lambda"][0] == 2.0
    assert c["delta_a"][0] > 0  # the chamber grew
    with pytest.raises(ValueError, match=r"give displacement \(mm3\) or force \(kPa\) for SurfacePressureConstraint 'cavity'"):
        sim.set_command("Beam/Cavity/cavity", displacement=1.0, force=2.0)
    with pytest.raises(ValueError, match=r"the force for SurfacePressureConstraint 'cavity' is not finite \(inf kPa\)"):
        sim.set_command("Beam/Cavity/cavity", force=float("inf"))


def test_a_run_from_a_state_set_from_python_continues_the_motion(beam, tmp_path):
    # 6 samples in one run, against 3 samples, then the positions and velocities reached set into
    # a fresh simulation (at time 0: the load is constant) and 3 more samples (the beam still
    # swinging down).
    whole = soro.Simulation(soro.load(str(beam)))
    whole.run(samples=6, output=str(tmp_path / "whole"))
    half = soro.Simulation(soro.load(str(beam)))
    half.run(samples=3, output=str(tmp_path / "half"))
    x, v = half.positions("Beam/dofs"), half.velocities("Beam/dofs")
    resumed = soro.Simulation(soro.load(str(beam)))
    resumed.set_positions("Beam/dofs", x)
    resumed.set_velocities("Beam/dofs", v)
    np.testing.assert_array_equal(resumed.positions("Beam/dofs"), x)
    resumed.run(samples=3, output=str(tmp_path / "resumed"))
    np.testing.assert_allclose(resumed.positions("Beam/dofs"), whole.positions("Beam/dofs"), rtol=0, atol=1e-9)
    assert np.abs(resumed.positions("Beam/dofs") - x).max() > 1e-3  # it moved on
    # Shapes and values checked, naming the body.
    with pytest.raises(ValueError, match=r"MechanicalObject 'dofs' has 20 nodes: expected an array of shape \(20, 3\), got \(20, 2\)"):
        resumed.set_positions("Beam/dofs", x[:, :2])
    with pytest.raises(ValueError, match=r"got \(60,\)"):
        resumed.set_positions("Beam/dofs", x.ravel())
    bad = x.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"set_velocities: MechanicalObject 'dofs': node 3 has a non-finite value \(nan\)"):
        resumed.set_velocities("Beam/dofs", bad)


def test_stepping_gives_the_run_of_the_same_samples(beam, tmp_path):
    # 30 step() calls, then finish(): the output files of one run(samples=30), byte for byte; a
    # rigid-body scene too, whose Simbody integrator is stopped at every sample by step().
    source = pathlib.Path(os.environ.get("SORO_SOURCE_DIR", "."))
    for scene_path, name in ((beam, "state.csv"), (source / "scenes" / "double_pendulum.xml", "double_pendulum.csv")):
        whole = soro.Simulation(soro.load(str(scene_path)))
        whole.run(samples=30, output=str(tmp_path / "whole"))
        stepped = soro.Simulation(soro.load(str(scene_path)))
        assert not stepped.running
        for k in range(1, 31):
            assert stepped.step(output=str(tmp_path / "stepped")) == k
            assert stepped.running and stepped.sample == k
        assert stepped.finish()["samples"] == 30
        assert not stepped.running
        assert (tmp_path / "stepped" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes()


def test_run_continues_and_ends_a_stepped_run(beam, tmp_path):
    whole = soro.Simulation(soro.load(str(beam)))
    whole.run(samples=20, output=str(tmp_path / "whole"))
    sim = soro.Simulation(soro.load(str(beam)))
    sim.step(samples=5, output=str(tmp_path / "mixed"))
    summary = sim.run(samples=15)
    assert summary["samples"] == 20 and not sim.running
    assert (tmp_path / "mixed" / "state.csv").read_bytes() == (tmp_path / "whole" / "state.csv").read_bytes()
    # reset() ends a run in progress; its file is complete up to where it stopped.
    sim.reset()
    sim.step(samples=3, output=str(tmp_path / "reset"))
    sim.reset()
    assert not sim.running and sim.sample == 0
    assert len((tmp_path / "reset" / "state.csv").read_text().splitlines()) > 1


def test_bad_steps_raise_clear_exceptions(beam, tmp_path):
    sim = soro.Simulation(soro.load(str(beam)))
    with pytest.raises(ValueError, match="samples must be at least 1"):
        sim.step(samples=0)
    with pytest.raises(ValueError, match="no run in progress"):
        sim.finish()
    sim.step(output=str(tmp_path / "a"))
    with pytest.raises(ValueError, match="in progress; finish"):
        sim.step(output=str(tmp_path / "b"))
    sim.finish()

"""Control laws written in Python (PythonController, docs/python.md "Control laws in Python"):
the same runs as the C++ laws they transcribe, from Python and from `soro run` (the embedded
interpreter), and clear errors for every way a law can be wrong."""
import os
import pathlib
import subprocess
import sys
import threading

import numpy as np
import pytest

import soro

SORO_BIN = os.environ.get("SORO_BIN", "soro")
SOURCE = pathlib.Path(os.environ.get("SORO_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD = pathlib.Path(os.environ.get("SORO_BUILD_DIR", SOURCE / "build"))
EXAMPLES = SOURCE / "examples"
PI_PLUGIN = BUILD / "lib" / "libsoro_pi_controller.so"

# Limits that saturate the PI beam's cables (one rate-limited, one stopped at 0.3 mm).
SATURATING = {"Beam/A/a.maxDispVariation": 0.02, "Beam/B/b.maxPositiveDisp": 0.3}


def run(scene_path, output, samples=None, duration=None, set=None):
    sim = soro.Simulation(soro.load(str(scene_path), set=set))
    sim.run(samples=samples, duration=duration, output=str(output))
    return sim


@pytest.mark.parametrize("limits", [{}, SATURATING], ids=["free", "saturated"])
def test_the_pi_law_in_python_runs_as_the_cpp_plugin(tmp_path, limits):
    if not PI_PLUGIN.exists():
        pytest.skip("the PI plugin example is not built")
    run(EXAMPLES / "controller_plugin" / "pi_beam.xml", tmp_path / "cpp", samples=100,
        set={"soro_pi_controller.path": str(PI_PLUGIN), **limits})
    run(EXAMPLES / "python" / "pi_beam.xml", tmp_path / "py", samples=100, set=limits)
    cpp = (tmp_path / "cpp" / "control.csv").read_bytes()
    assert (tmp_path / "py" / "control.csv").read_bytes() == cpp
    saturated = [line.split(b",")[-1] for line in cpp.splitlines()[1:]]
    assert (b"1" in saturated) == bool(limits)  # the saturated variant does saturate


def test_soro_run_embeds_python_for_the_law(tmp_path):
    # `soro run` (no Python process around it) gives the run made from Python.
    run(EXAMPLES / "python" / "pi_beam.xml", tmp_path / "py", samples=40)
    result = subprocess.run([SORO_BIN, "run", str(EXAMPLES / "python" / "pi_beam.xml"), "--samples", "40",
                             "--output", str(tmp_path / "cli")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "PythonController 'controller': 41 samples" in result.stderr
    assert (tmp_path / "cli" / "control.csv").read_bytes() == (tmp_path / "py" / "control.csv").read_bytes()


def table1_row(csv):
    """Table I's figures from a ControllerMonitor file: mean, final and largest measured error (mm)."""
    data = np.genfromtxt(csv, delimiter=",", names=True)
    return data["error_norm"].mean(), data["error_norm"][-1], data["error_norm"].max()


def test_cpc_with_eq18_in_python_is_the_cpp_controllers_run(tmp_path):
    # The CPC experiment's first 30 control samples (1.5 s settling, then 0.9 s of Eq. 18); the
    # whole 9.5 s run is examples/python/cpc.py.
    run(SOURCE / "scenes" / "paper" / "cpc.xml", tmp_path / "cpp", duration=2.4)
    run(EXAMPLES / "python" / "cpc.xml", tmp_path / "py", duration=2.4)
    cpp, py = tmp_path / "cpp" / "cpc.csv", tmp_path / "py" / "cpc.csv"
    assert len(cpp.read_text().splitlines()) == 1 + 31
    assert py.read_bytes() == cpp.read_bytes()
    assert np.abs(np.subtract(table1_row(py), table1_row(cpp))).max() <= 1e-9


# A one-effector, three-cable beam whose controller is the law `LAW` of law.py.
BEAM = (EXAMPLES / "python" / "pi_beam.xml").read_text()


def law_scene(tmp_path, law_source, controller='file="law.py" class="Law"'):
    (tmp_path / "law.py").write_text("import numpy as np\nimport soro\n\n" + law_source)
    scene = BEAM.replace('file="pi_law.py" class="PI" parameters="kp=0.5 ki=10"', controller)
    path = tmp_path / "scene.xml"
    path.write_text(scene)
    return path


def controller_line(path):
    line = next(i for i, text in enumerate(path.read_text().splitlines(), 1) if "PythonController" in text)
    return line


HOLD = "class Law(soro.ControlLaw):\n    def compute(self, ctx):\n        return None\n"


@pytest.mark.parametrize("controller, attribute, message", [
    ('file="missing.py" class="Law"', "file", "no Python file"),
    ('file="law.py" class="Other"', "class", "defines no 'Other'"),
    ('file="law.py" class="NotALaw"', "class", "not a class derived from soro.ControlLaw"),
    ('file="law.py" class="Law" parameters="kp"', "parameters", "expected name=value pairs"),
    ('file="law.py" class="Law" parameters="kp=fast"', "parameters", "not a finite number"),
    ('file="law.py" class="Strict" parameters="kd=1"', "class", "unexpected keyword argument 'kd'"),
    ('file="law.py" class="Law" parameters="kp=1 kp=2"', "parameters", "given twice"),
])
def test_a_bad_law_is_a_scene_error_at_its_attribute(tmp_path, controller, attribute, message):
    source = HOLD + "\nclass NotALaw:\n    pass\n\n\nclass Strict(soro.ControlLaw):\n    def __init__(self, kp=1):\n        pass\n"
    path = law_scene(tmp_path, source, controller)
    with pytest.raises(soro.SceneError) as error:
        soro.load(str(path))
    e = error.value
    line = controller_line(path)
    assert e.file == str(path) and e.line == line and message in e.message
    assert e.column == path.read_text().splitlines()[line - 1].index(attribute + "=") + 1


def test_a_law_that_does_not_import_is_a_scene_error(tmp_path):
    path = law_scene(tmp_path, "import no_such_module_anywhere\n" + HOLD)
    with pytest.raises(soro.SceneError, match="No module named 'no_such_module_anywhere'"):
        soro.load(str(path))


@pytest.mark.parametrize("body, message", [
    ('raise ZeroDivisionError("the law failed")', "compute() raised ZeroDivisionError: the law failed"),
    ('return [1, 2, 3]', "returned a list; expected None or a dict"),
    ('return {"tension": np.zeros(3)}', "returned the key 'tension'"),
    ('return {"force": np.zeros(3), "displacement": np.zeros(3)}', "returned both 'force' and 'displacement'"),
    ('return {"displacement": np.zeros(2)}', "'displacement' must be 3 numbers"),
    ('return {"force_increment": np.array([0, np.nan, 0])}', "'force_increment' for actuator 1 (CableActuator 'b') is not finite"),
])
def test_a_law_going_wrong_during_a_run_raises_run_error(tmp_path, body, message):
    path = law_scene(tmp_path, "class Law(soro.ControlLaw):\n    def compute(self, ctx):\n        " + body + "\n")
    sim = soro.Simulation(soro.load(str(path)))
    with pytest.raises(soro.RunError) as error:
        sim.run(samples=5, output=str(tmp_path / "out"))
    text = str(error.value)
    assert text.startswith("sample 0 (t = 0 s): PythonController 'controller'") and message in text


def test_the_context_is_what_the_constraint_solver_computed(tmp_path):
    # A law recording its contexts (copies: the context's arrays are refreshed in place): at every
    # sample they are the ConstraintSolver's constraint space (read through constraint_space after
    # each step), read-only, and the context is dead after compute().
    source = ("class Law(soro.ControlLaw):\n"
              "    seen = []\n"
              "    def compute(self, ctx):\n"
              "        Law.seen.append((ctx.sample, *(np.array(a) for a in (ctx.W_ea, ctx.W_aa, ctx.lambda_, ctx.delta_a,\n"
              "                         ctx.delta_e, ctx.measured, ctx.J, ctx.max_force)), ctx.actuators, ctx, ctx.W_ea))\n"
              "        return {'displacement_increment': np.full(3, 0.01)}\n")
    path = law_scene(tmp_path, source)
    sim = soro.Simulation(soro.load(str(path)))
    spaces = []
    for k in range(4):
        sim.step(output=str(tmp_path / "out"))
        spaces.append(sim.constraint_space("Beam/constraints"))
    sim.finish()
    seen = sys.modules["soro_law_law"].Law.seen
    assert [s[0] for s in seen] == [0, 1, 2, 3, 4]
    for (k, Wea, Waa, lam, da, de, y, J, max_force, actuators, ctx, live), space in zip(seen[1:], spaces):
        assert k == space["sample"]
        for mine, theirs in ((Wea, space["W_ea"]), (Waa, space["W_aa"]), (lam, space["lambda"]), (da, space["delta_a"]),
                             (de, space["delta_e"]), (y, space["delta_e"]), (J, space["J"])):
            assert np.array_equal(mine, theirs)
        assert np.all(np.isinf(max_force)) and actuators == space["actuators"]
        # The same read-only array at every sample, holding the last sample's values.
        assert live is seen[-1][-1] and not live.flags.writeable and np.array_equal(live, seen[-1][1])
        with pytest.raises(ValueError, match="valid only during the compute"):
            ctx.W_ea
    # The increments were applied: delta_a grows by 0.01 mm per sample.
    assert np.allclose(np.diff([s[4] for s in seen[1:]], axis=0), 0.01, atol=1e-6)


def test_set_goal_moves_a_controllers_goal(tmp_path):
    # The PI beam's goal moved by (0, 0.5, -0.5) mm from Python: the tip goes there instead.
    scene = soro.load(str(EXAMPLES / "python" / "pi_beam.xml"))
    nominal = scene.goal_positions("Beam/goal").ravel()
    sim = soro.Simulation(scene)
    goal = nominal + [0, 0.5, -0.5]
    sim.set_goal("Beam/controller", goal)
    sim.run(samples=100, output=str(tmp_path / "moved"))
    assert np.abs(sim.constraint_space("Beam/constraints")["delta_e"] - goal).max() < 1e-9
    # None: the goal link again, within a run in progress too.
    sim.reset()
    sim.start(output=str(tmp_path / "back"))
    sim.set_goal("Beam/controller", None)
    sim.step(samples=100)
    assert np.abs(sim.constraint_space("Beam/constraints")["delta_e"] - nominal).max() < 1e-9
    sim.finish()
    with pytest.raises(ValueError, match="controls 3 effector rows, got 2 values"):
        sim.set_goal("Beam/controller", [1, 2])
    with pytest.raises(ValueError, match="row 1 of the goal of PythonController 'controller' is not finite"):
        sim.set_goal("Beam/controller", [1, np.nan, 2])
    with pytest.raises(TypeError, match="is a EffectorGoal, not a controller"):
        sim.set_goal("Beam/goal", goal)


def test_the_scenes_solvers_and_limits(tmp_path):
    scene = soro.load(str(EXAMPLES / "python" / "pi_beam.xml"), set=SATURATING)
    assert scene.constraint_solvers() == ["/Beam/constraints"]
    limits = scene.actuator_limits("Beam/constraints")
    assert limits["actuators"] == ["/Beam/A/a", "/Beam/B/b", "/Beam/C/c"]
    assert limits["max_displacement_variation"][0] == 0.02 and np.isinf(limits["max_displacement_variation"][1])
    assert limits["max_displacement"][1] == 0.3 and np.isinf(limits["max_force"]).all()


def test_the_sweep_example_ranks_its_variants(tmp_path):
    result = subprocess.run([sys.executable, str(EXAMPLES / "python" / "sweep.py")], capture_output=True, text=True,
                            env={**os.environ, "PYTHONPATH": os.environ.get("PYTHONPATH", "")})
    assert result.returncode == 0, result.stderr
    rows = [line.split() for line in result.stdout.splitlines()[1:]]
    assert len(rows) == 6
    sigma = [float(r[1]) for r in rows]
    assert sigma == sorted(sigma, reverse=True) and all(float(r[3]) > 0 for r in rows)  # ranked; every cable pulls


def test_python_laws_in_parallel_threads_give_the_runs_of_one_thread(tmp_path):
    # Three PI-beam runs at once (each law takes the GIL at its samples, soro releases it between):
    # each writes the file of the run made alone.
    def one(output):
        soro.Simulation(soro.load(str(EXAMPLES / "python" / "pi_beam.xml"))).run(samples=200, output=str(output))

    threads = [threading.Thread(target=one, args=(tmp_path / f"thread{i}",)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    one(tmp_path / "alone")
    alone = (tmp_path / "alone" / "control.csv").read_bytes()
    assert all((tmp_path / f"thread{i}" / "control.csv").read_bytes() == alone for i in range(3))

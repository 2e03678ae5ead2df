"""soro.Env (docs/python.md, "An environment for learning"): Gymnasium's reset/step convention on
the soro Diamond (scenes/diamond/diamond_env.xml), a random policy for 1000 steps, reproducible
episodes for a seed, and clear errors."""
import os
import pathlib

import numpy as np
import pytest

import soro

SOURCE = pathlib.Path(os.environ.get("SORO_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENE = SOURCE / "scenes" / "diamond" / "diamond_env.xml"


@pytest.fixture(scope="module")
def env(tmp_path_factory):
    return soro.Env(SCENE, goal_range=(10, 10, 5), max_episode_steps=100, output=str(tmp_path_factory.mktemp("env")))


def episode(env, seed, steps):
    observation, info = env.reset(seed=seed)
    trajectory = [observation]
    for _ in range(steps):
        observation, reward, terminated, truncated, info = env.step(env.sample_action())
        trajectory.append(observation)
        if terminated or truncated:
            break
    return np.array(trajectory)


def test_the_spaces_come_from_the_scene(env):
    assert env.actuators == ["/Diamond/North/north", "/Diamond/West/west", "/Diamond/South/south", "/Diamond/East/east"]
    assert np.array_equal(env.action_low, np.zeros(4)) and np.array_equal(env.action_high, np.full(4, 20.0))
    assert env.observation_size == 3 + 3 + 4 + 4
    observation, info = env.reset(seed=0)
    parts = {name: observation[s] for name, s in env.observation_slices.items()}
    # The goal: the scene's EffectorGoal moved within goal_range.
    nominal = env.scene.goal_positions("Diamond/goal").ravel()
    assert np.all(np.abs(parts["goal"] - nominal) <= [10, 10, 5]) and not np.array_equal(parts["goal"], nominal)
    assert info["error"] == pytest.approx(np.linalg.norm(parts["delta_e"] - parts["goal"]))
    assert np.array_equal(parts["lambda"], np.zeros(4))
    # The effector rows are the mapped effector point's position.
    assert np.array_equal(env.simulation.positions("Diamond/Effector/points").ravel(), parts["delta_e"])


def test_a_random_policy_runs_1000_steps_and_seeds_reproduce_episodes(env):
    # Episodes of a random policy (actions drawn by env.sample_action from the episode's seed)
    # until 1000 steps are taken: no failure, finite observations.
    seeds = np.random.default_rng(7).integers(1 << 30, size=100)
    steps, trajectories = 0, []
    for seed in seeds:
        trajectory = episode(env, seed=int(seed), steps=1000 - steps)
        trajectories.append(trajectory)
        steps += len(trajectory) - 1
        assert np.all(np.isfinite(trajectory))
        if steps == 1000:
            break
    assert steps == 1000 and len(trajectories) >= 10
    # The same seed, the same episode (the same goal, actions and observations), bit for bit.
    assert np.array_equal(episode(env, seed=int(seeds[0]), steps=100), trajectories[0])
    assert not np.array_equal(episode(env, seed=int(seeds[1]), steps=100), trajectories[0])


def test_a_step_applies_the_action_as_displacement_targets(env):
    observation, info = env.reset(seed=1)
    assert info["sample"] == 1  # the first equilibrium, under gravity
    before = env.simulation.constraint_space(env.solver)["delta_a"]
    # 2 mm per sample at most (maxDispVariation): asking 20 mm of the north cable gives 2 mm.
    observation, reward, terminated, truncated, info = env.step([20, 0, 0, 0])
    after = env.simulation.constraint_space(env.solver)["delta_a"]
    assert after[0] == pytest.approx(before[0] + 2, abs=0.01)  # to the Newton tolerance of the scene (0.01 mm)
    assert observation[env.observation_slices["lambda"]][0] > 0  # the north cable pulls
    assert reward == -info["error"] and not truncated and info["sample"] == 2


def test_bad_actions_and_scenes_raise_clear_errors(env, tmp_path):
    env.reset(seed=2)
    with pytest.raises(ValueError, match="the action has 3 values, the cables are 4"):
        env.step([1, 2, 3])
    with pytest.raises(ValueError, match="is not finite"):
        env.step([1, np.nan, 0, 0])
    with pytest.raises(ValueError, match="goal_range must be 3"):
        soro.Env(SCENE, goal_range=(1, -1, 1), output=str(tmp_path))
    # Cables without displacement limits cannot bound the actions.
    with pytest.raises(ValueError, match="'/Diamond/North/north' needs finite displacement limits"):
        soro.Env(SOURCE / "scenes" / "diamond" / "diamond_effector.xml", output=str(tmp_path))

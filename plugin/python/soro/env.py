"""soro.Env: a scene as a learning environment in Gymnasium's reset/step convention, without
depending on Gymnasium (docs/python.md, "An environment for learning").

    env = soro.Env("scenes/diamond/diamond_env.xml", goal_range=(10, 10, 5))
    observation, info = env.reset(seed=1)
    observation, reward, terminated, truncated, info = env.step(env.action_low)

- One step is one sample of the scene: the action (one displacement target per cable, mm of
  shortening, within [action_low, action_high], the cables' -maxNegativeDisp and maxPositiveDisp)
  is set as the cables' commands, then the sample is taken (the ConstraintSolver clamps a step
  beyond maxDispVariation as for every command).
- Observation: one float64 vector, the concatenation of the effector rows delta_e (mm), the goal
  rows (mm), the cable lengths (mm) and the cable forces lambda (mN); observation_slices names the
  parts.
- Goal: the scene's, the PositionEffectors' effectorGoal (or the Goal component given as `goal`,
  at the sample's time); with goal_range, each episode's goal is the scene's moved by a uniform
  draw in [-goal_range, +goal_range] per axis, from the episode's seed.
- Reward: -|delta_e - goal| (mm); terminated when that error is within success_tolerance;
  truncated after max_episode_steps steps; info: error (mm), sample, time, saturated (per cable),
  goal.
- reset() goes back to the scene's initial state and takes settle_samples samples (default 1) with
  the scene's own commands before the first observation: sample 0 of a quasi-static scene is its
  mesh at rest, sample 1 its first equilibrium (under gravity).
- reset(seed=s) gives the same episode for the same seed and actions (soro is deterministic); a
  failing sample (a solve that does not converge) raises soro.RunError, as in Simulation.step().
"""
import math
import tempfile

import numpy as np

from ._soro import Simulation, load


class Env:
    def __init__(self, scene, *, solver=None, goal=None, goal_range=None, success_tolerance=1.0, max_episode_steps=200,
                 settle_samples=1, set=None, output=None, plugins=()):
        self.scene = load(str(scene), set=set, plugins=list(plugins))
        self.simulation = Simulation(self.scene)
        self.output = output or tempfile.mkdtemp(prefix="soro-env-")
        self.goal_component = goal
        self.success_tolerance = float(success_tolerance)
        self.max_episode_steps = int(max_episode_steps)
        if self.max_episode_steps < 1:
            raise ValueError(f"Env: max_episode_steps must be at least 1, got {max_episode_steps}")
        self.settle_samples = int(settle_samples)
        if self.settle_samples < 0:
            raise ValueError(f"Env: settle_samples must be >= 0, got {settle_samples}")
        self.solver = solver or self._find_solver()
        # The constraint space at the initial state names the actuators and sizes everything.
        self.simulation.start(output=self.output)
        space = self.simulation.constraint_space(self.solver)
        self.simulation.finish()
        self.actuators = list(space["actuators"])
        if not self.actuators:
            raise ValueError(f"Env: ConstraintSolver '{self.solver}' drives no cable")
        if space["delta_e"].size == 0:
            raise ValueError(f"Env: ConstraintSolver '{self.solver}' has no PositionEffector: the reward needs one")
        self.action_low, self.action_high = self._limits()
        e, m = space["delta_e"].size, len(self.actuators)
        self.observation_slices = {"delta_e": slice(0, e), "goal": slice(e, 2 * e), "cable_length": slice(2 * e, 2 * e + m),
                                   "lambda": slice(2 * e + m, 2 * e + 2 * m)}
        self.observation_size = 2 * e + 2 * m
        if goal_range is None:
            self.goal_range = np.zeros(e)
        else:
            r = np.asarray(goal_range, dtype=float).ravel()
            if r.size == 3 and e % 3 == 0:
                r = np.tile(r, e // 3)
            if r.size != e or not np.all(np.isfinite(r)) or np.any(r < 0):
                raise ValueError(f"Env: goal_range must be {e} (or 3) non-negative numbers (mm), got {goal_range!r}")
            self.goal_range = r
        self._rng = np.random.default_rng()
        self._offset = np.zeros(e)
        self._steps = 0

    def _find_solver(self):
        solvers = self.scene.constraint_solvers()
        if len(solvers) != 1:
            raise ValueError(f"Env: the scene has {len(solvers)} ConstraintSolvers ({', '.join(solvers) or 'none'}); give "
                             "solver= the path of the one whose cables the actions drive")
        return solvers[0]

    def _limits(self):
        limits = self.scene.actuator_limits(self.solver)
        low, high = limits["min_displacement"], limits["max_displacement"]
        for path, lo, hi in zip(self.actuators, low, high):
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise ValueError(f"Env: the cable '{path}' needs finite displacement limits (maxNegativeDisp and maxPositiveDisp, "
                                 f"mm) to bound the actions, has [{lo}, {hi}]")
        return low, high

    def _goal(self, space):
        if self.goal_component is None:
            nominal = space["effector_goal"]
        else:
            nominal = self.scene.goal_positions(self.goal_component, space["time"]).ravel()
            if nominal.size != space["delta_e"].size:
                raise ValueError(f"Env: the goal '{self.goal_component}' gives {nominal.size} rows, the effectors "
                                 f"{space['delta_e'].size}")
        return nominal + self._offset

    def _observe(self, space):
        goal = self._goal(space)
        observation = np.concatenate([space["delta_e"], goal, space["cable_length"], space["lambda"]])
        error = float(np.linalg.norm(space["delta_e"] - goal))
        info = {"error": error, "sample": space["sample"], "time": space["time"], "goal": goal,
                "saturated": np.array(space["saturated"], dtype=bool)}
        return observation, error, info

    def reset(self, *, seed=None, options=None):
        """Back to the scene's initial state with a new goal; returns (observation, info)."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._offset = self._rng.uniform(-self.goal_range, self.goal_range) if np.any(self.goal_range) else np.zeros_like(self.goal_range)
        self.simulation.reset()
        self.simulation.clear_commands()
        self.simulation.start(output=self.output)
        if self.settle_samples:
            self.simulation.step(samples=self.settle_samples)
        self._steps = 0
        observation, _, info = self._observe(self.simulation.constraint_space(self.solver))
        return observation, info

    def step(self, action):
        """Sets the cables' displacement targets, takes one sample; returns (observation, reward,
        terminated, truncated, info)."""
        if not self.simulation.running:
            raise ValueError("Env.step: call reset() first (or again after an episode ended)")
        a = np.asarray(action, dtype=float).ravel()
        if a.size != len(self.actuators):
            raise ValueError(f"Env.step: the action has {a.size} values, the cables are {len(self.actuators)}: {self.actuators}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"Env.step: the action {a.tolist()} is not finite")
        a = np.clip(a, self.action_low, self.action_high)
        for path, value in zip(self.actuators, a):
            self.simulation.set_command(path, displacement=float(value))
        self.simulation.step()
        self._steps += 1
        observation, error, info = self._observe(self.simulation.constraint_space(self.solver))
        terminated = error <= self.success_tolerance
        truncated = not terminated and self._steps >= self.max_episode_steps
        return observation, -error, terminated, truncated, info

    def sample_action(self):
        """A uniform random action within the limits (from the episode's generator)."""
        return self._rng.uniform(self.action_low, self.action_high)

    def close(self):
        if self.simulation.running:
            self.simulation.finish()

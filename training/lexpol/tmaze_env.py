"""The T-maze: a point agent in a T-shaped corridor, the 2-D scene of the composition experiment.

A horizontal bar (the blue goal at its left end, the red goal at its right end) on a vertical
stem; the agent starts anywhere in the T. Tasks: "go to the blue goal", "go to the red goal", and
the composite "go to the red goal, then the blue goal" (a reward on reaching red, a later one on
reaching blue, a penalty for blue first or for taking too long). The observation is ``(x, y,
red_reached)``: without the flag the way back from red to blue would look the same as the way to
red. In the simple tasks the flag means nothing and is a random bit fixed per episode, so their
experts learn to ignore it (trained with it always 0, the blue expert failed on the way back,
where the gate hands it a state with the flag set). The experiment is :mod:`lexpol.tmaze`.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from lexpol.catalogue import load_catalogue

__all__ = ["ACT_DIM", "BLUE", "OBS_DIM", "RED", "TASK_TEXTS", "TMazeEnv", "inside",
           "path_distance"]

TASK_TEXTS = {name.removeprefix("tmaze-"): load_catalogue().task(name).description
              for name in load_catalogue().benchmark("TMAZE")}
"""Each T-maze task's text, from the catalogue: ``{"blue": "go to the blue goal", ...}``."""
OBS_DIM, ACT_DIM = 3, 2
"""The observation ``(x, y, red_reached)`` and the 2-D move."""
BAR_Y = (0.7, 1.0)
STEM_X = (-0.15, 0.15)
BLUE = np.array([-0.9, 0.85])
RED = np.array([0.9, 0.85])
GOAL_RADIUS = 0.1
STEP = 0.06


def inside(x: float, y: float) -> bool:
    """Is ``(x, y)`` in the T?"""
    in_bar = -1.0 <= x <= 1.0 and BAR_Y[0] <= y <= BAR_Y[1]
    in_stem = STEM_X[0] <= x <= STEM_X[1] and -1.0 <= y < BAR_Y[0]
    return in_bar or in_stem


def path_distance(p: np.ndarray, goal: np.ndarray) -> float:
    """Distance along the T: up the stem to the bar, then along it."""
    if p[1] >= BAR_Y[0]:
        return float(np.linalg.norm(p - goal))
    return float((goal[1] - p[1]) + abs(goal[0] - p[0]))


class TMazeEnv(gym.Env):
    """The T-maze (gymnasium API).

    :param task: ``blue``, ``red`` or ``red-then-blue``.
    :param max_steps: episode length.
    """

    metadata = {"render_modes": []}
    dt = 0.05
    """Simulated seconds per step (the scene has no physics clock; this sets its sim time)."""

    def __init__(self, task: str = "red-then-blue", max_steps: int = 150) -> None:
        if task not in TASK_TEXTS:
            raise ValueError(f"unknown T-maze task {task!r}; use one of {list(TASK_TEXTS)}")
        self.task, self.max_steps = task, max_steps
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (OBS_DIM,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (ACT_DIM,), np.float32)

    def _obs(self) -> np.ndarray:
        return np.array([*self.pos, float(self.red_reached)], dtype=np.float32)

    def _subgoal(self) -> np.ndarray:
        if self.task == "blue":
            return BLUE
        if self.task == "red":
            return RED
        return BLUE if self.red_reached else RED

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        while True:
            p = self.np_random.uniform([-1.0, -1.0], [1.0, 1.0])
            far = min(np.linalg.norm(p - BLUE), np.linalg.norm(p - RED)) > 2 * GOAL_RADIUS
            if inside(*p) and far:
                break
        if options and "pos" in options:
            p = np.asarray(options["pos"], dtype=float)
        flag = self.task != "red-then-blue" and bool(self.np_random.integers(2))
        self.pos, self.red_reached, self.t = p, flag, 0
        return self._obs(), {}

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0) * STEP
        goal = self._subgoal()
        before = path_distance(self.pos, goal)
        for move in (a, np.array([a[0], 0.0]), np.array([0.0, a[1]])):  # slide along walls
            if inside(*(self.pos + move)):
                self.pos = self.pos + move
                break
        self.t += 1
        reward = 10.0 * (before - path_distance(self.pos, goal)) - 0.01
        terminated, success = False, False
        at_blue = np.linalg.norm(self.pos - BLUE) < GOAL_RADIUS
        at_red = np.linalg.norm(self.pos - RED) < GOAL_RADIUS
        if self.task == "blue" and at_blue or self.task == "red" and at_red:
            reward, terminated, success = reward + 10.0, True, True
        elif self.task == "red-then-blue":
            if at_red and not self.red_reached:
                self.red_reached = True
                reward += 10.0
            elif at_blue and self.red_reached:
                reward, terminated, success = reward + 10.0, True, True
            elif at_blue:
                reward, terminated = reward - 10.0, True  # the wrong order
        truncated = not terminated and self.t >= self.max_steps
        if truncated:
            reward -= 5.0  # taking too long
        return self._obs(), float(reward), terminated, truncated, {"success": success}

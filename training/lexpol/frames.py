"""The scene's coordinate frames (REP 103: metres, right-handed, z up): what the simulator
publishes on TF and what the review draws in 3-D.

Every frame is a child of ``world`` (MetaWorld's world frame: x to the robot's right, y away from
it, z up), read from one observation, with its rotation as a ROS quaternion ``x, y, z, w``:

========== ===========================================================================
``hand``   the end effector, ``state[0:3]``; rotation the identity (the observation has none)
``object`` the task's first object, ``state[4:7]`` and its quaternion ``state[7:11]``
``object_2`` the second object, ``state[11:14]`` and ``state[14:18]`` (only when the task has one)
``goal``   the goal position ``state[36:39]``; rotation the identity
========== ===========================================================================

In the T-maze: ``agent`` at ``(x, y, 0)``, ``goal_blue`` and ``goal_red``. The camera has
``world -> camera`` (MuJoCo's camera frame: looking along -z, y up) and ``camera ->
camera_optical`` (ROS's optical frame: z forward, x right, y down), which images are stamped with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["CAMERA", "CAMERA_OPTICAL", "WORLD", "Frame", "camera_frames", "camera_intrinsics",
           "object_quaternion", "scene_frames"]

WORLD = "world"
CAMERA = "camera"
CAMERA_OPTICAL = "camera_optical"
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])

# The order in which each MetaWorld v3 task's observation gives its objects' quaternions
# (its ``_get_quat_objects``): scipy's ``as_quat`` (x, y, z, w) or MuJoCo's ``xquat`` (w, x, y,
# z). The other tasks report zeros (no orientation); tests/test_frames.py checks this table
# against the MuJoCo state of every MT50 task.
XYZW_TASKS = frozenset(f"{t}-v3" for t in (
    "coffee-pull", "coffee-push", "door-close", "door-open", "lever-pull", "peg-insert-side",
    "pick-place", "pick-place-wall", "plate-slide", "plate-slide-back", "plate-slide-back-side",
    "plate-slide-side", "push", "push-back", "push-wall", "reach", "reach-wall", "shelf-place",
    "soccer", "stick-pull", "stick-push", "sweep-into"))
WXYZ_TASKS = frozenset(f"{t}-v3" for t in (
    "assembly", "basketball", "bin-picking", "box-close", "button-press", "button-press-topdown",
    "button-press-topdown-wall", "button-press-wall", "coffee-button", "dial-turn",
    "disassemble", "door-lock", "door-unlock", "drawer-open", "faucet-close", "faucet-open",
    "hammer", "hand-insert", "peg-unplug-side", "pick-out-of-hole", "sweep"))


@dataclass(frozen=True)
class Frame:
    """One transform: ``child`` relative to ``parent``."""

    child: str
    translation: np.ndarray
    """x, y, z in metres."""
    rotation: np.ndarray
    """Unit quaternion x, y, z, w."""
    parent: str = WORLD


def object_quaternion(task: str, q: np.ndarray) -> np.ndarray:
    """The ROS quaternion (x, y, z, w, unit) of an object quaternion as ``task``'s observation
    gives it; the identity where the task reports none (zeros)."""
    q = np.asarray(q, np.float64)
    norm = float(np.linalg.norm(q))
    if norm < 1e-6 or task not in XYZW_TASKS | WXYZ_TASKS:
        return IDENTITY.copy()
    if task in WXYZ_TASKS:
        q = np.roll(q, -1)
    return q / norm


def scene_frames(task: str, state: np.ndarray) -> list[Frame]:
    """The frames of one observation ``state`` of scene ``task`` (see the module's table)."""
    s = np.asarray(state, np.float64)
    if task.startswith("tmaze-"):
        from lexpol.tmaze_env import BLUE, RED

        return [Frame("agent", np.array([s[0], s[1], 0.0]), IDENTITY.copy()),
                Frame("goal_blue", np.array([*BLUE, 0.0]), IDENTITY.copy()),
                Frame("goal_red", np.array([*RED, 0.0]), IDENTITY.copy())]
    frames = [Frame("hand", s[0:3], IDENTITY.copy()),
              Frame("object", s[4:7], object_quaternion(task, s[7:11]))]
    if np.any(s[11:14] != 0.0):
        frames.append(Frame("object_2", s[11:14], object_quaternion(task, s[14:18])))
    frames.append(Frame("goal", s[36:39], IDENTITY.copy()))
    return frames


def camera_frames(position: np.ndarray, rotation_wxyz: np.ndarray) -> list[Frame]:
    """``world -> camera`` from MuJoCo's camera pose (position, quaternion w, x, y, z), and
    ``camera -> camera_optical`` (a half turn about x: MuJoCo's -z view axis becomes +z)."""
    q = np.roll(np.asarray(rotation_wxyz, np.float64), -1)
    return [Frame(CAMERA, np.asarray(position, np.float64), q / np.linalg.norm(q)),
            Frame(CAMERA_OPTICAL, np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]), parent=CAMERA)]


def camera_intrinsics(fovy_deg: float, width: int, height: int) -> tuple[float, float, float,
                                                                          float]:
    """``fx, fy, cx, cy`` in pixels of a MuJoCo camera with vertical field of view ``fovy_deg``
    rendering ``width x height`` (square pixels, principal point at the centre)."""
    f = 0.5 * height / math.tan(math.radians(fovy_deg) / 2)
    return f, f, width / 2, height / 2

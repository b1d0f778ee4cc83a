"""ROS-free logic behind the simulator node: a MetaWorld scene with episode bookkeeping, and the
control loop's figures. Torch-free, so the simulator starts without it.

The ROS nodes in ``ros_ws/src/lexpol_nodes`` only wire topics, parameters and timers to these.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from lexpol.envs import EPISODE_STEPS, make_single_env
from lexpol.frames import Frame, camera_frames, camera_intrinsics

__all__ = ["EpisodeRunner", "LoopStats", "StepRecord"]


@dataclass(frozen=True)
class StepRecord:
    """One observation of the simulator."""

    task: str
    episode_id: int
    step: int
    state: np.ndarray
    reward: float
    success: bool
    done: bool
    total_reward: float
    episode_success: bool
    """Whether the episode has succeeded at any step so far."""


class EpisodeRunner:
    """A MetaWorld scene with episode bookkeeping, for the simulator node.

    :param task: initial scene (MetaWorld task name).
    :param seed: seed of the scene's goals and resets.
    :param episode_steps: episode length.
    :param terminate_on_success: end an episode at its first successful step.
    :param render: make camera images available through :meth:`render`.
    :param camera: MetaWorld camera name.
    :param width: image width.
    :param height: image height.
    :param cached_scenes: how many opened scenes to keep (least recently used goes first), so
        that switching back to one costs a reset instead of building its MuJoCo model again.
    """

    def __init__(self, task: str, seed: int = 0, episode_steps: int = EPISODE_STEPS,
                 terminate_on_success: bool = True, render: bool = False,
                 camera: str = "corner", width: int = 128, height: int = 128,
                 cached_scenes: int = 64) -> None:
        self.seed, self.episode_steps = seed, episode_steps
        self.terminate_on_success = terminate_on_success
        self._camera = dict(render_mode="rgb_array", camera_name=camera, width=width,
                            height=height) if render else {}
        self.cached_scenes = max(1, cached_scenes)
        self._scenes: OrderedDict[str, object] = OrderedDict()
        self.env = None
        self.task = ""
        self.episode_id = 0
        self._open(task)

    def _open(self, task: str) -> None:
        """Make ``task`` the current scene: the cached one, or a new one (seeded with ``seed``)."""
        env = self._scenes.pop(task, None)
        if env is None:
            render_opts = self._render_opts(task)
            env = make_single_env(task, seed=self.seed, episode_steps=self.episode_steps,
                                  terminate_on_success=self.terminate_on_success,
                                  **render_opts)  # raises UnknownTaskError: the old scene stays
            if render_opts:
                _fast_rendering(env)
        self._scenes[task] = env  # most recently used last
        while len(self._scenes) > self.cached_scenes:
            _, oldest = self._scenes.popitem(last=False)
            oldest.close()
        self.env, self.task = env, task

    def _render_opts(self, task: str) -> dict:
        return {} if task.startswith("tmaze-") else self._camera

    @property
    def render_opts(self) -> dict:
        """The current scene's rendering options (empty: no camera)."""
        return self._render_opts(self.task)

    def reset(self, task: str | None = None, seed: int | None = None) -> StepRecord:
        """Start a new episode, in scene ``task`` when given."""
        if task and task != self.task:
            self._open(task)
        obs, _ = self.env.reset(seed=seed)
        self.episode_id += 1
        self._step, self._total, self._succeeded = 0, 0.0, False
        self._last = StepRecord(self.task, self.episode_id, 0, obs.astype(np.float32), 0.0,
                                False, False, 0.0, False)
        return self._last

    @property
    def last(self) -> StepRecord:
        return self._last

    def step(self, action: np.ndarray) -> StepRecord:
        """Apply ``action`` (clipped to [-1, 1]); the episode must not be done."""
        if self._last.done:
            raise RuntimeError("episode is done: reset first")
        action = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        if action.shape != (self.act_dim,) or not np.isfinite(action).all():
            raise ValueError(f"action must be {self.act_dim} finite numbers, got {action!r}")
        obs, reward, term, trunc, info = self.env.step(action)
        done = bool(term or trunc)
        success = bool(info.get("success", 0.0))  # a single env does not autoreset
        self._step += 1
        self._total += float(reward)
        self._succeeded |= success
        self._last = StepRecord(self.task, self.episode_id, self._step, obs.astype(np.float32),
                                float(reward), success, done, self._total, self._succeeded)
        return self._last

    @property
    def control_period(self) -> float:
        """Simulated seconds per step: MetaWorld's ``frame_skip * timestep`` (12.5 ms)."""
        return float(self.env.unwrapped.dt)

    @property
    def act_dim(self) -> int:
        return int(self.env.action_space.shape[0])

    def joint_state(self) -> tuple[list[str], np.ndarray, np.ndarray]:
        """Names, positions and velocities of the arm's and gripper's joints (none in a T-maze)."""
        if not hasattr(self.env.unwrapped, "model"):
            return [], np.zeros(0), np.zeros(0)
        model, data = self.env.unwrapped.model, self.env.unwrapped.data
        names, pos, vel = [], [], []
        for j in range(model.njnt):
            name = model.joint(j).name
            if name.startswith("right_j") or name in ("r_close", "l_close"):
                names.append(name)
                pos.append(data.qpos[model.jnt_qposadr[j]])
                vel.append(data.qvel[model.jnt_dofadr[j]])
        return names, np.array(pos), np.array(vel)

    def render(self) -> np.ndarray:
        """An RGB image ``(height, width, 3)`` uint8 from the configured camera."""
        if not self.render_opts:
            raise RuntimeError("rendering is off for this scene")
        return self.env.render()

    def _camera_id(self) -> int:
        if not self.render_opts:
            raise RuntimeError("rendering is off for this scene")
        return int(self.env.unwrapped.model.camera(self._camera["camera_name"]).id)

    def camera_frames(self) -> list[Frame]:
        """``world -> camera -> camera_optical`` of the configured camera, as it is now."""
        import mujoco

        cam, data = self._camera_id(), self.env.unwrapped.data
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, data.cam_xmat[cam])
        return camera_frames(data.cam_xpos[cam].copy(), quat)

    @property
    def image_size(self) -> tuple[int, int]:
        """Camera image ``width, height`` in pixels."""
        return self._camera["width"], self._camera["height"]

    def camera_intrinsics(self) -> tuple[float, float, float, float]:
        """``fx, fy, cx, cy`` (pixels) of the configured camera at the configured image size."""
        fovy = float(self.env.unwrapped.model.cam_fovy[self._camera_id()])
        return camera_intrinsics(fovy, *self.image_size)

    def close(self) -> None:
        for env in self._scenes.values():
            env.close()
        self._scenes.clear()


class LoopStats:
    """The simulator's view of its control loop, reported once per window (on /diagnostics):
    new observations sent (each step's, and each episode's first), the observation-to-action
    round trip (from an observation's first sending to the arrival of the first action that
    answers it) and holds (no action in time: the arm held and the observation went out
    again)."""

    def __init__(self, now: float) -> None:
        self._key: object = None
        self._sent_at: float | None = None
        self._start(now)

    def _start(self, now: float) -> None:
        self.window_start, self.steps, self.holds = now, 0, 0
        self.round_trips: list[float] = []

    def sent(self, key: object, now: float) -> None:
        """Observation ``key`` went out at ``now`` (sending it again keeps the first time)."""
        if key != self._key:
            self._key, self._sent_at = key, now
            self.steps += 1

    def answered(self, key: object, now: float) -> None:
        """An action for observation ``key`` arrived at ``now`` (only the first one counts)."""
        if key == self._key and self._sent_at is not None:
            self.round_trips.append(now - self._sent_at)
            self._sent_at = None

    def held(self) -> None:
        """The arm held: no action came in time."""
        self.holds += 1

    def report(self, now: float) -> dict[str, float]:
        """The window's figures (round trips in ms; NaN without any), then a new window."""
        seconds = max(now - self.window_start, 1e-9)
        trips = np.array(self.round_trips) * 1e3
        p50, p99, worst = (np.percentile(trips, [50, 99, 100]) if len(trips)
                           else (float("nan"),) * 3)
        out = {"window_s": seconds, "steps_per_s": self.steps / seconds,
               "actions": float(len(trips)), "round_trip_p50_ms": float(p50),
               "round_trip_p99_ms": float(p99), "round_trip_max_ms": float(worst),
               "holds": float(self.holds)}
        self._start(now)
        return out

    @staticmethod
    def summary(figures: dict[str, float]) -> tuple[bool, str]:
        """``(warn, message)`` for a window's figures: a warning when the arm held."""
        message = f"{figures['steps_per_s']:.0f} steps/s"
        if figures["holds"]:
            return True, (f"the arm held {figures['holds']:.0f} time(s): no action within "
                          f"action_timeout_s ({message})")
        return False, message


def _fast_rendering(env) -> None:
    """Shadows, reflections and MSAA off: about 10x faster software rendering."""
    model = env.unwrapped.model
    model.vis.quality.shadowsize = 0
    model.vis.quality.offsamples = 0
    for i in range(model.nlight):
        model.light_castshadow[i] = 0
    model.mat_reflectance[:] = 0

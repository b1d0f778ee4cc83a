"""MetaWorld environments: MT10/MT50 vector envs and a single-task env for serving.

Conventions (CARE protocol): 150-step episodes; observations are 39-d float64, actions 4-d in
[-1, 1]. MetaWorld's vector envs autoreset on the same step (gymnasium ``SAME_STEP``): on that
step ``info["success"]`` describes the *new* episode, so the finished episode's success is read
from ``info["final_info"]``; :func:`step_success` does that.
"""

from __future__ import annotations

import os
import warnings

import gymnasium as gym
import numpy as np

from lexpol.catalogue import load_catalogue

__all__ = [
    "EPISODE_STEPS",
    "make_single_env",
    "make_vector_env",
    "rewind",
    "rewind_point",
    "step_success",
    "vector_task_names",
]

EPISODE_STEPS = 150
"""Default episode length (the CARE protocol's horizon)."""

CUSTOM_SEED_ZERO = 1 << 20
"""The seed a task list gets for ``seed=0``: MetaWorld's custom-mt-envs treat a seed of 0 as no
seed at all (``None if not seed``), so every process would draw other goals."""

# MetaWorld's declared goal bounds are low == high == 0, which gymnasium's checker warns about on
# every step; the observations are fine, the declared space is not (don't normalise with it).
warnings.filterwarnings("ignore", message=".*Box observation space maximum and minimum.*")
warnings.filterwarnings("ignore", message=".*is not within the observation space.*")


def rewind_point(envs: gym.vector.VectorEnv) -> tuple:
    """Every sub-env's random state (MetaWorld's env checkpoint). After :func:`rewind` to it,
    the next reset and every episode after it are the ones that followed this point, step for
    step: two policies evaluated from one point see the same goals and initial states."""
    return tuple(envs.call("get_checkpoint"))


def rewind(envs: gym.vector.VectorEnv, point: tuple) -> None:
    """Restore the random state :func:`rewind_point` took (see there)."""
    envs.call("load_checkpoint", list(point))


def _run_to(env: gym.Env, episode_steps: int) -> None:
    """Let a MetaWorld env run ``episode_steps`` steps. MetaWorld wraps its env in a TimeLimit of
    its own and the env has a limit too (``max_path_length``), both 500, each of which would
    truncate a longer episode there, under the outer TimeLimit's."""
    while isinstance(env, gym.Wrapper):
        if isinstance(env, gym.wrappers.TimeLimit):
            env._max_episode_steps = max(env._max_episode_steps, episode_steps)
        env = env.env
    env.max_path_length = max(env.max_path_length, episode_steps)


def _register() -> None:
    import metaworld  # noqa: F401  (registers the Meta-World/* ids)

    os.environ.setdefault("MUJOCO_GL", "egl")


def make_vector_env(
    benchmark: str = "MT10",
    seed: int = 0,
    episode_steps: int = EPISODE_STEPS,
    resample_goals: bool = True,
    terminate_on_success: bool = False,
) -> gym.vector.VectorEnv:
    """One env per task of ``benchmark`` (``MT10``, ``MT50``, task names), in catalogue order.

    :param seed: the only seed that matters for MetaWorld vector envs (goals and resets).
    :param episode_steps: episode length; the env truncates after this many steps.
    :param resample_goals: sample a new goal every reset (``False``: keep the first goal).
    :param terminate_on_success: end an episode at its first successful step.
    """
    _register()
    catalogue = load_catalogue()
    tasks = catalogue.benchmark(benchmark)
    if benchmark in ("MT10", "MT50"):
        envs = gym.make_vec(
            f"Meta-World/{benchmark}",
            vector_strategy="sync",
            seed=seed,
            max_episode_steps=episode_steps,
            terminate_on_success=terminate_on_success,
        )
    else:
        envs = gym.make_vec(
            "Meta-World/custom-mt-envs",
            vector_strategy="sync",
            envs_list=list(tasks),
            seed=seed or CUSTOM_SEED_ZERO,
            max_episode_steps=episode_steps,
            terminate_on_success=terminate_on_success,
        )
    for env in envs.envs:
        _run_to(env, episode_steps)
    names = vector_task_names(envs)
    if list(names) != list(tasks):
        raise RuntimeError(f"MetaWorld env order {names} differs from the catalogue's {tasks}")
    envs.reset(seed=seed)
    if not resample_goals:
        envs.call("toggle_sample_tasks_on_reset", False)
    return envs


def vector_task_names(envs: gym.vector.VectorEnv) -> tuple[str, ...]:
    """The MetaWorld task name of each sub-env."""
    from metaworld.env_dict import ALL_V3_ENVIRONMENTS

    by_class = {v.__name__: k for k, v in ALL_V3_ENVIRONMENTS.items()}
    return tuple(by_class[n] for n in envs.get_attr("task_name"))


def make_single_env(
    task: str,
    seed: int = 0,
    episode_steps: int = EPISODE_STEPS,
    resample_goals: bool = True,
    terminate_on_success: bool = False,
    render_mode: str | None = None,
    camera_name: str | None = None,
    width: int = 128,
    height: int = 128,
) -> gym.Env:
    """A single task (for serving and tests): a MetaWorld task, same conventions as the vector
    env, or a T-maze task (``tmaze-red-then-blue``, ...; see :mod:`lexpol.tmaze_env`)."""
    load_catalogue().task(task)  # raises UnknownTaskError with the known names
    if task.startswith("tmaze-"):
        from lexpol.tmaze_env import TMazeEnv

        env = TMazeEnv(task.removeprefix("tmaze-"))
        env.reset(seed=seed)
        return env
    _register()
    env = gym.make(
        "Meta-World/MT1",
        env_name=task,
        seed=seed,
        max_episode_steps=episode_steps,
        terminate_on_success=terminate_on_success,
        render_mode=render_mode,
        camera_name=camera_name,
        width=width,
        height=height,
    )
    _run_to(env, episode_steps)
    env.reset(seed=seed)
    if not resample_goals:
        env.get_wrapper_attr("toggle_sample_tasks_on_reset")(False)
    return env


def step_success(infos: dict, done: np.ndarray) -> np.ndarray:
    """Per-env success of the step just taken, reading ``final_info`` where an env just reset."""
    success = np.asarray(infos.get("success", np.zeros(len(done))), dtype=bool).copy()
    final = infos.get("final_info")
    if final is not None and done.any():
        final_success = np.asarray(final.get("success", np.zeros(len(done))), dtype=bool)
        success[done] = final_success[done]
    return success

import numpy as np
import pytest

from lexpol.catalogue import UnknownTaskError
from lexpol.envs import make_single_env, make_vector_env, rewind, rewind_point, step_success
from lexpol.experts import ScriptedExperts
from lexpol.spaces import InvalidObservationError, check_observation


def test_success_is_read_on_the_autoreset_step():
    """A successful episode's success comes from final_info on the step the env resets."""
    envs = make_vector_env("push-v3,reach-v3", seed=2, terminate_on_success=True)
    experts = ScriptedExperts(["push-v3", "reach-v3"])
    obs, _ = envs.reset(seed=2)
    finished = np.zeros(2, dtype=bool)
    for _ in range(150):
        obs, _, term, trunc, infos = envs.step(experts.actions(obs, which=np.array([0, 1])))
        done = term | trunc
        if done.any():
            assert "final_info" in infos
            # the raw success flag describes the new episode; step_success the finished one
            assert step_success(infos, done)[done].all()
            assert not np.asarray(infos["success"], bool)[done].any()
            finished |= done
        if finished.all():
            break
    assert finished.all()
    envs.close()


def test_a_rewound_env_replays_its_episodes_step_for_step():
    """After rewind, the scripted controllers see the same goals and states as a fresh env of
    the seed (through an auto-reset), though other episodes ran in between."""
    envs = make_vector_env("push-v3,reach-v3", seed=3)
    experts = ScriptedExperts(["push-v3", "reach-v3"])
    start = rewind_point(envs)

    def roll() -> np.ndarray:
        obs, _ = envs.reset()
        seen = [obs]
        for _ in range(160):  # past the 150-step auto-reset into the next episode
            obs = envs.step(experts.actions(obs, which=np.array([0, 1])))[0]
            seen.append(obs)
        return np.array(seen)

    first, later = roll(), roll()
    rewind(envs, start)
    again = roll()
    envs.close()
    assert not np.array_equal(first[0], later[0])  # without rewind: other goals
    np.testing.assert_array_equal(first, again)


def test_episodes_are_150_steps_and_goals_can_be_fixed():
    env = make_single_env("reach-v3", seed=0, resample_goals=False)
    obs0, _ = env.reset()
    steps = 0
    for _ in range(200):
        _, _, term, trunc, _ = env.step(np.zeros(4))
        steps += 1
        if term or trunc:
            break
    assert trunc and steps == 150
    obs1, _ = env.reset()
    np.testing.assert_array_equal(obs0[-3:], obs1[-3:])  # same goal after reset
    env.close()


def test_unknown_task_and_bad_observations():
    with pytest.raises(UnknownTaskError, match="fly-v3"):
        make_single_env("fly-v3")
    obs = np.zeros(39)
    obs[3] = np.inf
    with pytest.raises(InvalidObservationError, match="NaN or inf"):
        check_observation(obs)
    with pytest.raises(InvalidObservationError, match=r"shape \(38,\)"):
        check_observation(np.zeros(38))


def test_a_task_list_at_seed_0_draws_the_same_goals_in_every_process():
    """MetaWorld's custom task lists take seed 0 as no seed; make_vector_env must not."""
    import subprocess
    import sys

    code = ("from lexpol.envs import make_vector_env; import hashlib; "
            "e = make_vector_env('reach-v3,push-v3', seed=0); o, _ = e.reset(); "
            "print(hashlib.md5(o.tobytes()).hexdigest())")
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           timeout=120) for _ in range(2)]
    assert all(r.returncode == 0 for r in runs), runs[0].stderr
    assert runs[0].stdout == runs[1].stdout


def test_every_mt50_task_constructs_and_steps_with_its_controller():
    """All 50 MT50 scenes build in catalogue order, and each steps under its own scripted
    controller with finite observations and a success flag."""
    from lexpol.catalogue import load_catalogue

    tasks = load_catalogue().benchmark("MT50")
    envs = make_vector_env("MT50", seed=5)
    try:
        experts = ScriptedExperts(tasks)
        obs, _ = envs.reset()
        assert obs.shape == (50, 39)
        for _ in range(3):
            obs, reward, term, trunc, infos = envs.step(
                experts.actions(obs, which=np.arange(50)))
            assert np.isfinite(obs).all() and np.isfinite(reward).all()
            assert len(np.asarray(infos["success"])) == 50
    finally:
        envs.close()


def test_an_episode_longer_than_metaworlds_500_steps_runs_to_its_length():
    """MetaWorld truncates at its own 500 steps whatever the TimeLimit says; a longer
    ``episode_steps`` (the simulator node's parameter) is the episode's length all the same."""
    env = make_single_env("reach-v3", seed=0, episode_steps=520)
    env.reset()
    steps, trunc = 0, False
    while not trunc and steps < 600:
        _, _, _, trunc, _ = env.step(np.zeros(4))
        steps += 1
    assert steps == 520
    env.close()
    envs = make_vector_env("MT10", seed=0, episode_steps=520)
    for step in range(1, 521):
        _, _, _, truncs, _ = envs.step(np.zeros((10, 4)))
        assert truncs.all() == (step == 520), step
    envs.close()

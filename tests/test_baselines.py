"""The paper's comparison methods on the shared SAC: their mechanics and a real smoke run each."""

import numpy as np
import pytest
import torch

from lexpol.baselines import (
    AMESACActor,
    CAREActor,
    FiLMActor,
    MTSACActor,
    SoftModularizationActor,
)
from lexpol.sac import METHODS, ONE_HOT_METHODS, SAC, SACConfig, build_actor
from lexpol.tmaze import TMazeConfig, _sac_config, _train, evaluate_tmaze, greedy
from lexpol.tmaze_env import ACT_DIM, OBS_DIM


def test_care_attention_is_a_distribution_and_mtsac_sees_the_task():
    torch.manual_seed(0)
    care = CAREActor(39, 384, 4, num_encoders=6, hidden=(64,))
    care.fit_normalizer(torch.randn(10, 384))
    a, logp, w = care.sample(torch.randn(8, 39), torch.randn(8, 384))
    assert a.shape == (8, 4) and logp.shape == (8,) and w.shape == (8, 6)
    torch.testing.assert_close(w.sum(-1), torch.ones(8))
    mt = MTSACActor(39, 10, 4, hidden=(64,))
    obs = torch.randn(1, 39).expand(2, -1)
    one_hot = torch.eye(10)[:2]
    out = mt.deterministic(obs, one_hot)
    assert not torch.allclose(out[0], out[1])  # same state, other task: another action


def test_film_routing_and_attention_condition_on_the_task():
    torch.manual_seed(0)
    obs = torch.randn(1, 39).expand(3, -1)
    film = FiLMActor(39, 384, 4, hidden=(64, 64))
    film.fit_normalizer(torch.randn(10, 384))
    ctx = torch.randn(3, 384)
    with torch.no_grad():  # starts near the unconditioned policy, then the context matters
        film.film.weight.normal_()
    out = film.deterministic(obs, ctx)
    assert not torch.allclose(out[0], out[1])

    soft = SoftModularizationActor(39, 10, 4, num_layers=3, num_modules=4, module_dim=32,
                                   embed_dim=32)
    probs = soft.routing(obs, torch.eye(10)[:3])
    assert [p.shape for p in probs] == [(3, 4, 4), (3, 4, 4), (3, 4)]
    for p in probs:
        torch.testing.assert_close(p.sum(-1), torch.ones(p.shape[:-1]))
    assert not torch.allclose(probs[0][0], probs[0][1])  # same state, other task: other wiring

    ame = AMESACActor(39, 10, 4, num_experts=3, backbone_dim=32, value_dim=32, hidden=(32,))
    _, logp, w = ame.sample(obs, torch.eye(10)[:3])
    assert w.shape == (3, 3) and logp.shape == (3,)
    torch.testing.assert_close(w.sum(-1), torch.ones(3))
    assert not torch.allclose(w[0], w[1])


def test_every_method_builds_and_one_hot_methods_see_no_language():
    for method in METHODS:
        cfg = SACConfig(method=method, expert_hidden=(32, 32), num_experts=2, num_encoders=2)
        ctx = torch.eye(3) if method in ONE_HOT_METHODS else torch.randn(3, 384)
        actor = build_actor(cfg, ctx)
        a, logp, _ = actor.sample(torch.randn(3, 39), ctx)
        assert a.shape == (3, 4) and torch.isfinite(logp).all() and a.abs().max() < 1
    with pytest.raises(ValueError, match="unknown method 'dqn'"):
        build_actor(SACConfig(method="dqn"), torch.eye(3))


SMOKE_OPTIONS = {"care": {"num_encoders": 2}, "lexpol": {"num_experts": 2},
                 "amesac": {"num_experts": 2},
                 "lexpol_care": {"num_encoders": 2, "num_experts": 2}}


@pytest.mark.parametrize("method", METHODS)
def test_each_method_s_update_moves_every_parameter_and_fits_its_critics(method):
    """One SAC update changes every actor and critic parameter (no part of a method is cut off
    from its loss), and 30 critic updates on the same batch (terminal steps of reward 1: the
    target is the reward) fit the critics."""
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    ctx = torch.eye(2) if method in ONE_HOT_METHODS else torch.randn(2, 384)
    cfg = SACConfig(method=method, expert_hidden=(16, 16), critic_hidden=(16, 16), device="cpu",
                    critic_lr=1e-2, **SMOKE_OPTIONS.get(method, {}))
    agent = SAC(cfg, ctx, obs_dim=OBS_DIM, act_dim=ACT_DIM)
    n = 32
    batch = {"obs": rng.normal(size=(n, OBS_DIM)).astype(np.float32),
             "act": rng.uniform(-1, 1, (n, ACT_DIM)).astype(np.float32),
             "rew": np.ones(n, np.float32),
             "next_obs": rng.normal(size=(n, OBS_DIM)).astype(np.float32),
             "not_done": np.zeros(n, np.float32), "task": np.repeat(np.arange(2), n // 2)}
    params = {f"actor.{k}": p for k, p in agent.actor.named_parameters()}
    params |= {f"critic.{k}": p for k, p in agent.critic.named_parameters()}
    before = {k: p.detach().clone() for k, p in params.items()}
    first = agent.update(batch)["critic_loss"]
    unmoved = [k for k, p in params.items() if torch.equal(p, before[k])]
    assert not unmoved, unmoved
    for _ in range(30):
        last = agent.update(batch, learn_actor=False)["critic_loss"]
    assert last < 0.5 * first, (first, last)


@pytest.mark.parametrize("method", [m if m == "lexpol" else pytest.param(m, marks=pytest.mark.slow)
                                    for m in METHODS])
def test_each_method_learns_the_easy_tmaze_task(method):
    """5k SAC steps on "go to the red goal" (the T-maze experts need ~4k). LEXPOL's runs in the
    default suite; the other methods' (~30 s each) with ``-m slow``."""
    cfg = TMazeConfig(eval_every=5000, batch=64)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    ctx = torch.eye(1) if method in ONE_HOT_METHODS else torch.randn(1, 384)
    agent = SAC(_sac_config(cfg, method=method, **SMOKE_OPTIONS.get(method, {})), ctx,
                obs_dim=OBS_DIM, act_dim=ACT_DIM)
    before = evaluate_tmaze(greedy(agent), "red")
    curve, _ = _train(agent, "red", 5000, cfg, method, rng, agent.actor)
    assert curve[-1][1] >= 0.8 > before, (before, curve)

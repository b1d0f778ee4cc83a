"""Baseline actors (multi-task SAC, CARE) on the shared SAC: real updates and a real smoke run."""

import numpy as np
import pytest
import torch

from lexpol.baselines import CAREActor, MTSACActor
from lexpol.sac import SAC
from lexpol.tmaze import TMazeConfig, _sac_config, _train, evaluate_tmaze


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


@pytest.mark.parametrize("method", ["mtsac", "care", "lexpol", "lexpol_care"])
def test_each_method_learns_the_easy_tmaze_task(method):
    """Smoke budget: 5k SAC steps on "go to the red goal" (the T-maze experts need ~4k)."""
    cfg = TMazeConfig(eval_every=5000)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    ctx = torch.eye(1) if method == "mtsac" else torch.randn(1, 384)
    kw = {"mtsac": {}, "care": {"num_encoders": 2}, "lexpol": {"num_experts": 2},
          "lexpol_care": {"num_encoders": 2, "num_experts": 2}}[method]
    agent = SAC(_sac_config(cfg, method=method, **kw), ctx, obs_dim=3, act_dim=2)
    zero = np.zeros(1, dtype=int)
    before = evaluate_tmaze(lambda o: agent.act(o[None], zero, deterministic=True)[0], "red")
    curve = _train(agent, "red", 5000, cfg, method, rng)
    assert curve[-1][1] >= 0.8 > before, (before, curve)

import numpy as np
import pytest
import torch

from lexpol.sac import SAC, MultiTaskReplay, SACConfig


def tiny_config(**kw) -> SACConfig:
    base = dict(num_experts=3, expert_hidden=(64, 64), critic_hidden=(64, 64), batch_per_task=32,
                device="cpu")
    return SACConfig(**(base | kw))


def filled_replay(n_tasks=2, size=256, seed=0) -> MultiTaskReplay:
    rng = np.random.default_rng(seed)
    rb = MultiTaskReplay(n_tasks, size, 39, 4)
    for _ in range(size):
        rb.add(rng.normal(size=(n_tasks, 39)), rng.uniform(-1, 1, (n_tasks, 4)),
               rng.normal(size=n_tasks), rng.normal(size=(n_tasks, 39)),
               np.zeros(n_tasks))
    return rb


def test_replay_samples_every_task_evenly():
    rb = filled_replay(n_tasks=3)
    batch = rb.sample(16, np.random.default_rng(0))
    assert batch["obs"].shape == (48, 39) and batch["act"].shape == (48, 4)
    assert np.bincount(batch["task"]).tolist() == [16, 16, 16]
    # rows of task 2 come from task 2's buffer
    assert any((rb.obs[2] == batch["obs"][40]).all(1))


@pytest.mark.parametrize("bf16", [False, True])
def test_sac_update_lowers_critic_loss_on_a_fixed_batch(bf16):
    torch.manual_seed(0)
    agent = SAC(tiny_config(bf16=bf16), torch.randn(2, 384))
    batch = filled_replay().sample(32, np.random.default_rng(1))
    before = agent.critic_loss(batch)
    for _ in range(60):
        logs = agent.update(batch)
    after = agent.critic_loss(batch)
    assert all(np.isfinite(v) for v in logs.values())
    assert after < 0.5 * before, (before, after)


def test_per_task_temperatures_move_independently():
    torch.manual_seed(0)
    agent = SAC(tiny_config(per_task_alpha=True), torch.randn(2, 384))
    assert agent.log_alpha.shape == (2,)
    rb = filled_replay()
    batch = rb.sample(32, np.random.default_rng(0))
    keep = batch["task"] == 0  # train on task 0 only: task 1's temperature must not move
    agent.update({k: v[keep] for k, v in batch.items()})
    la = agent.log_alpha.detach()
    assert la[0] != 0.0 and la[1] == 0.0


def test_frozen_experts_only_the_gate_learns():
    torch.manual_seed(0)
    agent = SAC(tiny_config(freeze_experts=True), torch.randn(2, 384))
    experts0 = [p.clone() for p in agent.actor.experts.parameters()]
    gate0 = [p.clone() for p in agent.actor.gate.parameters()]
    batch = filled_replay().sample(32, np.random.default_rng(0))
    for _ in range(3):
        agent.update(batch)
    assert all(torch.equal(a, b) for a, b in zip(experts0, agent.actor.experts.parameters()))
    assert any(not torch.equal(a, b) for a, b in zip(gate0, agent.actor.gate.parameters()))

"""The T-maze: environment mechanics, and the committed gate composing the frozen experts."""

import numpy as np
import pytest
import torch
from conftest import ROOT

from lexpol.tmaze import load_actor
from lexpol.tmaze_env import BLUE, RED, TASK_TEXTS, TMazeEnv, inside

TMAZE = ROOT / "training" / "bundles" / "tmaze"


def test_walls_rewards_and_order():
    assert inside(0.0, -0.9) and inside(-0.95, 0.85) and not inside(0.5, 0.0)
    env = TMazeEnv("red-then-blue")
    obs, _ = env.reset(seed=0, options={"pos": [0.12, 0.0]})
    obs, _, _, _, _ = env.step([1.0, 0.0])  # into the stem's wall: no move sideways
    assert obs[0] == pytest.approx(0.12) and obs[2] == 0.0
    env.reset(seed=0, options={"pos": BLUE + [0.12, 0.0]})
    _, reward, term, _, info = env.step([-1.0, 0.0])  # blue before red: the wrong order
    assert term and not info["success"] and reward < -5
    env.reset(seed=0, options={"pos": RED - [0.12, 0.0]})
    obs, reward, term, _, _ = env.step([1.0, 0.0])
    assert obs[2] == 1.0 and reward > 5 and not term  # red reached, now back to blue
    env.pos = BLUE + [0.12, 0.0]
    _, reward, term, _, info = env.step([-1.0, 0.0])
    assert term and info["success"] and reward > 5
    with pytest.raises(ValueError, match="unknown T-maze task"):
        TMazeEnv("green")
    assert set(TASK_TEXTS) == {"blue", "red", "red-then-blue"}


def test_time_limit_is_penalised():
    env = TMazeEnv("blue", max_steps=3)
    env.reset(seed=1, options={"pos": [0.0, -0.9]})
    for _ in range(3):
        _, reward, term, trunc, _ = env.step([0.0, 0.0])
    assert trunc and not term and reward < -4


def test_dominant_expert_differs_before_red_and_on_the_way_back(encoder):
    actor, ctx = load_actor(TMAZE, encoder)
    red_arm = [[x, 0.85] for x in np.linspace(0.25, 0.75, 6)]
    with torch.no_grad():
        state = torch.tensor([[*p, 0.0] for p in red_arm], dtype=torch.float32)
        before = actor.gate(ctx.expand(6, -1), state).numpy()
        state[:, 2] = 1.0  # the same places, once red has been reached
        after = actor.gate(ctx.expand(6, -1), state).numpy()
    # experts: 0 = "go to the blue goal", 1 = "go to the red goal"
    assert (before.argmax(1) == 1).all(), before
    assert (after.argmax(1) == 0).all(), after


def test_the_graph_hosts_the_tmaze(tmp_path):
    """Simulator, context and gating-policy nodes run the T-maze with the committed bundle."""
    from graph_helpers import Probe, publish_from_another_process
    from lexpol_nodes.graph import Graph

    graph = Graph(str(TMAZE / "bundle"), "tmaze-red-then-blue", log_dir=tmp_path)
    probe = Probe()
    try:
        probe.spin_until(lambda: probe.node.count_subscribers("/task_description") > 0
                         and probe.node.count_publishers("/gated_action") > 0, 90, "the graph")
        publish_from_another_process("go to the red goal, then the blue goal")
        probe.spin_until(lambda: probe.contexts, 30, "the context")
        ctx = probe.contexts[-1][1]
        assert ctx.resolved_task == "tmaze-red-then-blue"
        probe.spin_until(lambda: sum(e.context_revision == ctx.revision
                                     for e in probe.episodes) >= 3, 60, "three episodes")
        episodes = [e for e in probe.episodes if e.context_revision == ctx.revision][:3]
        assert all(e.success and e.task == "tmaze-red-then-blue" for e in episodes)
        acts = [a for a in probe.actions if not a.hold and a.episode_id == episodes[0].episode_id]
        assert len(acts[0].action) == 2 and list(acts[0].expert_names) == ["go-blue", "go-red"]
        assert graph.alive()
    finally:
        probe.close()
        graph.stop()


def test_both_settings_run_on_a_tiny_budget(tmp_path):
    """`lexpol tmaze` and `--end-to-end` with a tiny budget: every file written, bundle loadable."""
    import json

    from lexpol.bundle import load_bundle
    from lexpol.tmaze import TMazeConfig, run_end_to_end, run_seeds

    cfg = TMazeConfig(expert_steps=300, gate_steps=300, init_steps=100, batch=32,
                      eval_every=150, hidden=(16, 16), out_dir=str(tmp_path))
    seeds = run_seeds(cfg, [0, 1])
    assert [r["seed"] for r in seeds["seeds"]] == [0, 1] and seeds["shown_seed"] in (0, 1)
    table = (tmp_path / "seeds.md").read_text()
    assert "| 0 |" in table and "| 1 |" in table and "+-" in table
    seed0 = tmp_path / "seed0"
    summary = json.loads((seed0 / "summary.json").read_text())
    finished = (seed0 / "summary.json").stat().st_mtime_ns
    assert run_seeds(cfg, [0, 1])["seeds"] == seeds["seeds"]  # resumed: nothing ran again
    assert (seed0 / "summary.json").stat().st_mtime_ns == finished
    for name in ("experts.pt", "gate.pt", "summary.json", "gate_map.png", "curves.png"):
        assert (seed0 / name).is_file(), name
    assert set(summary["expert_success"]) == {"blue", "red"}
    assert summary["kept_step"]["red"] in (150, 300)  # the best of the two evaluations
    assert summary["composite_success_100"] == seeds["seeds"][0]["composite"]
    policy = load_bundle(seed0 / "bundle", obs_dim=3, act_dim=2)  # the T-maze scene
    assert list(policy.expert_names) == ["go-blue", "go-red"]

    e2e = run_end_to_end(TMazeConfig(**{**summary["config"], "hidden": (16, 16)}),
                         separate_experts=seed0 / "experts.pt")
    for name in ("e2e_experts.pt", "e2e_gate.pt", "e2e_summary.json", "e2e_gate_map.png",
                 "e2e_curves.png"):
        assert (seed0 / name).is_file(), name
    cos = e2e["action_cosine_e2e_vs_separate"]
    assert all(-1.0 <= v <= 1.0 for row in cos.values() for v in row.values())
    assert json.loads((seed0 / "e2e_summary.json").read_text())["gate_minutes"] >= 0


def test_a_trainer_hands_on_its_best_evaluated_expert(monkeypatch):
    """The evaluation scores are forced (1.0 at the first evaluation, 0.0 later); training, the
    env and the kept weights are real: the expert handed on acts as it did at the first one."""
    import lexpol.tmaze as tmaze
    from lexpol.sac import SAC

    probe = torch.tensor([[0.0, 0.8, 0.0], [0.5, 0.85, 1.0], [0.0, -0.5, 0.0]])
    seen = []

    def scripted_score(act, task, episodes=20, seed=10_000):
        seen.append(act(probe.numpy()))
        return 1.0 if len(seen) == 1 else 0.0

    monkeypatch.setattr(tmaze, "evaluate_tmaze", scripted_score)
    cfg = tmaze.TMazeConfig(init_steps=50, batch=32, eval_every=100, hidden=(16, 16))
    torch.manual_seed(0)
    agent = SAC(tmaze._sac_config(cfg, num_experts=1), torch.randn(1, 384), obs_dim=3, act_dim=2)
    curve, kept = tmaze._train(agent, "red", 300, cfg, "test", np.random.default_rng(0),
                               agent.actor.experts)
    assert [s for _, s in curve] == [1.0, 0.0, 0.0] and kept == 100
    handed_on = np.stack([agent.act(o.numpy()[None], np.zeros(1, int), deterministic=True)[0]
                          for o in probe])
    np.testing.assert_allclose(handed_on, seen[0], atol=1e-6)
    assert not np.allclose(handed_on, seen[-1], atol=1e-3)  # training did move it


def test_best_snapshot_keeps_the_latest_of_equal_scores():
    from lexpol.run_folder import BestSnapshot

    net = torch.nn.Linear(2, 2)
    best = BestSnapshot(net)
    states = []
    for step, score in enumerate([0.2, 0.5, 0.5, 0.1]):
        with torch.no_grad():
            net.weight.add_(1.0)
        states.append(net.weight.clone())
        best.offer(step, score)
    best.restore()
    assert best.step == 2 and best.score == 0.5
    torch.testing.assert_close(net.weight, states[2])

"""DAgger distillation of the scripted controllers (lexpol.distill), on tiny budgets."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import torch

from lexpol.bundle import load_bundle
from lexpol.distill import DaggerData, DistillConfig, collect_round, fit_student, train_distill
from lexpol.envs import make_vector_env
from lexpol.evaluation import LearningCurve
from lexpol.experts import ScriptedExperts
from lexpol.models import GatingNetwork, GaussianExperts, LexpolActor
from lexpol.spaces import ACT_DIM, OBS_DIM

TASKS = ("reach-v3", "drawer-open-v3")


def _action_error(actor: LexpolActor, data: DaggerData, ctx: list[torch.Tensor]) -> float:
    with torch.no_grad():
        c = torch.stack([ctx[t][x] for t, x in zip(data.task, data.text, strict=True)])
        a = actor.deterministic(torch.from_numpy(data.obs), c)
    return float(((a - torch.from_numpy(data.target).clamp(-0.99, 0.99)) ** 2).mean())


@pytest.mark.parametrize("loss", ["mse", "l1"])
def test_a_dagger_round_lowers_the_action_error_on_fixed_states(encoder, loss):
    """One round (student rollouts labelled by the teacher, then the fit) lowers the student's
    error against the teacher on states it was not fitted on, with either action loss."""
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    cfg = DistillConfig(benchmark="reach-v3", episodes_per_round=2, updates_per_round=150,
                        batch=256, paraphrases=True, loss=loss)
    teacher = ScriptedExperts(TASKS)
    ctx = [torch.as_tensor(encoder.encode(["Reach the goal.", "Move to the goal."])),
           torch.as_tensor(encoder.encode(["Open a drawer.", "Pull the drawer open."]))]
    actor = LexpolActor(GaussianExperts(2, OBS_DIM, ACT_DIM, (64, 64)),
                        GatingNetwork(encoder.dim, 2, (16,)))
    actor.gate.fit_normalizer(torch.cat(ctx))
    opt = torch.optim.Adam(actor.parameters(), lr=cfg.lr)
    envs = make_vector_env(",".join(TASKS), seed=3, terminate_on_success=True)
    fixed = DaggerData(2)
    collect_round(actor, teacher, envs, ctx, 1.0, cfg, rng, fixed)  # held-out states
    data = DaggerData(2)
    added = collect_round(actor, teacher, envs, ctx, 0.5, cfg, rng, data)  # teacher or student
    envs.close()
    assert added == len(data) > 0
    assert set(data.task) == {0, 1} and set(data.text) == {0, 1}  # both tasks, paraphrases drawn
    before = _action_error(actor, fixed, ctx)
    fit_student(actor, opt, data, ctx, cfg, rng)
    after = _action_error(actor, fixed, ctx)
    assert after < 0.6 * before, (before, after)
    with pytest.raises(ValueError, match="loss must be one of"):
        fit_student(actor, opt, data, ctx, DistillConfig(loss="huber"), rng)


def test_balanced_batches_take_the_same_number_of_states_from_every_task():
    data = DaggerData(3)
    data.add(np.zeros((100, OBS_DIM)), np.array([0] * 90 + [1] * 9 + [2]), np.zeros(100, int),
             np.zeros((100, ACT_DIM)))
    rows = data.balanced_batches(30, 4, np.random.default_rng(0))
    assert rows.shape == (4, 30)
    for batch in rows:
        assert np.bincount(data.task[batch], minlength=3).tolist() == [10, 10, 10]


def test_distill_hands_on_the_best_round_and_resumes(tmp_path):
    """A tiny run writes a bundle from its best-evaluated round (the manifest says which), and a
    second call with more rounds continues from the checkpoint instead of starting again."""
    cfg = DistillConfig(benchmark="reach-v3", rounds=2, episodes_per_round=1,
                        updates_per_round=20, batch=64, expert_hidden=(32,), eval_episodes=2,
                        out_dir=str(tmp_path / "run"))
    first = train_distill(cfg, progress=False)
    assert first["rounds"] == 2
    curve = [r.mean for r in LearningCurve.read_csv(tmp_path / "run" / "curve.csv").results]
    assert first["best_mean_success"] == max(curve)
    bundle = load_bundle(tmp_path / "run" / "bundle")
    assert bundle.metadata["round"] == first["best_round"] == 1 + int(np.argmax(curve))
    assert bundle.tasks == ("reach-v3",) and bundle.expert_names == ("expert-0",)

    cfg.rounds = 3
    second = train_distill(cfg, progress=False)
    assert second["rounds"] == 3
    assert second["states"] > first["states"]
    assert len((tmp_path / "run" / "curve.csv").read_text().splitlines()) == 1 + 3


def test_lexpol_distill_refuses_another_trainers_config(tmp_path):
    config = tmp_path / "sac.yaml"
    config.write_text("algorithm: sac\n")
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "distill", str(config)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode != 0
    assert "algorithm 'sac'" in out.stderr and "lexpol train" in out.stderr


def test_lexpol_distill_defaults_print_the_distill_options():
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "distill", "--defaults"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "algorithm: \"distill\"" in out.stdout and "beta_decay" in out.stdout


def test_a_deterministic_run_replays_bit_for_bit(tmp_path):
    """``deterministic: true``: two runs of one config give the same weights (own processes, as
    the option changes torch globally)."""
    from safetensors.torch import load_file

    config = tmp_path / "tiny.yaml"
    config.write_text("algorithm: distill\nbenchmark: reach-v3\nrounds: 1\nepisodes_per_round: 1\n"
                      "updates_per_round: 20\nbatch: 64\nexpert_hidden: [32]\neval_episodes: 1\n"
                      "deterministic: true\n")
    weights = []
    for run in ("a", "b"):
        out = subprocess.run([sys.executable, "-m", "lexpol.cli", "distill", str(config), "--out",
                              str(tmp_path / run)], capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr
        weights.append(load_file(str(tmp_path / run / "bundle" / "weights.safetensors")))
    assert weights[0].keys() == weights[1].keys()
    for key in weights[0]:
        assert torch.equal(weights[0][key], weights[1][key]), key

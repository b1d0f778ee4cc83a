"""A short real gate training over frozen MT10 scripted experts (real MuJoCo, real encoder)."""

import numpy as np

from lexpol.bundle import load_bundle
from lexpol.catalogue import load_catalogue
from lexpol.gate_training import GateTrainConfig, train_gate


def test_gate_weight_moves_onto_a_solving_expert(tmp_path, mt10, encoder):
    # peg-insert-side: only its own controller solves it (expert-by-task matrix in the README).
    # pick-place: only its own controller solves it reliably (push reaches ~0.6).
    tasks = ["peg-insert-side-v3", "pick-place-v3"]
    cfg = GateTrainConfig(benchmark=",".join(tasks), expert_tasks=mt10, episodes_per_task=120,
                          lr=1e-2, batch_episodes=4, eval_every=1000, eval_episodes=1,
                          out_dir=str(tmp_path / "run"))
    cat = load_catalogue()
    texts = [cat.task(t).description for t in tasks]
    summary = train_gate(cfg, progress=False)
    policy = load_bundle(tmp_path / "run" / "bundle")
    weights = policy.gate_weights(encoder.encode(texts))
    own = [list(mt10).index(t) for t in tasks]
    assert summary["episodes_per_task"] == 120
    # before training the gate is near uniform (0.1 each); afterwards it prefers the solver
    for row, i, task in zip(weights, own, tasks, strict=True):
        assert row.argmax() == i, (task, np.round(row, 2))
        assert row[i] > 0.5, (task, np.round(row, 2))
    assert (tmp_path / "run" / "curve.csv").is_file() and (tmp_path / "run" / "curve.png").is_file()

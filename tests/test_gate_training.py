"""A short real gate training over frozen MT10 scripted experts (real MuJoCo, real encoder)."""

import json

import numpy as np
from conftest import COMMITTED_BUNDLE

from lexpol.bundle import load_bundle
from lexpol.catalogue import load_catalogue
from lexpol.gate_training import GateTrainConfig, train_gate

# Which expert solves which task: measured by `lexpol eval --routing` for the committed bundle.
MATRIX = json.loads((COMMITTED_BUNDLE / "report.json").read_text())["matrix"]


def test_gate_weight_moves_onto_a_solving_expert(tmp_path, mt10, encoder):
    # peg-insert-side: only its own controller solves it; reach: reach, push and pick-place do.
    tasks = ["peg-insert-side-v3", "reach-v3"]
    cfg = GateTrainConfig(benchmark=",".join(tasks), expert_tasks=mt10, episodes_per_task=120,
                          lr=1e-2, batch_episodes=4, eval_every=1000, eval_episodes=1,
                          out_dir=str(tmp_path / "run"))
    cat = load_catalogue()
    summary = train_gate(cfg, progress=False)
    policy = load_bundle(tmp_path / "run" / "bundle")
    assert summary["episodes_per_task"] == 120
    weights = policy.gate_weights(encoder.encode([cat.task(t).description for t in tasks]))
    solves = np.array(MATRIX["solves"])
    for row, task in zip(weights, tasks, strict=True):
        solvers = [i for i, ok in enumerate(solves[MATRIX["tasks"].index(task)]) if ok]
        # before training the gate is near uniform (0.1 each); afterwards a solver has the mass
        assert row[solvers].sum() > 0.5, (task, np.round(row, 2))
        assert row.argmax() in solvers, (task, np.round(row, 2))
    peg = list(mt10).index("peg-insert-side-v3")
    assert weights[0, peg] > 0.5
    assert (tmp_path / "run" / "curve.csv").is_file() and (tmp_path / "run" / "curve.png").is_file()

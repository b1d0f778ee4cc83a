"""The same leave-one-set-out cross-validation as ``cross_validation.py``, for the MT50 gate: for
each test set the committed gate's config is refit from the committed bandit statistics twice,
on catalogue 1.6's training texts and on those plus every other set but A and AD (each line a
paraphrase of its task), and each is scored by the rollout-free routing estimate of
``catalogue-1.7-tried/routing_estimate.py`` over canonical (used to choose, never a success).
Run it, as ``cross_validation.py``, in a checkout of commit 0efc6ce:

    PYTHONPATH=/tmp/lexpol-0efc6ce/training python \\
        training/results/mt50-scripted-gate/catalogue-1.8/gate_cross_validation.py
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
from unittest import mock

import numpy as np

import lexpol.gate_training as gate_training
from lexpol.catalogue import load_catalogue, load_heldout_sets
from lexpol.config import load_config
from lexpol.encoder import TextEncoder

CONFIG = "training/lexpol/configs/mt50-scripted-gate.yaml"
BANDIT = "training/results/mt50-scripted-gate/bandit.csv"
MATRIX = "training/results/mt50-scripted-gate/expert_by_task.csv"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--test", default="R,S,T,U,V,W,X,Y,Z,AA,AB,AC", help="test sets, by name")
    args = p.parse_args()
    cat = load_catalogue()
    assert cat.version == "1.6", "run it at commit 0efc6ce (see the module doc)"
    cfg = load_config(gate_training.GateTrainConfig, CONFIG)
    sets = load_heldout_sets()
    tasks = cat.benchmark("MT50")
    encoder = TextEncoder(cfg.encoder)
    with open(MATRIX) as f:
        rows = list(csv.reader(f))

    def estimate(policy, lines) -> float:
        columns = [rows[0][1:].index(name) for name in policy.expert_names]
        success = {r[0]: np.array([float(x) for x in r[1:]])[columns] for r in rows[1:]}
        weights = policy.gate_weights(encoder.encode([x for _, x in lines]))
        return float(np.mean([w @ success[t] for w, (t, _) in zip(weights, lines, strict=True)]))

    def refit(extra: list[str]):
        added = {t: [x for k in extra for task, x in sets[k] if task == t] for t in tasks}
        catalogue = dataclasses.replace(cat, tasks={
            n: dataclasses.replace(t, paraphrases=(*t.paraphrases, *added.get(n, [])))
            for n, t in cat.tasks.items()})
        with mock.patch.object(gate_training, "load_catalogue", lambda: catalogue):
            return gate_training.refit_gate(cfg, BANDIT)

    committed = refit([])
    canonical = [(t, cat.task(t).description) for t in tasks]
    base = estimate(committed, canonical)
    for name in args.test.split(","):
        other = refit([k for k in sets if k not in ("A", "AD", name)])
        before, after = estimate(committed, sets[name]), estimate(other, sets[name])
        print(f"set {name}: over canonical, committed {before / base:.3f}, trained on the other "
              f"sets {after / estimate(other, canonical):.3f}", flush=True)


if __name__ == "__main__":
    main()

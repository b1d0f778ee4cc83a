"""Would the resolver and the MT50 gates gain from training on the held-out sets AD-BU, as
catalogue 1.8 gained from B-AC? A grouped cross-validation without rollouts: every held-out set
but A at catalogue 1.8 (AD-BU, and BV and BW, committed before it ran) in FOLDS folds of
consecutive sets; each fold's sets are resolved by the committed resolver (the
context node's: MiniLM +goal+words with the all-mpnet-base-v2 second opinion, catalogue 1.8's
training texts and the pair texts) and by one that also trains on the other folds' sets (each
line a plain paraphrase, weight 1), and routed by each committed gate refit from the committed
``bandit.csv`` on the same two text sets, scored by the rollout-free routing estimate of
``catalogue-1.7-tried/routing_estimate.py`` over canonical (used to choose, never a success).
Set A stays out of every fit. Run at catalogue 1.8 (commit c1c0972, the last with the sets' files),
ROS env sourced, from the root of a worktree of it:

    git worktree add /tmp/wt18 c1c0972 && cd /tmp/wt18 && export PYTHONPATH=/tmp/wt18/training
    python REPO/training/results/mt50-scripted-gate/catalogue-1.9/cross_validation.py
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import time
from unittest import mock

import numpy as np

import lexpol.gate_training as gate_training
from lexpol.catalogue import load_catalogue, load_heldout_sets
from lexpol.config import load_config
from lexpol.encoder import JointEncoder, TextEncoder
from lexpol.serving import PAIR_TEXT_WEIGHT, TaskClassifier, classifier_encoders

GATES = {"gate (MiniLM)": "training/lexpol/configs/mt50-scripted-gate.yaml",
         "gate (MiniLM+mpnet)": "training/lexpol/configs/mt50-scripted-gate-minilm-mpnet.yaml"}
BANDIT = "training/results/mt50-scripted-gate/bandit.csv"
MATRIX = "training/results/mt50-scripted-gate/expert_by_task.csv"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--folds", type=int, default=11, help="number of folds of consecutive sets")
    p.add_argument("--no-gates", action="store_true", help="the resolver only")
    args = p.parse_args()
    cat = load_catalogue()
    assert cat.version == "1.8", "run it at catalogue 1.8 (see the module doc)"
    tasks = cat.benchmark("MT50")
    sets = {k: v for k, v in load_heldout_sets().items() if k != "A"}
    names = list(sets)
    folds = [names[len(names) * i // args.folds:len(names) * (i + 1) // args.folds]
             for i in range(args.folds)]
    opposite = {t: cat.opposites.get(t) for t in tasks}

    resolver_encoder = JointEncoder.of([TextEncoder("all-MiniLM-L6-v2+goal+words"),
                                        *(TextEncoder(e) for e in classifier_encoders("MT50"))])
    train = [(tasks.index(t), x) for t in tasks for x in cat.task(t).training_texts]
    pairs = cat.pair_texts(tasks)
    base_x = resolver_encoder.encode([x for _, x in train] + [x for _, x in pairs])
    base_y = np.array([i for i, _ in train] + [tasks.index(t) for t, _ in pairs])
    base_w = np.concatenate([np.ones(len(train)), np.full(len(pairs), PAIR_TEXT_WEIGHT)])
    set_x = {k: resolver_encoder.encode([x for _, x in v]) for k, v in sets.items()}
    set_y = {k: np.array([tasks.index(t) for t, _ in v]) for k, v in sets.items()}

    def resolver(extra: list[str]) -> TaskClassifier:
        return TaskClassifier(np.vstack([base_x, *(set_x[k] for k in extra)]),
                              np.concatenate([base_y, *(set_y[k] for k in extra)]), len(tasks),
                              sample_weights=np.concatenate([base_w, *(np.ones(len(set_y[k]))
                                                                       for k in extra)]),
                              blocks=resolver_encoder.blocks)

    def resolved(classifier: TaskClassifier, name: str) -> tuple[int, int]:
        got = classifier.logits(set_x[name]).argmax(1)
        y = set_y[name]
        near = sum(opposite[tasks[t]] == tasks[g] for t, g in zip(y, got, strict=True) if t != g)
        return int((got == y).sum()), int(near)

    with open(MATRIX) as f:
        rows = list(csv.reader(f))
    canonical = [(t, cat.task(t).description) for t in tasks]

    def estimate(policy, encoder, lines) -> float:
        columns = [rows[0][1:].index(name) for name in policy.expert_names]
        success = {r[0]: np.array([float(x) for x in r[1:]])[columns] for r in rows[1:]}
        weights = policy.gate_weights(encoder.encode([x for _, x in lines]))
        return float(np.mean([w @ success[t] for w, (t, _) in zip(weights, lines, strict=True)]))

    def gate(cfg, extra: list[str]):
        added = {t: [x for k in extra for task, x in sets[k] if task == t] for t in tasks}
        catalogue = dataclasses.replace(cat, tasks={
            n: dataclasses.replace(t, paraphrases=(*t.paraphrases, *added.get(n, [])))
            for n, t in cat.tasks.items()})
        with mock.patch.object(gate_training, "load_catalogue", lambda: catalogue):
            return gate_training.refit_gate(cfg, BANDIT)

    cfgs = {} if args.no_gates else {
        label: load_config(gate_training.GateTrainConfig, path) for label, path in GATES.items()}
    encoders = {label: TextEncoder(cfg.encoder) for label, cfg in cfgs.items()}
    committed_resolver = resolver([])
    committed_gates = {label: gate(cfg, []) for label, cfg in cfgs.items()}
    totals = np.zeros(4, int)
    worst = {label: [1.0, 1.0] for label in cfgs}
    print("set | resolver committed: own of 300 (near-opposite) | trained on the other folds | "
          + " | ".join(f"{label} committed / trained" for label in cfgs), flush=True)
    for fold in folds:
        start = time.time()
        rest = [k for k in names if k not in fold]
        other = resolver(rest)
        other_gates = {label: gate(cfg, rest) for label, cfg in cfgs.items()}
        for name in fold:
            before, after = resolved(committed_resolver, name), resolved(other, name)
            totals += [*before, *after]
            cells = []
            for label in cfgs:
                enc = encoders[label]
                b = (estimate(committed_gates[label], enc, sets[name])
                     / estimate(committed_gates[label], enc, canonical))
                a = (estimate(other_gates[label], enc, sets[name])
                     / estimate(other_gates[label], enc, canonical))
                worst[label] = [min(worst[label][0], b), min(worst[label][1], a)]
                cells.append(f"{b:.3f} / {a:.3f}")
            print(f"{name} | {before[0]} ({before[1]}) | {after[0]} ({after[1]}) | "
                  + " | ".join(cells), flush=True)
        print(f"  (fold {' '.join(fold)}: {time.time() - start:.0f} s)", flush=True)
    lines = sum(len(y) for y in set_y.values())
    print(f"all {len(names)} sets, {lines} lines: resolver committed {totals[0]} ({totals[1]}), "
          f"trained on the other folds {totals[2]} ({totals[3]})")
    for label, (b, a) in worst.items():
        print(f"{label}: lowest set over canonical, committed {b:.3f}, trained {a:.3f}")


if __name__ == "__main__":
    main()

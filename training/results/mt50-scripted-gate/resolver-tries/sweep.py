"""The context node's resolver on every held-out set, with one thing changed: prints each set's
near-opposite misses and the total of lines resolved to their own task. Run from the repo root
with the ROS env sourced, e.g.

    python training/results/mt50-scripted-gate/resolver-tries/sweep.py            # committed
    python .../sweep.py --encoder all-MiniLM-L6-v2+goal+words --encoder MPNET+goal+words
    python .../sweep.py --pair-texts .../pair_texts_widened.tsv --l2 1e-2 --two-stage 0.25

``MPNET`` is the all-mpnet-base-v2 folder assembled as this folder's README says."""

from __future__ import annotations

import argparse
from unittest import mock

import numpy as np

import lexpol.serving as serving
from lexpol.catalogue import load_catalogue, load_heldout_sets, read_task_texts
from lexpol.encoder import TextEncoder


class Concatenated:
    """Several encoders' features side by side (the classifier standardises each column)."""

    def __init__(self, encoders: list[TextEncoder]) -> None:
        self.encoders = encoders

    def read_as(self, text: str) -> str:
        return self.encoders[0].read_as(text)

    def encode(self, texts):
        return np.concatenate([e.encode(texts) for e in self.encoders], axis=-1)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--encoder", action="append", help="repeat to concatenate features")
    p.add_argument("--pair-weight", type=float, default=serving.PAIR_TEXT_WEIGHT)
    p.add_argument("--pair-texts", help="task<TAB>text file instead of lexpol/data/pair_texts.tsv")
    p.add_argument("--l2", type=float, default=1e-3, help="the classifier's penalty")
    p.add_argument("--two-stage", type=float, metavar="WEIGHT",
                   help="then a per-pair two-task classifier (pair texts at WEIGHT) decides "
                        "between a pair's tasks")
    p.add_argument("--sets", default="ABCDEFGHIJKLM", help="held-out sets by letter")
    p.add_argument("--set", action="append", default=[], metavar="NAME",
                   help="a held-out set by name (AA, ...); repeat for more")
    args = p.parse_args()
    cat = load_catalogue()
    encoders = [TextEncoder(e) for e in (args.encoder or ["all-MiniLM-L6-v2+goal+words"])]
    encoder = encoders[0] if len(encoders) == 1 else Concatenated(encoders)
    pairs = cat.pair_texts(cat.benchmark("MT50"))
    if args.pair_texts:
        pairs = read_task_texts(args.pair_texts)
    fit = serving.TaskClassifier.__init__

    def with_l2(self, x, y, n, l2=None, sample_weights=None):
        fit(self, x, y, n, l2=args.l2, sample_weights=sample_weights)

    with mock.patch.object(serving.TaskClassifier, "__init__", with_l2), \
            mock.patch.object(type(cat), "pair_texts", lambda self, tasks: pairs):
        resolver = serving.ContextResolver(encoder, "MT50", pair_weight=args.pair_weight)
        tasks = resolver.tasks
        binary = {}
        if args.two_stage is not None:
            emb = encoder.encode([x for _, x in pairs])
            owner = np.array([tasks.index(t) for t, _ in pairs])
            train, train_owner = resolver._index, resolver._owners
            for a, b in {tuple(sorted(p)) for p in cat.opposites.items()}:
                ia, ib = tasks.index(a), tasks.index(b)
                m1, m2 = np.isin(train_owner, [ia, ib]), np.isin(owner, [ia, ib])
                x = np.vstack([train[m1], emb[m2]])
                y = np.concatenate([train_owner[m1] == ib, owner[m2] == ib]).astype(int)
                w = np.concatenate([np.ones(m1.sum()), np.full(m2.sum(), args.two_stage)])
                binary[ia] = binary[ib] = (ia, ib, serving.TaskClassifier(x, y, 2,
                                                                           sample_weights=w))
    total = near_total = lines = 0
    per_set = []
    for name, heldout in load_heldout_sets().items():
        if name not in {*args.sets, *args.set}:
            continue
        own = near = 0
        for task, text in heldout:
            emb = encoder.encode(text)
            k = int(resolver.classifier.probabilities(emb).argmax())
            if k in binary:
                ia, ib, pair_model = binary[k]
                k = ib if pair_model.probabilities(emb)[1] > 0.5 else ia
            got = tasks[k]
            own += got == task
            if got != task and cat.opposites.get(task) == got:
                near += 1
                print(f"  set {name}: {task} {text!r} -> {got}  (near-opposite)")
        total, near_total, lines = total + own, near_total + near, lines + len(heldout)
        per_set.append(f"{name} {near}")
    print(f"own task {total}/{lines}, near-opposite misses {near_total} "
          f"(per set: {', '.join(per_set)})")


if __name__ == "__main__":
    main()

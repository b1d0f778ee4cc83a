"""Would the context node's resolver gain from training on the older held-out sets? A
leave-one-set-out cross-validation, without rollouts: each test set is resolved by the
committed classifier (catalogue 1.6's training texts and the pair texts) and by one that also
trains on every other set but A and AD (held out from 1.8), each line at WEIGHT of a training
text. Prints each set's own task of 300 (near-opposite misses). It needs the sets as they were
before catalogue 1.8 trained on them, so run it in a checkout of commit 0efc6ce, from the repo
root with the ROS env sourced:

    git worktree add /tmp/lexpol-0efc6ce 0efc6ce
    PYTHONPATH=/tmp/lexpol-0efc6ce/training python \\
        training/results/mt50-scripted-gate/catalogue-1.8/cross_validation.py --weight 1
"""

from __future__ import annotations

import argparse

import numpy as np

import lexpol.serving as serving
from lexpol.catalogue import load_catalogue, load_heldout_sets
from lexpol.encoder import TextEncoder


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--weight", type=float, default=1.0, help="a set line's weight in the fit")
    p.add_argument("--test", default="R,S,T,U,V,W,X,Y,Z,AA,AB,AC", help="test sets, by name")
    args = p.parse_args()
    cat = load_catalogue()
    assert cat.version == "1.6", "run it at commit 0efc6ce (see the module doc)"
    encoder = TextEncoder("all-MiniLM-L6-v2+goal+words")
    tasks = cat.benchmark("MT50")
    train = [(i, x) for i, t in enumerate(tasks) for x in cat.task(t).training_texts]
    pairs = cat.pair_texts(tasks)
    base_x = [encoder.encode([x for _, x in train]), encoder.encode([x for _, x in pairs])]
    base_y = [np.array([i for i, _ in train]), np.array([tasks.index(t) for t, _ in pairs])]
    base_w = [np.ones(len(train)), np.full(len(pairs), serving.PAIR_TEXT_WEIGHT)]
    sets = {name: (encoder.encode([x for _, x in lines]),
                   np.array([tasks.index(t) for t, _ in lines]))
            for name, lines in load_heldout_sets().items()}
    opposite = np.array([tasks.index(cat.opposites.get(t, t)) for t in tasks])

    def fit(extra: list[str]) -> serving.TaskClassifier:
        x = np.vstack([*base_x, *(sets[k][0] for k in extra)])
        y = np.concatenate([*base_y, *(sets[k][1] for k in extra)])
        w = np.concatenate([*base_w, *(np.full(len(sets[k][1]), args.weight) for k in extra)])
        return serving.TaskClassifier(x, y, len(tasks), sample_weights=w)

    def score(classifier: serving.TaskClassifier, name: str) -> tuple[int, int]:
        x, y = sets[name]
        got = (((x - classifier.mean) / classifier.std) @ classifier.w + classifier.b).argmax(1)
        return int((got == y).sum()), int(((got != y) & (opposite[y] == got)).sum())

    committed = fit([])
    totals = {"committed": [0, 0], "trained on the other sets": [0, 0]}
    for name in args.test.split(","):
        before = score(committed, name)
        after = score(fit([k for k in sets if k not in ("A", "AD", name)]), name)
        for key, (own, near) in zip(totals, (before, after), strict=True):
            totals[key][0] += own
            totals[key][1] += near
        print(f"set {name}: committed {before[0]} ({before[1]}), trained on the other sets "
              f"{after[0]} ({after[1]})", flush=True)
    lines = sum(len(sets[k][1]) for k in args.test.split(","))
    for key, (own, near) in totals.items():
        print(f"{key}: own task {own}/{lines}, near-opposite misses {near}")


if __name__ == "__main__":
    main()

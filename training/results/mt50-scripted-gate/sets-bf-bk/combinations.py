"""Ways to combine MiniLM's and all-mpnet-base-v2's task classifiers, on MT50 held-out sets:
own-task hits and near-opposite misses per set for MiniLM alone, mpnet alone, both encoders'
features side by side in one classifier, and each encoder's own classifier with their logits
summed at several weights (``python .../combinations.py [SET ...]``, default every set; ROS env
sourced). The features come through the embedding caches and the fits through the classifier
cache, as the context node's do; a text that is a task's name is not read as that task here."""

from __future__ import annotations

import sys

import numpy as np

from lexpol.catalogue import load_catalogue, load_heldout_sets, task_texts
from lexpol.encoder import TextEncoder
from lexpol.serving import PAIR_TEXT_WEIGHT, TaskClassifier

CHUNK = 40  # texts encoded at once: a list of 256 or more is cached as a list, not text by text


def main() -> None:
    cat = load_catalogue()
    tasks = cat.benchmark("MT50")
    encoders = {"mini": TextEncoder("all-MiniLM-L6-v2+goal+words"),
                "mp": TextEncoder("all-mpnet-base-v2+goal+words")}
    texts = [x for t in tasks for x in cat.task(t).training_texts]
    owners = [i for i, t in enumerate(tasks) for _ in cat.task(t).training_texts]
    pairs = cat.pair_texts(tasks)
    y = np.array(owners + [tasks.index(t) for t, _ in pairs])
    weights = np.concatenate([np.ones(len(texts)), np.full(len(pairs), PAIR_TEXT_WEIGHT)])
    train = {n: np.vstack([e.encode(texts), e.encode([x for _, x in pairs])])
             for n, e in encoders.items()}
    sets = sys.argv[1:] or list(load_heldout_sets())
    heldout = {}
    for s in sets:
        lines = task_texts(s, tasks)
        xs = [x for _, x in lines]
        heldout[s] = (np.array([tasks.index(t) for t, _ in lines]),
                      {n: np.vstack([e.encode(xs[i:i + CHUNK]) for i in range(0, len(xs), CHUNK)])
                       for n, e in encoders.items()})
    opposite = np.array([tasks.index(cat.opposites[t]) if t in cat.opposites else -1
                         for t in tasks])

    def fit(x: np.ndarray) -> TaskClassifier:
        return TaskClassifier(x, y, len(tasks), sample_weights=weights)

    mini, mp = fit(train["mini"]), fit(train["mp"])
    both = fit(np.hstack([train["mini"], train["mp"]]))
    ways = {
        "MiniLM alone": lambda f: mini.logits(f["mini"]),
        "mpnet alone": lambda f: mp.logits(f["mp"]),
        "side by side": lambda f: both.logits(np.hstack([f["mini"], f["mp"]])),
    }
    for beta in (0.25, 0.5, 1.0):
        ways[f"MiniLM + {beta} x mpnet (logits)"] = (
            lambda f, b=beta: mini.logits(f["mini"]) + b * mp.logits(f["mp"]))
    for beta in (0.5, 1.0):
        ways[f"side by side + {beta} x MiniLM (logits)"] = (
            lambda f, b=beta: both.logits(np.hstack([f["mini"], f["mp"]]))
            + b * mini.logits(f["mini"]))
    for name, score in ways.items():
        own = near = 0
        per = []
        for s in sets:
            truth, feats = heldout[s]
            pred = score(feats).argmax(1)
            hit = pred == truth
            o, n = int(hit.sum()), int((~hit & (pred == opposite[truth])).sum())
            own, near = own + o, near + n
            per.append(f"{s}:{o}({n})")
        print(f"{name}: own {own}/{300 * len(sets)} near-opp {near} | {' '.join(per)}",
              flush=True)


if __name__ == "__main__":
    main()

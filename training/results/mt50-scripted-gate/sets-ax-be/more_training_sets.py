"""The context node's classifier also fit on held-out sets TRAIN, as if they were training texts
(weight 1, beside the catalogue's training and pair texts), measured on held-out sets TEST:

    python training/results/mt50-scripted-gate/sets-ax-be/more_training_sets.py AD,AE,... AX,AY,...

(from the repo root, ROS env sourced; an empty TRAIN "" is the committed classifier). Prints each
test set's own-task count and near-opposite misses."""

from __future__ import annotations

import argparse

import numpy as np

from lexpol.catalogue import load_catalogue, task_texts
from lexpol.encoder import TextEncoder
from lexpol.serving import PAIR_TEXT_WEIGHT, TaskClassifier


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("train", help="held-out sets to fit on as well (AD,AE,...; '' for none)")
    p.add_argument("test", help="held-out sets to measure on (AX,AY,...)")
    args = p.parse_args()
    catalogue = load_catalogue()
    tasks = catalogue.benchmark("MT50")
    encoder = TextEncoder("all-MiniLM-L6-v2+goal+words")
    rows = [(t, text, 1.0) for t in tasks for text in catalogue.task(t).training_texts]
    rows += [(t, text, PAIR_TEXT_WEIGHT) for t, text in catalogue.pair_texts(tasks)]
    rows += [(t, text, 1.0) for name in filter(None, args.train.split(","))
             for t, text in task_texts(name, tasks)]
    classifier = TaskClassifier(encoder.encode([text for _, text, _ in rows]),
                                np.array([tasks.index(t) for t, _, _ in rows]), len(tasks),
                                sample_weights=np.array([w for _, _, w in rows]))
    own = near = lines = 0
    for name in args.test.split(","):
        pairs = task_texts(name, tasks)
        got = [tasks[int(classifier.probabilities(e).argmax())]
               for e in encoder.encode([text for _, text in pairs])]
        misses = [(t, text, g) for (t, text), g in zip(pairs, got, strict=True) if g != t]
        opposite = [m for m in misses if catalogue.opposites.get(m[0]) == m[2]]
        own, near, lines = own + len(pairs) - len(misses), near + len(opposite), lines + len(pairs)
        print(f"{name}: {len(pairs) - len(misses)}/{len(pairs)}, near-opposite misses "
              f"{len(opposite)}")
        for task, text, g in opposite:
            print(f"  {task:28s} {text!r} -> {g}")
    print(f"fit also on {args.train or 'no held-out set'}: own task {own}/{lines}, "
          f"near-opposite misses {near}")


if __name__ == "__main__":
    main()

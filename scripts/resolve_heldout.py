"""How the context node's task resolution handles the held-out phrasings: prints, for a
benchmark and each resolution (the classifier the node uses, and the nearest training text), how
many resolve to their own task and every miss (``python scripts/resolve_heldout.py MT50``). The
phrasings are never trained on (lexpol/data/heldout_paraphrases.yaml). Misses between two tasks
that undo each other (:data:`NEAR_OPPOSITES`: lock/unlock, open/close, in/out, on/off, push/pull)
are marked and counted."""

from __future__ import annotations

import argparse

from lexpol.catalogue import load_catalogue, load_heldout, read_task_texts
from lexpol.encoder import DEFAULT_ENCODER, WORDS_SUFFIX, TextEncoder
from lexpol.serving import RESOLUTIONS, ContextResolver

NEAR_OPPOSITES = frozenset(frozenset(pair) for pair in [
    ("door-lock-v3", "door-unlock-v3"), ("door-open-v3", "door-close-v3"),
    ("drawer-open-v3", "drawer-close-v3"), ("window-open-v3", "window-close-v3"),
    ("faucet-open-v3", "faucet-close-v3"), ("assembly-v3", "disassemble-v3"),
    ("peg-insert-side-v3", "peg-unplug-side-v3"), ("coffee-push-v3", "coffee-pull-v3"),
    ("stick-push-v3", "stick-pull-v3"), ("handle-press-v3", "handle-pull-v3"),
    ("handle-press-side-v3", "handle-pull-side-v3"), ("plate-slide-v3", "plate-slide-back-v3"),
    ("plate-slide-side-v3", "plate-slide-back-side-v3"), ("push-v3", "push-back-v3"),
])
"""Pairs of MT50 tasks whose goals undo each other: a miss between them sends the arm the wrong
way."""


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("benchmark", nargs="?", default="MT50")
    p.add_argument("--texts", metavar="TSV", help="task<TAB>text lines instead of the catalogue's "
                   "held-out phrasings")
    p.add_argument("--encoder", default=DEFAULT_ENCODER, help=f"encoder id (default "
                   f"{DEFAULT_ENCODER}; {DEFAULT_ENCODER}{WORDS_SUFFIX} adds the word features)")
    args = p.parse_args()
    tasks = load_catalogue().benchmark(args.benchmark)
    encoder = TextEncoder(args.encoder)
    for resolution in RESOLUTIONS:
        resolver = ContextResolver(encoder, args.benchmark, resolution)
        if args.texts:
            pairs = read_task_texts(args.texts, tasks)
        else:
            pairs = [(t, text) for t, texts in load_heldout().items() if t in tasks
                     for text in texts]
        misses = [(t, text, got) for t, text in pairs
                  if (got := resolver.resolve(text).task) != t]
        opposite = [frozenset((t, got)) in NEAR_OPPOSITES for t, _, got in misses]
        print(f"{args.benchmark}, {encoder.encoder_id}, {resolution}: "
              f"{len(pairs) - len(misses)}/{len(pairs)} held-out phrasings resolve to their own "
              f"task; misses to the near-opposite task: {sum(opposite)}")
        for (task, text, got), opp in zip(misses, opposite, strict=True):
            print(f"  {task:28s} {text!r} -> {got}{'  (near-opposite)' if opp else ''}")


if __name__ == "__main__":
    main()

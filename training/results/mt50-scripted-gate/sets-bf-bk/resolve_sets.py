"""The context node's MT50 resolver (its default second opinions) on held-out sets: own-task
hits, near-opposite misses and every miss per set, as ``scripts/resolve_heldout.py MT50
--resolution classifier`` prints them, with each set encoded first in chunks small enough for
the embedding cache to keep text by text (``python .../resolve_sets.py SET ...``)."""

from __future__ import annotations

import sys
import time

from lexpol.catalogue import load_catalogue, task_texts
from lexpol.encoder import TextEncoder
from lexpol.serving import ContextResolver, classifier_encoders

CHUNK = 40


def main() -> None:
    cat = load_catalogue()
    tasks = cat.benchmark("MT50")
    encoder = TextEncoder("all-MiniLM-L6-v2+goal+words")
    others = [TextEncoder(e) for e in classifier_encoders("MT50")]
    resolver = ContextResolver(encoder, "MT50", classifier_encoders=others)
    total = total_near = 0
    for s in sys.argv[1:]:
        start = time.time()
        lines = task_texts(s, tasks)
        xs = [x for _, x in lines]
        for e in (encoder, *others):
            for i in range(0, len(xs), CHUNK):
                e.encode(xs[i:i + CHUNK])
        misses = [(t, x, got) for t, x in lines if (got := resolver.resolve(x).task) != t]
        near = [m for m in misses if cat.opposites.get(m[0]) == m[2]]
        total += len(lines) - len(misses)
        total_near += len(near)
        print(f"== {s}: {len(lines) - len(misses)}/{len(lines)} near-opp {len(near)}  "
              f"({time.time() - start:.0f} s)", flush=True)
        for m in misses:
            print(f"  {'OPP ' if m in near else '    '}{m[0]:24s} {m[1]!r} -> {m[2]}", flush=True)
    print(f"TOTAL own {total} near-opp {total_near}")


if __name__ == "__main__":
    main()

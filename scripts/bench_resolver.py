"""What the MT50 task classifier's second encoder costs the context node: prints, in one run,
the resolver's start on warm caches (the catalogue's embeddings read back, the fit read back)
and the time to resolve one text it has not seen (every model forward pass done, no cache),
for the served encoder alone and with ``classifier_encoders`` (all-mpnet-base-v2+goal+words
beside it), and their ratios. The texts are set BG's first line per task. Run with the ROS env
sourced (``make bench-resolver``); the load average is printed: other work skews both sides."""

from __future__ import annotations

import argparse
import os
import statistics
import time

from lexpol.catalogue import load_catalogue, task_texts
from lexpol.encoder import TextEncoder
from lexpol.serving import ContextResolver, classifier_encoders


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--encoder", default="all-MiniLM-L6-v2+goal+words")
    p.add_argument("--texts", default="BV", help="held-out set whose first line per task is timed")
    args = p.parse_args()
    tasks = load_catalogue().benchmark("MT50")
    texts = list({task: text for task, text in reversed(task_texts(args.texts, tasks))}.values())
    print(f"load average {os.getloadavg()[0]:.1f}; {len(texts)} texts of set {args.texts}")
    results = {}
    for name, beside in (("alone", ()), ("with", classifier_encoders("MT50"))):
        encoders = [TextEncoder(args.encoder), *(TextEncoder(e) for e in beside)]
        for e in encoders:
            e.load()  # model loading is the same either way: not timed here
        start = time.perf_counter()
        resolver = ContextResolver(encoders[0], "MT50", classifier_encoders=encoders[1:])
        started = time.perf_counter() - start
        for e in encoders:
            e.cache = None  # every text and word encoded afresh, as for a new user's text
        times = []
        for text in texts:
            t0 = time.perf_counter()
            resolver.resolve(text)
            times.append(time.perf_counter() - t0)
        label = " + ".join(e.encoder_id for e in encoders)
        results[name] = (started, statistics.median(times), max(times))
        print(f"{label}: start {started:.2f} s; resolve median {1e3 * results[name][1]:.0f} ms, "
              f"max {1e3 * results[name][2]:.0f} ms")
    for i, what in enumerate(("start", "resolve median", "resolve max")):
        print(f"{what}: with / alone = {results['with'][i] / results['alone'][i]:.2f}")


if __name__ == "__main__":
    main()

"""Checks a draft held-out set before it is committed, for an author who must not see the texts
it is checked against (``python scripts/check_heldout_draft.py DRAFT.tsv``, ROS env sourced):
exactly 6 lines per MT50 task, no line twice, none repeating a training text, a pair text or a
line of a committed held-out set (up to case and punctuation: ``text_key``), and none within
sentence cosine 0.95 of a training text, a pair text or a committed held-out line
(all-MiniLM-L6-v2), so that a new set stays a clean test when older sets become training texts.
It prints only the draft's own flagged lines, never the text they collide with. ``--brief``
prints what an independent author is given instead: each MT50 task's name and one-line
description."""

from __future__ import annotations

import argparse
from collections import Counter

from lexpol.catalogue import known_texts, load_catalogue, read_task_texts, text_key
from lexpol.encoder import TextEncoder

LINES_PER_TASK = 6
MAX_COSINE = 0.95


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("draft", nargs="?", help="task<TAB>text file")
    p.add_argument("--brief", action="store_true", help="print the author's brief and stop")
    args = p.parse_args()
    cat = load_catalogue()
    tasks = cat.benchmark("MT50")
    if args.brief or not args.draft:
        print("".join(f"{t}\t{cat.task(t).description}\n" for t in tasks), end="")
        return
    draft = read_task_texts(args.draft)
    problems = []
    count = Counter(t for t, _ in draft)
    problems += [f"COUNT {t}: {count[t]} lines, need exactly {LINES_PER_TASK}"
                 for t in tasks if count[t] != LINES_PER_TASK]
    others = known_texts()
    seen = {text_key(x) for x in others}
    own = Counter(text_key(x) for _, x in draft)
    for t, x in draft:
        if text_key(x) in seen:
            problems.append(f"REPEAT {t}\t{x}   (an existing text says exactly this: rewrite)")
        if own[text_key(x)] > 1:
            problems.append(f"DUPLICATE {t}\t{x}   (twice in the draft)")
    known = TextEncoder("all-MiniLM-L6-v2").encode(list(others))  # cached: they change rarely
    encoder = TextEncoder("all-MiniLM-L6-v2", cache=False)  # drafts stay out of the cache
    cosine = (encoder.encode([x for _, x in draft]) @ known.T).max(1)
    problems += [f"TOO CLOSE {t}\t{x}   (cosine {c:.3f} >= {MAX_COSINE} to an existing text: "
                 "reword it more)" for (t, x), c in zip(draft, cosine, strict=True)
                 if c >= MAX_COSINE]
    for line in problems:
        print(line)
    print(f"{len(draft)} lines, {len(problems)} problems")


if __name__ == "__main__":
    main()

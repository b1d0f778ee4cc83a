"""Appends drafted training paraphrases to the task catalogue (``lexpol/data/tasks.yaml``),
decontaminated against the held-out sets (``python scripts/add_training_texts.py DRAFT.tsv ...``,
ROS env sourced). A draft is ``task<TAB>text`` lines, written by an author who saw only
``check_heldout_draft.py --brief``. A line is dropped when it repeats, up to case and punctuation
(``text_key``), a training text, a pair text, a held-out line or an earlier draft line, or when it
is within sentence cosine 0.95 (all-MiniLM-L6-v2) of a held-out line, so that no held-out set
is trained on. The kept lines go at the end of their task's paraphrase list, in draft order.
``--heldout-set NAME`` (repeatable) trains on a committed held-out set from then on: its lines
join as a draft's do, checked against the sets still held out, and its file
(``heldout_mt50_<name>.tsv``) is removed. Prints what each draft kept and dropped; ``--dry-run``
writes nothing."""

from __future__ import annotations

import argparse
import json
import re
from collections import Counter
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from lexpol.catalogue import known_texts, load_heldout_sets, read_task_texts, text_key
from lexpol.encoder import TextEncoder

MAX_COSINE = 0.95


def insert_paraphrases(yaml_text: str, new: dict[str, list[str]]) -> str:
    """``yaml_text`` (tasks.yaml) with ``new[task]`` appended to each task's paraphrase list,
    comments and layout kept."""
    lines = yaml_text.splitlines(keepends=True)
    out, task = [], None
    for line, nxt in zip(lines, [*lines[1:], ""], strict=True):
        out.append(line)
        if re.match(r"  [a-z0-9-]+:$", line.rstrip()):
            task = line.strip()[:-1]
        if line.startswith("      - ") and not nxt.startswith("      - "):  # a list's last item
            out += [f"      - {json.dumps(x, ensure_ascii=False)}\n" for x in new.get(task, [])]
    return "".join(out)


def decontaminate(draft: list[tuple[str, str]], held_vectors: np.ndarray, seen: set[str],
                  encoder: TextEncoder) -> tuple[list[tuple[str, str]], Counter]:
    """The ``(task, text)`` lines of ``draft`` to keep, and a count of those dropped by reason:
    a repeat (of ``seen``'s text keys, which grows with each line) or a line within cosine
    :data:`MAX_COSINE` of a held-out line (``held_vectors``: the encoder's unit vectors of the
    held-out lines)."""
    cosine = (encoder.encode([x for _, x in draft]) @ held_vectors.T).max(1)
    kept, dropped = [], Counter()
    for (task, text), c in zip(draft, cosine, strict=True):
        if text_key(text) in seen:
            dropped["repeat"] += 1
            print(f"  drop (repeat)        {task}\t{text}")
        elif c >= MAX_COSINE:
            dropped["near held-out"] += 1
            print(f"  drop (cosine {c:.3f}) {task}\t{text}")
        else:
            kept.append((task, text))
        seen.add(text_key(text))
    return kept, dropped


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("drafts", nargs="*", help="task<TAB>text files")
    p.add_argument("--heldout-set", action="append", default=[], metavar="NAME",
                   help="a committed held-out set (B, ..., AA, ...) to train on from now; repeat "
                        "for more, in the order their lines should join")
    p.add_argument("--dry-run", action="store_true", help="print what would be kept; write nothing")
    args = p.parse_args()
    sets = load_heldout_sets()
    promoted = [name.upper() for name in args.heldout_set]
    refused = [name for name in promoted if name not in sets or name == "A"]
    if refused:
        p.error(f"--heldout-set {', '.join(refused)}: not a held-out set that can join training "
                f"(A stays held out; the others are {', '.join(n for n in sets if n != 'A')})")
    if not args.drafts and not promoted:
        p.error("give draft files or --heldout-set")
    held = [x for name, lines in sets.items() if name not in promoted for _, x in lines]
    seen = {text_key(x) for x in known_texts(except_sets=tuple(promoted))}
    held_vectors = TextEncoder("all-MiniLM-L6-v2").encode(held)  # cached: the sets change rarely
    encoder = TextEncoder("all-MiniLM-L6-v2", cache=False)  # drafts stay out of the cache
    drafts = [(path, read_task_texts(path)) for path in args.drafts]
    drafts += [(f"held-out set {name}", list(sets[name])) for name in promoted]
    new: dict[str, list[str]] = {}
    for label, draft in drafts:
        kept, dropped = decontaminate(draft, held_vectors, seen, encoder)
        for task, text in kept:
            new.setdefault(task, []).append(text)
        print(f"{label}: {len(draft)} lines, kept {len(kept)}, dropped {dict(dropped)}")
    print(f"{sum(map(len, new.values()))} paraphrases for {len(new)} tasks")
    if args.dry_run:
        return
    data = resources.files("lexpol.data")
    path = data.joinpath("tasks.yaml")
    text = insert_paraphrases(path.read_text(), new)
    raw = yaml.safe_load(text)
    for task, texts in new.items():  # the file reads back with the lines where they belong
        assert raw["tasks"][task]["paraphrases"][-len(texts):] == texts, task
    path.write_text(text)
    for name in promoted:
        Path(str(data.joinpath(f"heldout_mt50_{name.lower()}.tsv"))).unlink()


if __name__ == "__main__":
    main()

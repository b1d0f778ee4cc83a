"""How the context node's task resolution handles the held-out phrasings: prints, for a
benchmark and each resolution (the classifier the node uses, and the nearest training text), how
many resolve to their own task and every miss (``python scripts/resolve_heldout.py MT50``). The
phrasings are never trained on (lexpol/data/heldout_paraphrases.yaml). Misses between two tasks
that undo each other (the catalogue's ``near_opposites``: lock/unlock, open/close, in/out, on/off,
push/pull) are marked and counted. The classifier takes the second opinions of the encoders
the context node's ``classifier_encoders`` names (default ``auto``: all-mpnet-base-v2+goal+words
for MT50)."""

from __future__ import annotations

import argparse
from pathlib import Path

from lexpol.catalogue import load_catalogue, task_texts
from lexpol.encoder import DEFAULT_ENCODER, WORDS_SUFFIX, TextEncoder
from lexpol.serving import RESOLUTIONS, ContextResolver, classifier_encoders


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("benchmark", nargs="?", default="MT50")
    p.add_argument("--texts", metavar="TSV|SET[,SET..]", help="task<TAB>text lines, or held-out "
                   "sets' names (BV or BV,BW,...), instead of set A")
    p.add_argument("--resolution", choices=RESOLUTIONS, help="only this resolution (default: each)")
    p.add_argument("--encoder", default=DEFAULT_ENCODER, help=f"encoder id (default "
                   f"{DEFAULT_ENCODER}; {DEFAULT_ENCODER}{WORDS_SUFFIX} adds the word features)")
    p.add_argument("--classifier-encoders", default="auto", metavar="IDS",
                   help="encoders whose classifiers give second opinions, comma-separated "
                        "(default auto: the benchmark's; '' for none)")
    args = p.parse_args()
    catalogue = load_catalogue()
    tasks = catalogue.benchmark(args.benchmark)
    encoder = TextEncoder(args.encoder)
    beside = [TextEncoder(e) for e in classifier_encoders(args.benchmark, args.classifier_encoders,
                                                          args.encoder)]
    texts = args.texts or "A"
    sets = {name: task_texts(name, tasks)
            for name in ([texts] if Path(texts).exists() else texts.split(","))}
    for resolution in [args.resolution] if args.resolution else RESOLUTIONS:
        resolver = ContextResolver(encoder, args.benchmark, resolution,
                                   classifier_encoders=beside if resolution == "classifier" else ())
        for name, pairs in sets.items():
            misses = [(t, text, got) for t, text in pairs
                      if (got := resolver.resolve(text).task) != t]
            opposite = [catalogue.opposites.get(t) == got for t, _, got in misses]
            also = "".join(f" + {e.encoder_id}" for e in resolver.classifier_encoders)
            print(f"{args.benchmark}, {encoder.encoder_id}{also}, {resolution}, {name}: "
                  f"{len(pairs) - len(misses)}/{len(pairs)} held-out phrasings resolve to their "
                  f"own task; misses to the near-opposite task: {sum(opposite)}")
            for (task, text, got), opp in zip(misses, opposite, strict=True):
                print(f"  {task:28s} {text!r} -> {got}{'  (near-opposite)' if opp else ''}")


if __name__ == "__main__":
    main()

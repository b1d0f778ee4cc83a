"""``lexpol record``: the recorder node on its own, with ``ros2 bag record``'s options, for any
graph on the domain (the lexpol graph's own topics by default)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


def recorder_command(args: argparse.Namespace) -> list[str]:
    """The recorder node's command line for these options."""
    params = {"compression": args.compression, "max_bag_size": args.max_bag_size,
              "max_bag_duration_s": float(args.max_bag_duration), "all_topics": args.all}
    if args.output:
        out = Path(args.output)
        params |= {"output_dir": str(out.parent), "bag_name": out.name}
    if args.batch_period is not None:
        params["batch_period_s"] = float(args.batch_period)
    if args.regex:
        params["regex"] = args.regex
    if args.exclude_regex:
        params["exclude_regex"] = args.exclude_regex
    cmd = [sys.executable, "-m", "lexpol_nodes.recorder_node", "--ros-args"]
    for k, v in params.items():
        cmd += ["-p", f"{k}:={str(v).lower() if isinstance(v, bool) else v}"]
    if args.topics:
        cmd += ["-p", "topics:=[" + ",".join(f"'{t}'" for t in args.topics) + "]"]
    if args.namespace.strip("/"):
        cmd += ["-r", f"__ns:=/{args.namespace.strip('/')}"]
    return cmd


def cmd_record(args: argparse.Namespace) -> int:
    cmd = recorder_command(args)
    os.execv(cmd[0], cmd)  # the node itself: Ctrl-C and SIGTERM close the bag


def add_parser(sub) -> None:
    r = sub.add_parser("record", help="record topics into a bag (like ros2 bag record)")
    r.add_argument("topics", nargs="*", help="topics to record (default: the graph's own)")
    r.add_argument("-a", "--all", action="store_true", help="every topic")
    r.add_argument("-e", "--regex", help="also topics whose name this regular expression finds")
    r.add_argument("-x", "--exclude-regex", help="never topics whose name this finds")
    r.add_argument("-o", "--output", help="the bag directory (default bags/lexpol_DATE_TIME)")
    r.add_argument("--max-bag-size", type=int, default=0, metavar="BYTES",
                   help="start the next file of the bag at this size (0: never)")
    r.add_argument("--max-bag-duration", type=float, default=0.0, metavar="SECONDS",
                   help="start the next file after this long (0: never)")
    r.add_argument("--compression", default="zstd", choices=["zstd", "lz4", "none"])
    r.add_argument("--batch-period", type=float, default=None, metavar="SECONDS",
                   help="wake at most every SECONDS and write every message waiting (the "
                        "node's batch_period_s, default 0.02; 0: a wake-up per message)")
    r.add_argument("--namespace", default="", metavar="NS",
                   help="resolve relative topic names under /NS (a namespaced graph)")
    r.set_defaults(func=cmd_record)

"""Task-switch storm benchmark (`make bench-storm`), through the real graph (`lexpol up`'s nodes,
lockstep, the committed MT10 bundle). Prints, in one run:
1. gated actions per second before the storm (one valid task) and during it (task strings at
   20 Hz for 45 s, half valid phrasings of different tasks, half empty, whitespace, 50 kB and
   non-UTF-8 payloads), and their ratio (goal >= 0.5);
2. the observation-to-action round trip during the storm as the simulator measures it (its
   once-a-second /diagnostics reports: the median of their p50s and p99s, and the worst p99);
3. whether every node is still alive, whether the last valid string is the context in force and
   how long after the storm it took force, and how many contexts the storm's valid strings
   became (the context node skips those superseded before their turn).
Both figures come from the simulator's own reports: nothing but the storm's publisher and two
light subscriptions (/diagnostics, the latched /task_context) joins the graph, so no observer
takes a share of the two nodes' cores. ``--context-nice N`` and ``--realtime-priority N`` run the
graph as ``lexpol up`` does with those options. Run with the ROS env sourced. The load average
is printed: other work skews the figures.
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import numpy as np
from lexpol_nodes.runtime import BackgroundNode, use_private_domain

use_private_domain()

VALID = ["Open a drawer.", "Push the puck to a goal.", "Reach a goal position.",
         "Close the window.", "Press the button from the top.", "Insert a peg sideways."]
BAD = [b"", b"   \t  ", b"x" * 50_000, b"\xff\xfeopen the drawer"]
QUIET_S = 3.0
"""No new context for this long after the storm: the context node has settled."""


def main() -> int:
    from diagnostic_msgs.msg import DiagnosticArray
    from lexpol_msgs.msg import TaskContext
    from lexpol_nodes.graph import CONTEXT_NICE, Graph, default_bundle
    from lexpol_nodes.qos import (
        LATCHED,
        STREAM,
        TOPIC_ACTION,
        TOPIC_CONTEXT,
        TOPIC_DIAGNOSTICS,
        TOPIC_TASK,
        loop_figures,
        serialize_string,
    )
    from lexpol_nodes.topic_tools import context_matched
    from std_msgs.msg import String

    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--seconds", type=float, default=45.0, help="length of the storm")
    p.add_argument("--before", type=float, default=15.0, help="measuring window before it")
    p.add_argument("--rate", type=float, default=20.0, help="task strings per second")
    p.add_argument("--settle", type=float, default=15.0,
                   help="how long after the storm the last valid string may take to be in force")
    p.add_argument("--bundle", default=default_bundle())
    p.add_argument("--context-nice", type=int, default=CONTEXT_NICE,
                   help="the context node's nice value (lexpol up --context-nice; 0: not niced)")
    p.add_argument("--realtime-priority", type=int, default=0, metavar="N",
                   help="the loop's two nodes on SCHED_FIFO N (lexpol up --realtime-priority)")
    args = p.parse_args()
    loop = f"SCHED_FIFO {args.realtime_priority}" if args.realtime_priority else "normal"
    print(f"load average {os.getloadavg()[0]:.2f}; storm {args.seconds} s at {args.rate} Hz, "
          f"{args.before} s before it; context node at nice {args.context_nice}; loop's "
          f"scheduler: {loop}", flush=True)

    graph = Graph(args.bundle, quiet=True, context_nice=args.context_nice,
                  realtime_priority=args.realtime_priority)
    probe = BackgroundNode("bench_storm")
    node = probe.node
    lock = threading.Lock()
    reports: list[tuple[float, dict]] = []  # (time received, the simulator's loop figures)
    contexts: list[tuple[float, TaskContext]] = []  # (time received, the context)

    def on_diagnostics(m: DiagnosticArray) -> None:
        now = time.perf_counter()
        with lock:
            reports.extend((now, figures) for _, figures in loop_figures(m))

    node.create_subscription(DiagnosticArray, TOPIC_DIAGNOSTICS, on_diagnostics, STREAM)
    node.create_subscription(TaskContext, TOPIC_CONTEXT,
                             lambda m: contexts.append((time.perf_counter(), m)), LATCHED)
    pub = node.create_publisher(String, TOPIC_TASK, STREAM)
    probe.start()

    def window(t0: float, t1: float) -> list[dict]:
        """The reports whose one-second window lies within [t0, t1]."""
        with lock:
            return [r for t, r in reports if t0 <= t - r["window_s"] and t <= t1]

    def rate(figures: list[dict]) -> float:
        return sum(r["actions"] for r in figures) / max(sum(r["window_s"] for r in figures), 1e-9)

    try:
        end = time.monotonic() + 90
        while node.count_publishers(TOPIC_ACTION) == 0 or not context_matched(node, pub):
            if time.monotonic() > end or not graph.alive():
                raise SystemExit("bench_storm: the graph did not come up")
            time.sleep(0.1)
        pub.publish(String(data=VALID[0]))
        time.sleep(3.0)  # the first scene switch and episodes
        t0 = time.perf_counter()
        time.sleep(args.before)
        t1 = time.perf_counter()
        last_valid, sent = VALID[0], 0
        while time.perf_counter() - t1 < args.seconds:
            if sent % 2 == 0:
                last_valid = VALID[(sent // 2 + 1) % len(VALID)]
                pub.publish(String(data=last_valid))
            else:
                pub.publish(serialize_string(BAD[(sent // 2) % len(BAD)]))
            sent += 1
            time.sleep(max(0.0, t1 + sent / args.rate - time.perf_counter()))
        t2 = time.perf_counter()
        # the context node resolves what is left of the storm (the latest string only, or
        # what queued); the last valid string must end up in force, and no context after it
        # for QUIET_S (the same text recurs in the storm, so arriving is not enough)
        while time.perf_counter() - t2 < args.settle and not (
                contexts and contexts[-1][1].text == last_valid
                and time.perf_counter() - contexts[-1][0] > QUIET_S):
            time.sleep(0.05)
        settled = max(0.0, contexts[-1][0] - t2) if contexts else float("nan")
        resolved = sum(t > t1 for t, _ in contexts)
        t3 = t2 + settled
        # the loop serving again once the storm is over: --before seconds, and at least two of
        # the simulator's reports (a loaded machine delivers them late; no report is no figure)
        time.sleep(args.before)
        deadline = t3 + args.before + args.settle
        while len(window(t3, time.perf_counter())) < 2 and time.perf_counter() < deadline:
            time.sleep(0.1)
        recovered = window(t3, time.perf_counter())
        storm = window(t1, t2)
        before, during = rate(window(t0, t1)), rate(storm)
        after = rate(recovered) if recovered else float("nan")
        alive = graph.alive()
        last = contexts[-1][1].text if contexts else None
    finally:
        probe.close()
        graph.stop()
    ratio = during / before if before else float("nan")
    print(f"gated actions/s: before {before:7.1f}   during the storm {during:7.1f}   ratio "
          f"during/before = {ratio:.2f} (goal >= 0.5); {sent} strings sent; after the storm "
          f"{after:7.1f} over {len(recovered)} reports")
    p50s = [r["round_trip_p50_ms"] for r in storm if r["actions"]]
    p99s = [r["round_trip_p99_ms"] for r in storm if r["actions"]]
    if p99s:
        print(f"the simulator's observation-to-action round trip during the storm, over "
              f"{len(p99s)} one-second reports: median p50 {np.median(p50s):.2f} ms, median p99 "
              f"{np.median(p99s):.2f} ms (goal p99 <= 2 ms), worst p99 {np.max(p99s):.2f} ms; "
              f"holds {sum(r['holds'] for r in storm):.0f}")
    print(f"nodes alive: {alive}")
    print(f"last context: {last!r}; the last valid string sent: {last_valid!r}; "
          f"in force: {last == last_valid} ({settled:.1f} s after the storm); contexts "
          f"published from the storm's {(sent + 1) // 2} valid strings: {resolved}")
    if not recovered:
        print(f"no loop report from the simulator in the {time.perf_counter() - t3:.1f} s after "
              f"the storm")
    return 0 if alive and last == last_valid and after > 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())

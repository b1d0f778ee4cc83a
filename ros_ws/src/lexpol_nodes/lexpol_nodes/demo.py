"""``lexpol demo``: bring the graph up, type one instruction per task, report each episode."""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

from lexpol_nodes.graph import Graph


def demo_instructions(bundle: str) -> tuple[str, ...]:
    """One instruction per task of ``bundle``: each task's demo text from the catalogue."""
    from lexpol.bundle import load_bundle
    from lexpol.catalogue import load_catalogue

    catalogue = load_catalogue()
    return tuple(catalogue.task(t).demo_text for t in load_bundle(bundle).tasks)


def run_demo(bundle: str, instructions: tuple[str, ...] | None = None,
             episode_timeout: float = 60.0, quiet: bool = True, record: dict | None = None,
             namespace: str = "") -> list[dict]:
    """Bring the graph up, run one episode per instruction, shut down; the per-instruction rows."""
    import numpy as np
    import rclpy
    from lexpol_msgs.msg import EpisodeSummary, GatedAction, TaskContext
    from std_msgs.msg import String

    from lexpol_nodes.qos import (
        LATCHED,
        STREAM,
        TOPIC_ACTION,
        TOPIC_CONTEXT,
        TOPIC_EPISODE,
        TOPIC_TASK,
    )
    from lexpol_nodes.topic_tools import context_matched, refuse_if_taken

    instructions = instructions or demo_instructions(bundle)
    refuse_if_taken("demo", namespace)
    graph = Graph(bundle, quiet=quiet, record=record, namespace=namespace)
    rclpy.init()
    node = rclpy.create_node("lexpol_demo", namespace="/" + namespace.strip("/"))
    contexts: dict[str, TaskContext] = {}
    summaries: list[EpisodeSummary] = []
    weights: dict[int, list] = defaultdict(list)
    names: list[str] = []

    def on_action(msg: GatedAction) -> None:
        if not msg.hold:
            weights[msg.episode_id].append(np.asarray(msg.gate_weights))
            names[:] = msg.expert_names

    node.create_subscription(TaskContext, TOPIC_CONTEXT, lambda m: contexts.__setitem__(m.text, m),
                             LATCHED)
    node.create_subscription(EpisodeSummary, TOPIC_EPISODE, summaries.append, LATCHED)
    node.create_subscription(GatedAction, TOPIC_ACTION, on_action, STREAM)
    pub = node.create_publisher(String, TOPIC_TASK, STREAM)
    rows = []
    try:
        end = time.monotonic() + 90
        while not context_matched(node, pub) or node.count_publishers(TOPIC_ACTION) == 0:
            if time.monotonic() > end or not graph.alive():
                raise RuntimeError("the graph did not come up (see the node logs above)")
            rclpy.spin_once(node, timeout_sec=0.1)
        for text in instructions:
            t0 = time.monotonic()
            pub.publish(String(data=text))
            row = {"instruction": text, "success": False, "task": "", "expert": "", "steps": 0}
            while time.monotonic() - t0 < episode_timeout:
                rclpy.spin_once(node, timeout_sec=0.05)
                ctx = contexts.get(text)
                # only an episode that ran the scene this instruction resolved to, to its end
                done = [s for s in summaries if ctx and s.context_revision == ctx.revision
                        and s.task == ctx.resolved_task
                        and s.end_reason == EpisodeSummary.END_DONE]
                if done:
                    s = done[0]
                    w = np.mean(weights[s.episode_id], axis=0) if weights[s.episode_id] else None
                    row.update(success=bool(s.success), task=s.task, steps=int(s.steps),
                               expert=names[int(w.argmax())] if w is not None else "",
                               weight=float(w.max()) if w is not None else 0.0)
                    break
            row["seconds"] = round(time.monotonic() - t0, 1)
            rows.append(row)
            mark = "ok  " if row["success"] else "FAIL"
            print(f"{mark} {text!r:50s} -> {row['task']:24s} expert {row['expert']:24s} "
                  f"{row['steps']:3d} steps {row['seconds']:5.1f} s", flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        graph.stop()
    return rows


def cmd_demo(args: argparse.Namespace) -> int:
    t0 = time.monotonic()
    record = {"output_dir": args.record, "bag_name": "demo"} if args.record else None
    rows = run_demo(args.bundle, quiet=not args.verbose, record=record, namespace=args.namespace)
    ok = sum(r["success"] for r in rows)
    print(f"\n{ok}/{len(rows)} instructions succeeded in {time.monotonic() - t0:.0f} s "
          f"(bundle {args.bundle})")
    return 0 if ok >= args.require else 1

"""Recorder benchmark: the graph at its top lockstep rate for 60 s without the recorder, then
60 s with it. Prints both lockstep rates (steps of the episodes summarised in the window, seen by
a listener on /episode_summary in both runs) and their ratio (goal >= 0.9), then messages
published versus recorded per topic (drops must be 0) and the recorder's messages/s.
"Published" for /observation and /gated_action is exact: the simulator publishes steps 0..N of
every episode and each /episode_summary says N; the gate answers each observation once. Only
complete episodes (started and summarised while recording) are counted.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from lexpol_nodes.runtime import use_private_domain

use_private_domain()


def steps_per_second(graph, seconds: float, listeners: int) -> float:
    """Bring the graph to the drawer task, then the lockstep rate over ``seconds``."""
    import threading

    import rclpy
    from lexpol_msgs.msg import EpisodeSummary
    from lexpol_nodes.qos import LATCHED
    from lexpol_nodes.topic_tools import publish_task
    from rclpy.executors import SingleThreadedExecutor

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("bench_rec_rate", context=ctx)
    ended: list[tuple[float, int]] = []
    node.create_subscription(EpisodeSummary, "/episode_summary",
                             lambda m: ended.append((time.monotonic(), m.steps + 1)), LATCHED)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    threading.Thread(target=ex.spin, daemon=True).start()
    try:
        end = time.monotonic() + 90
        while node.count_subscribers("/task_description") < listeners or \
                node.count_publishers("/gated_action") == 0:
            if time.monotonic() > end:
                raise RuntimeError("graph did not come up")
            time.sleep(0.1)
        assert publish_task("Open a drawer.")
        time.sleep(3.0)
        t0 = time.monotonic()
        time.sleep(seconds)
        t1 = time.monotonic()
        return sum(n for t, n in ended if t0 <= t < t1) / (t1 - t0)
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def main() -> None:
    from lexpol_nodes.graph import Graph, default_bundle

    from lexpol.bags import bag_info
    from lexpol.review import decode_bag

    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--seconds", type=float, default=60.0)
    args = p.parse_args()
    out = Path(tempfile.mkdtemp(prefix="lexpol-bench-rec-"))
    print(f"load average {os.getloadavg()[0]:.2f}; {args.seconds} s without the recorder, then "
          f"{args.seconds} s recording to {out}", flush=True)
    plain = Graph(default_bundle(), quiet=True)
    try:
        without = steps_per_second(plain, args.seconds, listeners=1)
    finally:
        plain.stop()
    graph = Graph(default_bundle(), quiet=True, record={"output_dir": str(out),
                                                        "bag_name": "bench"})
    try:
        with_recorder = steps_per_second(graph, args.seconds, listeners=2)
    finally:
        # stop the publishers first, then the recorder (clean close), so nothing is in flight
        rec = graph.procs[graph.names.index("recorder_node")]
        others = [p for p in graph.procs if p is not rec]
        for proc in others:
            proc.send_signal(2)
        for proc in others:
            proc.wait(20)
        time.sleep(1.0)
        rec.send_signal(2)
        rec.wait(30)
    bag = out / "bench"
    info = bag_info(bag)
    obs, acts, steps = defaultdict(set), defaultdict(set), {}
    first_time = last_time = None
    for topic, _, t_ns, msg in decode_bag(bag, {"/observation", "/gated_action",
                                               "/episode_summary"}):
        first_time = t_ns if first_time is None else first_time
        last_time = t_ns
        if topic == "/observation":
            obs[msg.episode_id].add(msg.step)
        elif topic == "/gated_action":
            acts[msg.episode_id].add(msg.step)
        else:
            steps[msg.episode_id] = msg.steps
    complete = [e for e in steps if 0 in obs[e]]  # started and summarised while recording
    expected = sum(steps[e] + 1 for e in complete)
    got_obs = sum(len(obs[e]) for e in complete)
    got_act = sum(len(acts[e]) for e in complete)
    duration = (last_time - first_time) / 1e9
    print(f"lockstep steps/s: without the recorder {without:6.1f}   with it {with_recorder:6.1f}"
          f"   ratio with/without = {with_recorder / without:.2f} (goal >= 0.9)")
    print(f"complete episodes: {len(complete)}, bag duration {duration:.1f} s")
    for topic, got in (("/observation", got_obs), ("/gated_action", got_act)):
        print(f"{topic:14s} published {expected:7d}  recorded {got:7d}  drops {expected - got}")
    total = info["count"]
    print(f"all topics: {total} messages recorded, {total / duration:.0f} messages/s; "
          f"lockstep rate {got_obs / duration:.0f} steps/s; "
          f"bag {sum(f.stat().st_size for f in bag.iterdir()) / 1e6:.1f} MB")


if __name__ == "__main__":
    main()

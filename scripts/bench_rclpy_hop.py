"""What one lockstep hop costs in rclpy: an Observation sent to another process and answered,
through rclpy's SingleThreadedExecutor (how the nodes run) versus a wait set built once and
waited on directly (no executor). Prints the round-trip p50/p99 of each and their ratio, from
alternating rounds in one run. Run with the ROS env sourced.

The graph's lockstep step costs ~2 ms more than the same loop in one process
(`make bench-graph`); this says how much of that is the executor rather than DDS.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from lexpol_nodes.runtime import use_private_domain

use_private_domain()

PING, PONG = "hop_ping", "hop_pong"
MODES = ("executor", "waitset")


class Hop:
    """One side of the hop: a publisher and a subscription on one node, waited on by ``mode``."""

    def __init__(self, name: str, sub_topic: str, pub_topic: str, mode: str) -> None:
        import rclpy
        from lexpol_msgs.msg import Observation
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        rclpy.init()
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.node = rclpy.create_node(name)
        self.msg_type = Observation
        self.mode = mode
        self.received: list = []
        self.pub = self.node.create_publisher(Observation, pub_topic, qos)
        self.sub = self.node.create_subscription(Observation, sub_topic, self.received.append, qos)
        if mode == "executor":
            self.executor = SingleThreadedExecutor()
            self.executor.add_node(self.node)
        else:
            self.wait_set = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, self.node.context.handle)

    def take(self, timeout_s: float):
        """The next message, or None after ``timeout_s``."""
        end = time.perf_counter() + timeout_s
        while not self.received:
            left = end - time.perf_counter()
            if left <= 0:
                return None
            if self.mode == "executor":
                self.executor.spin_once(timeout_sec=left)
            else:
                self.wait_set.clear_entities()
                self.wait_set.add_subscription(self.sub.handle)
                self.wait_set.wait(int(left * 1e9))
                taken = self.sub.handle.take_message(self.msg_type, False)
                if taken is not None:
                    self.received.append(taken[0])
        return self.received.pop(0)

    def matched(self) -> bool:
        return self.pub.get_subscription_count() > 0 and self.sub.get_publisher_count() > 0


def echo(mode: str) -> None:
    hop = Hop("hop_echo", PING, PONG, mode)
    while True:
        msg = hop.take(30.0)
        if msg is None or msg.done:
            return
        hop.pub.publish(msg)


def rtts(mode: str, n: int) -> np.ndarray:
    """``n`` round trips against an echo process waiting the same way; seconds each."""
    child = subprocess.Popen([sys.executable, __file__, "--echo", mode])
    try:
        hop = Hop("hop_probe", PONG, PING, mode)
        end = time.monotonic() + 30
        while not hop.matched():
            if time.monotonic() > end:
                raise RuntimeError("the echo process did not match")
            hop.take(0.05)
        msg = hop.msg_type()
        msg.task, msg.state = "drawer-open-v3", np.zeros(39, np.float32)
        out = []
        for i in range(n + 50):  # the first 50 warm up
            msg.step = i
            t0 = time.perf_counter()
            hop.pub.publish(msg)
            back = hop.take(5.0)
            if back is None or back.step != i:
                raise RuntimeError(f"round trip {i} lost")
            if i >= 50:
                out.append(time.perf_counter() - t0)
        msg.done = True  # the echo's signal to stop
        hop.pub.publish(msg)
        hop.node.destroy_node()
        import rclpy
        rclpy.shutdown()
        return np.array(out)
    finally:
        try:
            child.wait(timeout=10)
        except subprocess.TimeoutExpired:
            child.kill()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--echo", choices=MODES, help=argparse.SUPPRESS)
    p.add_argument("--probe", choices=MODES, help=argparse.SUPPRESS)
    p.add_argument("--out", help=argparse.SUPPRESS)
    p.add_argument("--trips", type=int, default=2000, help="round trips per round")
    p.add_argument("--rounds", type=int, default=2, help="rounds of each mode, alternating")
    args = p.parse_args()
    if args.echo:
        echo(args.echo)
        return
    if args.probe:
        np.save(args.out, rtts(args.probe, args.trips))
        return
    print(f"load average {os.getloadavg()[0]:.2f}; {args.trips} round trips x {args.rounds} "
          "rounds per mode, alternating")
    times: dict[str, list[np.ndarray]] = {m: [] for m in MODES}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for mode in MODES:  # each round in a fresh process (rclpy.init once per process)
                path = os.path.join(tmp, f"{mode}{r}.npy")
                subprocess.run([sys.executable, __file__, "--probe", mode, "--out", path,
                                "--trips", str(args.trips)], check=True)
                times[mode].append(np.load(path))
    p50 = {}
    for mode in MODES:
        t = np.concatenate(times[mode]) * 1e3
        p50[mode] = float(np.median(t))
        print(f"{mode:9s} round trip p50 {p50[mode]:.3f} ms  p99 {np.percentile(t, 99):.3f} ms "
              f"({len(t)} trips)")
    print(f"executor/waitset p50 = {p50['executor'] / p50['waitset']:.2f}x")


if __name__ == "__main__":
    main()

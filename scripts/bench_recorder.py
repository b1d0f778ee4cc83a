"""Recorder benchmark: one graph at its top lockstep rate, measured in alternating windows
without and with a recorder (``lexpol record``, started before each "with" window and stopped
cleanly after it; each start writes its own bag). Alternating puts the machine's drifts on both
sides. Prints every window's lockstep rate (steps of the episodes summarised in the window, seen
by a listener on /episode_summary), the ratio of the mean "with" rate to the mean "without" rate
(goal >= 0.9), then, over the bags, messages published versus recorded (drops must be 0) and the
recorder's messages/s. With several ``--batch-periods`` the "with" windows take them in turn
and each is reported apart, with the ratio of their rates.

"Published" for /observation and /gated_action is exact: the simulator publishes steps 0..N of
every episode and each /episode_summary says N; the gate answers each observation once. Only
episodes that ran wholly inside a "with" window are counted.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from lexpol_nodes.runtime import BackgroundNode, use_private_domain

use_private_domain()


class RateListener:
    """A node that hears /episode_summary and measures the lockstep rate over a window."""

    def __init__(self) -> None:
        from lexpol_msgs.msg import EpisodeSummary
        from lexpol_nodes.qos import LATCHED

        self.spun = BackgroundNode("bench_rec_rate")
        self.node = self.spun.node
        self.ended: list[tuple[float, int]] = []
        self.node.create_subscription(
            EpisodeSummary, "/episode_summary",
            lambda m: self.ended.append((time.monotonic(), m.steps + 1)), LATCHED)
        self.spun.start()

    def wait_for(self, topic: str, subscribers: int, timeout: float = 90.0) -> None:
        """Wait until ``topic`` has exactly ``subscribers`` subscribers."""
        end = time.monotonic() + timeout
        while (n := self.node.count_subscribers(topic)) != subscribers:
            if time.monotonic() > end:
                raise RuntimeError(f"{topic} has {n} subscribers, not {subscribers}")
            time.sleep(0.1)

    def rate(self, seconds: float) -> tuple[float, float, float]:
        """Lockstep steps/s over the next ``seconds``, and the window's wall-clock bounds."""
        t0, w0 = time.monotonic(), time.time()
        time.sleep(seconds)
        t1, w1 = time.monotonic(), time.time()
        steps = sum(n for t, n in list(self.ended) if t0 <= t < t1)
        return steps / (t1 - t0), w0, w1

    def close(self) -> None:
        self.spun.close()


def count_bag(bag: Path, start_ns: int, end_ns: int) -> tuple[int, int, int, int]:
    """Expected steps, recorded observations and actions of the episodes that started and were
    summarised in ``[start_ns, end_ns]`` (log times), and the bag's message count."""
    from lexpol.bags import bag_info
    from lexpol.review import decode_bag

    obs, acts, steps, first = defaultdict(set), defaultdict(set), {}, {}
    for topic, _, t_ns, msg in decode_bag(bag, {"/observation", "/gated_action",
                                               "/episode_summary"}):
        if topic == "/observation":
            obs[msg.episode_id].add(msg.step)
            if msg.step == 0:
                first[msg.episode_id] = t_ns
        elif topic == "/gated_action":
            acts[msg.episode_id].add(msg.step)
        elif t_ns <= end_ns:
            steps[msg.episode_id] = msg.steps
    inside = [e for e in steps if first.get(e, -1) >= start_ns]
    return (sum(steps[e] + 1 for e in inside), sum(len(obs[e]) for e in inside),
            sum(len(acts[e]) for e in inside), bag_info(bag)["count"])


def main() -> None:
    from lexpol_nodes.graph import Graph, default_bundle
    from lexpol_nodes.topic_tools import publish_task

    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--seconds", type=float, default=20.0, help="length of each window")
    p.add_argument("--pairs", type=int, default=4,
                   help="(without, with) window pairs per batch period; one more 'without' "
                        "window ends the run")
    p.add_argument("--batch-periods", type=float, nargs="+", default=[0.02],
                   help="the recorder's batch_period_s, one per 'with' window in turn (e.g. "
                        "0.02 0 compares batching with a wake-up per message in one run)")
    args = p.parse_args()
    out = Path(tempfile.mkdtemp(prefix="lexpol-bench-rec-"))
    periods = args.batch_periods
    n_with = args.pairs * len(periods)
    print(f"load average {os.getloadavg()[0]:.2f}; {n_with} pairs of {args.seconds:.0f} s "
          f"windows without / with the recorder (batch_period_s "
          + " / ".join(f"{b:g}" for b in periods) + f" in turn), bags in {out}", flush=True)
    graph = Graph(default_bundle(), quiet=True)
    listener = RateListener()
    recorder = None
    without: list[float] = []
    with_recorder: list[tuple[float, float]] = []  # (batch period, rate)
    windows: list[tuple[float, Path, int, int]] = []
    try:
        listener.wait_for("/task_description", 1)  # the context node
        listener.wait_for("/observation", 1)  # the gate
        assert publish_task("Open a drawer.")
        time.sleep(3.0)
        for i in range(n_with + 1):
            rate, *_ = listener.rate(args.seconds)
            without.append(rate)
            print(f"window {2 * i + 1:2d}  without the recorder          {rate:6.1f} steps/s",
                  flush=True)
            if i == n_with:
                break
            period = periods[i % len(periods)]
            recorder = subprocess.Popen([sys.executable, "-m", "lexpol.cli", "record", "-o",
                                         str(out / f"bench-{i}"), "--batch-period", str(period)],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for topic, others in (("/task_description", 1), ("/observation", 1),
                                  ("/gated_action", 1)):
                listener.wait_for(topic, others + 1)  # the recorder's subscription is seen
            time.sleep(2.0)
            rate, w0, w1 = listener.rate(args.seconds)
            with_recorder.append((period, rate))
            windows.append((period, out / f"bench-{i}", int(w0 * 1e9), int(w1 * 1e9)))
            print(f"window {2 * i + 2:2d}  with the recorder, batch {period:<5g} {rate:6.1f} "
                  "steps/s", flush=True)
            recorder.send_signal(signal.SIGINT)  # a clean stop: index and metadata.yaml
            recorder.wait(30)
            listener.wait_for("/task_description", 1)
    finally:
        if recorder is not None and recorder.poll() is None:
            recorder.send_signal(signal.SIGINT)
            recorder.wait(30)
        listener.close()
        graph.stop()
    base = statistics.mean(without)
    print(f"lockstep steps/s without the recorder: mean {base:6.1f} (min {min(without):.1f}, "
          f"max {max(without):.1f})")
    means = {}
    for period in periods:
        rates = [r for b, r in with_recorder if b == period]
        neighbours = [r / ((without[i] + without[i + 1]) / 2)
                      for i, (b, r) in enumerate(with_recorder) if b == period]
        means[period] = statistics.mean(rates)
        print(f"with the recorder, batch_period_s {period:g}: mean {means[period]:6.1f} "
              f"steps/s   ratio with/without = {means[period] / base:.2f} (goal >= 0.9); each "
              "window over its two neighbours: " + ", ".join(f"{x:.2f}" for x in neighbours))
        expected = got_obs = got_act = total = 0
        for _, bag, w0, w1 in (w for w in windows if w[0] == period):
            e, o, a, n = count_bag(bag, w0, w1)
            expected, got_obs, got_act, total = expected + e, got_obs + o, got_act + a, total + n
        for topic, got in (("/observation", got_obs), ("/gated_action", got_act)):
            print(f"  {topic:14s} published {expected:7d}  recorded {got:7d}  drops "
                  f"{expected - got}  (episodes wholly inside the recorded windows)")
        print(f"  all topics: {total} messages recorded, about "
              f"{total / (len(rates) * args.seconds):.0f} messages/s while recording")
    if len(periods) > 1:
        first = periods[0]
        print("rate with the recorder, batch " + ", ".join(
            f"{first:g} / {b:g} = {means[first] / means[b]:.2f}" for b in periods[1:]))


if __name__ == "__main__":
    main()

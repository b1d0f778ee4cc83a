"""Graph benchmark: prints, in one run,
1. lockstep steps/s through ROS 2 (simulator and gating-policy nodes in their own processes,
   Fast DDS on localhost; steps counted from the sim time on /clock, nothing else subscribed to
   the loop) versus the same loop in one process (EpisodeRunner + GatedPolicy), and their ratio
   (goal >= 0.5), and the ROS rate again while the latency probe below takes every message;
2. p50/p99 observation-to-action latency: when this probe received each GatedAction minus when it
   received the Observation it answers (the gated policy plus one DDS hop; stamps are sim time,
   so wall-clock latency is measured here), and the tail: p90, the share of actions over 2 ms,
   and how many of those answer an episode's first observation;
3. the simulator's own round trip in the unprobed window (an observation sent to its action
   received: two hops and the gated policy), from its once-a-second /diagnostics reports.
With ``--executors fast single`` (``make bench-graph``) the ROS side runs twice, its nodes on
lexpol's FastSubscriptionExecutor and on rclpy's SingleThreadedExecutor; with ``--clock-rates 100
0`` once per simulator clock_rate_hz; with ``--realtime-priorities 0 10`` once with the loop's
nodes on the normal scheduler and once on SCHED_FIFO 10 (``lexpol up --realtime-priority``).
With two ROS runs the ratio of their rates is printed.
With ``--pairs N`` each ROS run is paired with an in-process run just before it, N times over,
and each pair's ratio and their median are printed: on a machine whose speed drifts, a ratio of
neighbours in time says more than one of two runs minutes apart.
Same scene (drawer-open; the committed MT10 bundle unless ``--bundle``), same episode handling.
Run with the ROS env sourced. The load average is printed: other work skews both sides.
"""

from __future__ import annotations

import argparse
import itertools
import os
import threading
import time

import numpy as np
from lexpol_nodes.runtime import EXECUTOR_ENV, BackgroundNode, use_private_domain

use_private_domain()

TEXT = "Open a drawer."


def in_process(bundle: str, seconds: float) -> tuple[float, float]:
    """Lockstep steps/s of the same loop in one process, and the scene's control period (s)."""
    from lexpol.bundle import load_bundle
    from lexpol.catalogue import load_catalogue
    from lexpol.encoder import TextEncoder
    from lexpol.episodes import EpisodeRunner
    from lexpol.serving import ContextResolver

    policy = load_bundle(bundle)  # the encoder and tasks its graph's context node gets
    ctx = ContextResolver(TextEncoder(policy.encoder_id),
                          load_catalogue().benchmark_of(policy.tasks)).resolve(TEXT)
    runner = EpisodeRunner(ctx.task)
    weights = policy.gate_weights(ctx.embedding)  # cached per context, as the gating node does
    rec, steps = runner.reset(), 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        action = policy.act(rec.state[None], ctx.embedding, weights).action[0]
        rec = runner.step(action)
        steps += 1
        if rec.done:
            rec = runner.reset()
    rate = steps / (time.perf_counter() - t0)
    period = runner.control_period
    runner.close()
    return rate, period


def through_ros(bundle: str, seconds: float, control_period: float, sim_params: dict | None = None,
                realtime_priority: int = 0
                ) -> tuple[float, list[dict], float, np.ndarray, np.ndarray]:
    """Two windows on one graph. The first counts steps from ``/clock`` alone (sim time advances
    one control period per step; the simulator sends it at most 100 times a second), so no
    other process touches the loop; the simulator's own once-a-second reports on /diagnostics
    (its observation-to-action round trips) are kept. The second has the latency probe
    subscribed to every observation and action, a third busy process beside the two nodes.
    Returns the first window's steps/s and the simulator's reports in it, the second window's
    steps/s, each probed action's latency (s) and the episode step of the observation it
    answers."""
    from diagnostic_msgs.msg import DiagnosticArray
    from lexpol_msgs.msg import GatedAction, Observation
    from lexpol_nodes.graph import Graph
    from lexpol_nodes.qos import (
        CLOCK_QOS,
        STREAM,
        TOPIC_ACTION,
        TOPIC_CLOCK,
        TOPIC_DIAGNOSTICS,
        TOPIC_OBSERVATION,
        loop_figures,
    )
    from lexpol_nodes.topic_tools import publish_task
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock

    graph = Graph(bundle, sim_params=sim_params, quiet=True, realtime_priority=realtime_priority)
    try:
        clock = BackgroundNode("bench_clock")
        ticks: list[tuple[float, int]] = []
        reports: list[dict] = []
        counting = threading.Event()

        def on_clock(m: Clock) -> None:
            if counting.is_set():
                ticks.append((time.perf_counter(), m.clock.sec * 10**9 + m.clock.nanosec))

        def on_diagnostics(m: DiagnosticArray) -> None:
            if counting.is_set():
                reports.extend(figures for _, figures in loop_figures(m))

        clock.node.create_subscription(Clock, TOPIC_CLOCK, on_clock, CLOCK_QOS)
        clock.node.create_subscription(DiagnosticArray, TOPIC_DIAGNOSTICS, on_diagnostics, STREAM)
        clock.start()
        end = time.monotonic() + 90
        while clock.node.count_publishers(TOPIC_ACTION) == 0 or \
                clock.node.count_subscribers("/task_description") == 0:
            if time.monotonic() > end:
                raise RuntimeError("graph did not come up")
            time.sleep(0.1)
        assert publish_task(TEXT)
        time.sleep(3.0)  # the scene switch and the first episodes
        counting.set()
        time.sleep(seconds)
        counting.clear()
        clock.close()
        (w0, s0), (w1, s1) = ticks[0], ticks[-1]
        unprobed = (s1 - s0) * 1e-9 / control_period / (w1 - w0)

        deep = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
        probe = BackgroundNode("bench")
        node = probe.node
        obs_keys: list[tuple[int, int]] = []
        latencies: list[float] = []
        steps: list[int] = []
        seen_at: dict[tuple[int, int], float] = {}
        recording = threading.Event()

        def on_observation(m: Observation) -> None:
            seen_at.setdefault((m.episode_id, m.step), time.perf_counter())

        def on_action(m: GatedAction) -> None:
            if recording.is_set() and not m.hold:
                key = (m.episode_id, m.step)
                obs_keys.append(key)
                if key in seen_at:
                    latencies.append(time.perf_counter() - seen_at[key])
                    steps.append(m.step)

        node.create_subscription(Observation, TOPIC_OBSERVATION, on_observation, deep)
        node.create_subscription(GatedAction, TOPIC_ACTION, on_action, deep)
        probe.start()
        time.sleep(1.0)  # discovery
        recording.set()
        t0 = time.monotonic()
        time.sleep(seconds)
        recording.clear()
        elapsed = time.monotonic() - t0
        probe.close()
        return (unprobed, reports[1:], len(set(obs_keys)) / elapsed, np.array(latencies),
                np.array(steps))  # the first report's window began before counting
    finally:
        graph.stop()


def main() -> None:
    from lexpol_nodes.graph import default_bundle

    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--seconds", type=float, default=20.0, help="measuring window of each side")
    p.add_argument("--bundle", default=default_bundle())
    p.add_argument("--executors", nargs="+", default=["fast"], choices=["fast", "single"],
                   help="the nodes' executor (LEXPOL_EXECUTOR) for each ROS run")
    p.add_argument("--clock-rates", nargs="+", type=float, default=[100.0], metavar="HZ",
                   help="the simulator's clock_rate_hz for each ROS run (0: /clock every step)")
    p.add_argument("--realtime-priorities", nargs="+", type=int, default=[0], metavar="N",
                   help="for each ROS run, the simulator's and the gate's SCHED_FIFO priority "
                   "(lexpol up --realtime-priority; 0: the normal scheduler)")
    p.add_argument("--pairs", type=int, default=1, metavar="N",
                   help="in-process and ROS windows alternated N times per ROS run (median "
                   "ratio printed)")
    args = p.parse_args()
    if args.pairs < 1:
        p.error("--pairs must be at least 1")
    print(f"load average {os.getloadavg()[0]:.2f}; scene from {TEXT!r}; window {args.seconds} s")
    rates = {}
    for executor in args.executors:
        os.environ[EXECUTOR_ENV] = executor  # the graph's nodes inherit it
        for clock, priority in itertools.product(args.clock_rates, args.realtime_priorities):
            label = f"{executor} executor, /clock {'every step' if clock == 0 else f'{clock:g} Hz'}"
            if priority:
                label += f", SCHED_FIFO {priority}"
            ratios, probed_ratios, ros_rates, lat, steps, reports = [], [], [], [], [], []
            for _ in range(args.pairs):
                local, period = in_process(args.bundle, args.seconds)
                ros, pair_reports, probed, pair_lat, pair_steps = through_ros(
                    args.bundle, args.seconds, period, {"clock_rate_hz": clock}, priority)
                reports += pair_reports
                ratios.append(ros / local)
                probed_ratios.append(probed / local)
                ros_rates.append(ros)
                lat.append(pair_lat)
                steps.append(pair_steps)
                print(f"[{label}] lockstep steps/s: through ROS {ros:7.1f}   in-process "
                      f"{local:7.1f}   ratio ROS/in-process = {ros / local:.2f} (goal >= 0.5); "
                      f"with the latency probe on every message {probed:7.1f} "
                      f"({probed / local:.2f})")
            if args.pairs > 1:
                print(f"[{label}] median ratio over {args.pairs} pairs = "
                      f"{np.median(ratios):.2f} (goal >= 0.5); per pair "
                      + ", ".join(f"{r:.2f}" for r in ratios)
                      + f"; with the latency probe {np.median(probed_ratios):.2f}")
            rates[label] = float(np.median(ros_rates))
            lat = np.concatenate(lat)
            p50, p99 = np.percentile(lat * 1e3, [50, 99])
            print(f"[{label}] observation-to-action latency over {len(lat)} actions: "
                  f"p50 {p50:.2f} ms, p99 {p99:.2f} ms (goal p99 <= 2 ms)")
            p50s, p99s = ([r[f"round_trip_{q}_ms"] for r in reports] for q in ("p50", "p99"))
            print(f"[{label}] the simulator's own round trip (observation sent to its action "
                  f"received, no probe), over {len(reports)} one-second reports: median p50 "
                  f"{np.median(p50s):.2f} ms, median p99 {np.median(p99s):.2f} ms, worst p99 "
                  f"{np.max(p99s):.2f} ms")
            steps = np.concatenate(steps)
            slow = lat > 2e-3
            first = (steps[slow] == 0).mean() if slow.any() else 0.0
            print(f"[{label}] the tail: p90 {np.percentile(lat * 1e3, 90):.2f} ms; "
                  f"{slow.mean():.2%} of actions over 2 ms, {first:.1%} of those at an "
                  f"episode's first step (of all actions: {(steps == 0).mean():.1%})")
    if len(rates) == 2:
        (a, ra), (b, rb) = rates.items()
        print(f"lockstep rate [{a}] / [{b}] = {ra / rb:.2f}")


if __name__ == "__main__":
    main()

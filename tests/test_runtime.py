"""The nodes' executor (lexpol_nodes.runtime): FastSubscriptionExecutor still delivers every
message in order, fires timers, answers parameter requests and picks up subscriptions made later,
over real DDS (one private domain per run)."""

from __future__ import annotations

import time

import pytest
from lexpol_nodes.runtime import (
    EXECUTOR_ENV,
    NICE_ENV,
    BackgroundNode,
    FastSubscriptionExecutor,
    autogroups_on,
    make_executor,
    use_private_domain,
)

use_private_domain()  # keeps conftest's domain for this run, adds localhost-only discovery

import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.parameter_client import AsyncParameterClient  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from std_msgs.msg import String  # noqa: E402

DEEP = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


def wait_for(cond, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < end, f"timed out waiting for {what}"
        time.sleep(0.01)


@pytest.fixture
def talker():
    t = BackgroundNode("talker")
    pub = t.node.create_publisher(String, "chatter", DEEP)
    t.start()
    yield t, pub
    t.close()


def test_fast_executor_delivers_in_order_fires_timers_and_answers_parameters(talker):
    t, pub = talker
    listener = BackgroundNode("listener", fast_subscriptions=True)
    listener.node.declare_parameter("gain", 1.0)
    received: list[str] = []
    ticks: list[float] = []
    listener.node.create_subscription(String, "chatter", lambda m: received.append(m.data), DEEP)
    listener.node.create_timer(0.01, lambda: ticks.append(time.monotonic()))
    assert isinstance(listener.start().executor, FastSubscriptionExecutor)
    try:
        wait_for(lambda: pub.get_subscription_count() >= 1, 30, "discovery")
        t0 = time.monotonic()
        for i in range(300):
            pub.publish(String(data=str(i)))
            time.sleep(0.001)
        wait_for(lambda: len(received) == 300, 30, "all 300 messages")
        assert received == [str(i) for i in range(300)]
        # a 100 Hz timer keeps firing while messages flow (its callbacks go the ordinary way)
        assert len(ticks) >= 0.5 * 100 * (time.monotonic() - t0)

        client = AsyncParameterClient(t.node, "listener")
        assert client.wait_for_services(timeout_sec=30)
        future = client.set_parameters([Parameter("gain", value=2.5)])
        wait_for(future.done, 10, "the parameter request's answer")
        assert future.result().results[0].successful
        assert listener.node.get_parameter("gain").value == 2.5
    finally:
        listener.close()


def test_fast_executor_picks_up_a_subscription_created_later(talker):
    """A node with no subscription at first (the recorder before discovery) waits the ordinary
    way, then takes the fast path for one created in a timer callback."""
    t, pub = talker
    listener = BackgroundNode("late_listener", fast_subscriptions=True)
    received: list[str] = []

    def subscribe() -> None:
        if not list(listener.node.subscriptions):
            listener.node.create_subscription(
                String, "chatter", lambda m: received.append(m.data), DEEP)

    listener.node.create_timer(0.2, subscribe)
    listener.start()
    try:
        wait_for(lambda: pub.get_subscription_count() >= 1, 30, "the late subscription")
        for i in range(50):
            pub.publish(String(data=str(i)))
        wait_for(lambda: len(received) == 50, 30, "all 50 messages")
        assert received == [str(i) for i in range(50)]
    finally:
        listener.close()


def test_a_batching_node_wakes_once_per_period_and_takes_everything_in_order(talker):
    """With ``batch_period_s`` the listener's callbacks come in bursts at most once per period
    (two topics interleaved in order of receipt), and take_waiting drains what came since."""
    from lexpol_nodes.runtime import deliver, take_waiting

    t, pub = talker
    other = t.node.create_publisher(String, "chatter2", DEEP)
    listener = BackgroundNode("batcher", fast_subscriptions=True)
    listener.node.batch_period_s = 0.1
    calls: list[tuple[float, str]] = []
    for topic in ("chatter", "chatter2"):
        listener.node.create_subscription(
            String, topic, lambda m: calls.append((time.monotonic(), m.data)), DEEP)
    listener.start()
    try:
        wait_for(lambda: pub.get_subscription_count() >= 1 and other.get_subscription_count() >= 1,
                 30, "discovery")
        for publisher in (pub, other):  # matched both ways before the ordered part
            publisher.publish(String(data="warm-up"))
        wait_for(lambda: len(calls) == 2, 30, "the warm-up messages")
        calls.clear()
        start = time.monotonic()
        for i in range(200):
            (pub if i % 2 == 0 else other).publish(String(data=str(i)))
            time.sleep(0.01)
        publishing_s = time.monotonic() - start
        wait_for(lambda: len(calls) == 200, 30, "all 200 messages")
        assert [data for _, data in calls] == [str(i) for i in range(200)]
        # a new wake-up: over 5 ms since the last callback (messages go out every 10 ms)
        wakes = 1 + sum(b - a > 0.005 for (a, _), (b, _) in zip(calls, calls[1:], strict=False))
        assert wakes <= publishing_s / 0.1 + 2, (wakes, publishing_s)

        listener.pause()  # what arrives now waits in the subscriptions
        for i in range(200, 210):
            pub.publish(String(data=str(i)))
        time.sleep(0.5)
        deliver(take_waiting(listener.node))
        assert [data for _, data in calls[200:]] == [str(i) for i in range(200, 210)]
    finally:
        listener.close()


def test_executor_choice(monkeypatch):
    node_ctx = rclpy.Context()
    rclpy.init(context=node_ctx)
    node = rclpy.create_node("chooser", context=node_ctx)
    try:
        assert type(make_executor(node)) is SingleThreadedExecutor  # not asked for
        node.fast_subscriptions = True
        assert isinstance(make_executor(node), FastSubscriptionExecutor)
        monkeypatch.setenv(EXECUTOR_ENV, "single")
        assert type(make_executor(node)) is SingleThreadedExecutor
        monkeypatch.setenv(EXECUTOR_ENV, "events")
        with pytest.raises(SystemExit, match="LEXPOL_EXECUTOR must be 'fast' or 'single'"):
            make_executor(node)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=node_ctx)


NODE_WITH_A_LONG_CALLBACK = """
import signal, sys, time
from lexpol_nodes.runtime import run_node
from rclpy.node import Node

# Ctrl-C as in a terminal: a pytest-xdist worker ignores SIGINT, and its children inherit that
signal.signal(signal.SIGINT, signal.default_int_handler)

log = open(sys.argv[1], "a", buffering=1)

class Busy(Node):
    def __init__(self):
        super().__init__("busy")
        self.fast_subscriptions = True
        self.timer = self.create_timer(0.05, self.work)

    def work(self):
        self.timer.cancel()
        log.write("start\\n")
        for _ in range(100):
            time.sleep(0.01)
        log.write("end\\n")

run_node(Busy, cleanup=lambda node: log.write("cleanup\\n"),
         stop_between_callbacks=sys.argv[2] == "1")
"""


@pytest.mark.parametrize("between,sig", [(True, "SIGINT"), (True, "SIGTERM"), (False, "SIGINT")])
def test_a_node_that_stops_between_callbacks_finishes_the_one_it_is_in(tmp_path, between, sig):
    """run_node(stop_between_callbacks=True) (the recorder's): a signal that arrives in the
    middle of a callback lets it finish, then the node's cleanup runs and it exits 0. The plain
    way, Ctrl-C interrupts the callback where it is (what tore a bag writer's file)."""
    import os
    import signal
    import subprocess
    import sys

    log = tmp_path / "log"
    proc = subprocess.Popen([sys.executable, "-c", NODE_WITH_A_LONG_CALLBACK, str(log),
                             "1" if between else "0"], env=os.environ.copy())
    deadline = time.monotonic() + 30
    while not (log.is_file() and "start" in log.read_text()):
        assert proc.poll() is None and time.monotonic() < deadline, "the callback never started"
        time.sleep(0.01)
    proc.send_signal(getattr(signal, sig))
    proc.wait(timeout=30)
    lines = log.read_text().split()
    assert lines == (["start", "end", "cleanup"] if between else ["start", "cleanup"])
    if between:
        assert proc.returncode == 0


def test_nice_when_ready_lowers_every_thread_and_refuses_a_bad_value():
    """Each thread of the process (numpy's, DDS's) gets the raised nice value; a value outside
    0-19 or not a number is refused by name."""
    import os
    import subprocess
    import sys

    code = ("import os, threading, time\n"
            "from lexpol_nodes.runtime import nice_when_ready\n"
            "threading.Thread(target=time.sleep, args=(2,), daemon=True).start()\n"
            "nice_when_ready()\n"
            "print(sorted({os.getpriority(os.PRIO_PROCESS, int(t))"
            " for t in os.listdir('/proc/self/task')}))\n")
    own = os.getpriority(os.PRIO_PROCESS, 0)
    for value, expected in (("3", [min(own + 3, 19)]), ("0", [own])):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=os.environ | {NICE_ENV: value}, timeout=60)
        assert out.returncode == 0, out.stderr
        assert out.stdout.strip() == str(expected), (value, out.stdout)
    # a session leader also nices its session's autogroup, where the kernel has them
    if autogroups_on():
        leader = subprocess.run(
            [sys.executable, "-c", code + "print(open('/proc/self/autogroup').read().split()[-1])"],
            capture_output=True, text=True, env=os.environ | {NICE_ENV: "3"}, timeout=60,
            start_new_session=True)
        assert leader.returncode == 0, leader.stderr
        assert leader.stdout.split()[-1] == "3", leader.stdout
    for value, message in (("20", "LEXPOL_NICE_WHEN_READY=20 is outside 0-19"),
                           ("ten", "LEXPOL_NICE_WHEN_READY must be an integer, not 'ten'")):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=os.environ | {NICE_ENV: value}, timeout=60)
        assert out.returncode != 0 and message in out.stderr, (value, out.stderr)

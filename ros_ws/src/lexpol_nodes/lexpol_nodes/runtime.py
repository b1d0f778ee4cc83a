"""Running a node: init, spin, clean shutdown on Ctrl-C, a clear message on a refused config.

rclpy's executors rebuild their wait set over every entity of the node (its topics, timers,
services and the six parameter services) on each callback, in Python: in the lockstep loop that
was a third of the simulator's and the gate's CPU time. Nodes that set ``fast_subscriptions``
(the simulator, the gate, the recorder) spin on :class:`FastSubscriptionExecutor`, which waits
on their subscriptions alone and serves timers and services through the ordinary executor when
due, and at least every 50 ms (a parameter set or a service call waits that long at most; at
5 ms that ordinary executor's pass was a third of the recorder's CPU).
A node that sets ``batch_period_s`` (the recorder: 20 ms) wakes
at most once per that period and then takes every message waiting on every subscription, in
order of receipt.
``LEXPOL_EXECUTOR=single`` keeps the plain SingleThreadedExecutor (for comparison). rclpy's
experimental EventsExecutor has less overhead too, but in this rclpy (7.1.6) it delivered
neither the context node's raw subscription nor the simulator's transient-local context
subscription.
"""

from __future__ import annotations

import ctypes
import functools
import itertools
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from contextlib import ExitStack

import rclpy
from rclpy.exceptions import InvalidHandle
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor, TimeoutException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.subscription import Subscription

EXECUTOR_ENV = "LEXPOL_EXECUTOR"
"""``fast`` (default: :class:`FastSubscriptionExecutor` for the nodes that ask for it) or
``single`` (the plain SingleThreadedExecutor everywhere, for comparison)."""

REALTIME_ENV = "LEXPOL_REALTIME_PRIORITY"
"""A SCHED_FIFO priority (1-99) for the node's process, set before rclpy starts its threads so
that DDS's inherit it (``lexpol up --realtime-priority``); unset or 0: the normal scheduler."""

SUPERVISED_ENV = "LEXPOL_SUPERVISOR_PID"
"""Set by ``lexpol up`` to its pid: the node then dies with it."""
NICE_ENV = "LEXPOL_NICE_WHEN_READY"
"""How much a node lowers its priority once built (``lexpol up --context-nice``)."""
PR_SET_PDEATHSIG = 1


def use_private_domain(override: bool = False) -> None:
    """Put this process, and the nodes it starts, on a DDS domain of its own (derived from the
    pid) with localhost-only discovery, so a benchmark or test run never meets another graph.
    Call before ``rclpy.init``. ``override=False`` keeps a ``ROS_DOMAIN_ID`` already set."""
    put = os.environ.__setitem__ if override else os.environ.setdefault
    put("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
    put("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def die_with_supervisor() -> None:
    """Under ``lexpol up``: have the kernel send SIGINT when the supervisor dies (and exit now if
    it is already gone), so no node outlives it."""
    supervisor = os.environ.get(SUPERVISED_ENV)
    if not supervisor:
        return
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGINT)
    if os.getppid() != int(supervisor):  # it died before the request took effect
        raise SystemExit("the supervisor (lexpol up) is gone")


class FastSubscriptionExecutor(SingleThreadedExecutor):
    """A SingleThreadedExecutor whose node's subscriptions take a fast path (see the module doc).

    Each ``spin_once`` waits on the node's subscriptions alone, through a wait set rebuilt only
    when the set of subscriptions changes, and runs the callbacks of those that have a message.
    Everything else (timers, services, parameter requests) goes through the ordinary executor
    when a timer is due, and otherwise once ``service_period`` has passed since it last did
    (checked after each wait, which lasts at most ``idle_wait``).

    With ``batch_period`` > 0 each wake takes every waiting message (see :func:`take_waiting`)
    and the next wait starts no sooner than ``batch_period`` after this one ended; otherwise
    each wake takes one message per ready subscription.

    :param node: the node to spin.
    :param service_period: the longest delay of services, in seconds (plus at most one wait).
    :param idle_wait: the longest single wait, in seconds.
    :param batch_period: the shortest time between wake-ups, in seconds (0: none).
    """

    def __init__(self, node: Node, service_period: float = 0.05, idle_wait: float = 0.02,
                 batch_period: float = 0.0, context=None) -> None:
        super().__init__(context=context)
        self._node = node
        self._period, self._idle, self._batch = service_period, idle_wait, batch_period
        self._served = 0.0
        self._subs: list[Subscription] = []
        self._wait_set = None

    def can_execute(self, entity) -> bool:
        """When batching, the ordinary pass leaves subscriptions to the fast path, which delivers
        every topic's messages together in order of receipt."""
        if self._batch > 0 and isinstance(entity, Subscription):
            return False
        return super().can_execute(entity)

    def _serve_others(self, most: int = 20) -> None:
        self._served = time.monotonic()
        for _ in range(most):
            try:
                handler, _, _ = self.wait_for_ready_callbacks(timeout_sec=0.0)
            except TimeoutException:
                return
            handler()
            if handler.exception() is not None:
                raise handler.exception()

    def _next_timer_s(self, none_due: float | None = None) -> float:
        """Seconds until the node's next timer is due (``none_due``, or the idle wait, if none
        is)."""
        due = [t.time_until_next_call() for t in self._node.timers if not t.is_canceled()]
        due = [d for d in due if d is not None]
        return min(due) / 1e9 if due else (self._idle if none_due is None else none_due)

    def spin_once(self, timeout_sec: float | None = None) -> None:
        timer_s = self._next_timer_s()
        if timer_s <= 0 or time.monotonic() - self._served >= self._period:
            self._serve_others()
            timer_s = self._next_timer_s()
        if not self._context.ok():
            return
        subs = list(self._node.subscriptions)
        if not subs:  # an empty wait set cannot be waited on: wait the ordinary way
            super().spin_once(timeout_sec=max(0.0, min(timer_s, self._idle)))
            return
        if subs != self._subs:
            self._subs = subs
            self._wait_set = _rclpy.WaitSet(len(subs), 0, 0, 0, 0, 0, self._context.handle)
        try:
            with ExitStack() as held:  # as rclpy does: no handle is destroyed while waited on
                for sub in subs:
                    held.enter_context(sub.handle)
                self._wait_set.clear_entities()
                for sub in subs:
                    self._wait_set.add_subscription(sub.handle)
                self._wait_set.wait(int(max(0.0, min(timer_s, self._idle)) * 1e9))
                woke = time.monotonic() if self._batch > 0 else 0.0
                taken = _take(subs, most=None if self._batch > 0 else 1)
        except InvalidHandle:  # a subscription destroyed meanwhile: the next call rebuilds
            self._subs = []
            return
        deliver(taken)
        if self._batch > 0 and taken:
            rest = self._batch - (time.monotonic() - woke)
            if rest > 0:
                time.sleep(max(0.0, min(rest, self._next_timer_s(none_due=rest))))


def _take(subs: list[Subscription], most: int | None) -> list[tuple[Subscription, tuple]]:
    """Up to ``most`` messages (None: all) from each subscription, whose handles are held."""
    taken = []
    for sub in subs:
        take = functools.partial(sub.handle.take_message, sub.msg_type, sub.raw)
        taken += [(sub, info) for info in itertools.islice(iter(take, None), most)]
    if most is None:
        taken.sort(key=lambda t: t[1][1]["received_timestamp"])
    return taken


def take_waiting(node: Node) -> list[tuple[Subscription, tuple]]:
    """Every message waiting on the node's subscriptions, as ``(subscription, (message,
    message_info))`` in order of receipt: what a batching node drains before it stops."""
    subs = list(node.subscriptions)
    try:
        with ExitStack() as held:
            for sub in subs:
                held.enter_context(sub.handle)
            return _take(subs, most=None)
    except InvalidHandle:
        return []


def deliver(taken: list[tuple[Subscription, tuple]]) -> None:
    """Run each taken message's subscription callback, as rclpy's executor would."""
    for sub, msg_info in taken:
        if sub._callback_type is Subscription.CallbackType.MessageOnly:
            sub.callback(msg_info[0])
        else:
            sub.callback(*msg_info)


def make_executor(node: Node) -> SingleThreadedExecutor:
    """The executor ``node`` spins on: :class:`FastSubscriptionExecutor` when the node sets
    ``fast_subscriptions`` (unless ``LEXPOL_EXECUTOR=single``), else a
    SingleThreadedExecutor."""
    choice = os.environ.get(EXECUTOR_ENV, "fast")
    if choice not in ("fast", "single"):
        raise SystemExit(f"{EXECUTOR_ENV} must be 'fast' or 'single', not {choice!r}")
    if getattr(node, "fast_subscriptions", False) and choice == "fast":
        return FastSubscriptionExecutor(node, batch_period=getattr(node, "batch_period_s", 0.0),
                                        context=node.context)
    return SingleThreadedExecutor(context=node.context)


def check_realtime_priority(priority: int) -> None:
    """Raise SystemExit naming the problem if ``priority`` is not a SCHED_FIFO priority this
    user may take (tried on a short-lived child process)."""
    lo, hi = os.sched_get_priority_min(os.SCHED_FIFO), os.sched_get_priority_max(os.SCHED_FIFO)
    if not lo <= priority <= hi:
        raise SystemExit(f"real-time priority {priority} is outside SCHED_FIFO's {lo}-{hi}")
    try:
        subprocess.run([sys.executable, "-c", "import os; os.sched_setscheduler(0, "
                        f"os.SCHED_FIFO, os.sched_param({priority}))"],
                       check=True, capture_output=True, timeout=30)
    except subprocess.CalledProcessError as e:
        raise SystemExit(f"real-time priority {priority} refused: SCHED_FIFO needs root, "
                         "CAP_SYS_NICE or an rtprio limit (ulimit -r) at least that high "
                         f"({e.stderr.decode().strip().splitlines()[-1]})") from None


def _int_from_env(name: str) -> int:
    """The integer in environment variable ``name`` (0 where unset); a refusal that names it."""
    value = os.environ.get(name, "0")
    try:
        return int(value)
    except ValueError:
        raise SystemExit(f"{name} must be an integer, not {value!r}") from None


def use_realtime_priority() -> None:
    """Put this process on SCHED_FIFO at ``LEXPOL_REALTIME_PRIORITY`` (if set and not 0): the
    threads it has (numpy's BLAS pool starts at import) and, inherited, those it starts."""
    priority = _int_from_env(REALTIME_ENV)
    if priority:
        try:
            for thread in os.listdir("/proc/self/task"):
                os.sched_setscheduler(int(thread), os.SCHED_FIFO, os.sched_param(priority))
        except (OSError, ValueError) as e:
            raise SystemExit(f"{REALTIME_ENV}={priority}: {e}") from None


def nice_when_ready() -> None:
    """Raise every thread's nice value by ``LEXPOL_NICE_WHEN_READY`` (if set and not 0), once the
    node is built: its start-up (imports, model loading, fitting) runs at the priority it was
    started with, so a niced node's start is not slowed further beside a busy loop. Linux keeps
    a nice value per thread, so each thread is set (threads started later inherit it).

    With the kernel's autogroups on (``/proc/sys/kernel/sched_autogroup_enabled``, the default of
    Debian's and Ubuntu's kernels) CPU time is shared between sessions first, so a thread's nice
    value only ranks it within its own session; a node that leads its session (``lexpol up``
    starts each so) sets its session's autogroup nice too, or its nice value would change
    nothing beside the loop's nodes, each in a session of its own."""
    nice = _int_from_env(NICE_ENV)
    if not 0 <= nice <= 19:
        raise SystemExit(f"{NICE_ENV}={nice} is outside 0-19")
    if nice:
        for thread in map(int, os.listdir("/proc/self/task")):
            try:
                os.setpriority(os.PRIO_PROCESS, thread,
                               min(19, os.getpriority(os.PRIO_PROCESS, thread) + nice))
            except ProcessLookupError:  # a thread that ended meanwhile
                pass
        if os.getsid(0) == os.getpid() and autogroups_on():
            with open("/proc/self/autogroup", "w") as f:
                f.write(str(nice))


def autogroups_on() -> bool:
    """Whether the kernel shares CPU time between sessions first (see :func:`nice_when_ready`)."""
    try:
        with open("/proc/sys/kernel/sched_autogroup_enabled") as f:
            return f.read().strip() == "1"
    except OSError:
        return False


def run_node(make: Callable[[], Node], cleanup: Callable[[Node], None] | None = None,
             args=None, stop_between_callbacks: bool = False) -> None:
    """Spin the node ``make`` builds until Ctrl-C (SIGINT) or SIGTERM, then ``cleanup`` it.

    :param stop_between_callbacks: SIGINT and SIGTERM only ask the spin loop to stop, so the
        stop comes between two callbacks; otherwise Ctrl-C raises ``KeyboardInterrupt`` wherever
        the node is, which can leave a callback's work half done (a bag writer's file torn
        mid-record, then finished by ``cleanup``).
    """
    die_with_supervisor()
    use_realtime_priority()
    stop: list[int] = []
    if stop_between_callbacks:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda signum, _frame: stop.append(signum))
    else:
        rclpy.init(args=args)
    try:
        node = make()
    except SystemExit as e:  # a refused configuration: say why, exit non-zero
        print(f"{make.__name__}: {e}", flush=True)
        rclpy.try_shutdown()
        raise
    nice_when_ready()
    try:
        executor = make_executor(node)
        executor.add_node(node)
        while not stop and executor.context.ok():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        if cleanup is not None:
            cleanup(node)
        node.destroy_node()
        rclpy.try_shutdown()


class BackgroundNode:
    """A node in a context of its own, spun in a daemon thread: a probe for benchmarks and
    tests, whose main thread sleeps or waits on processes meanwhile. It spins on the executor
    :func:`make_executor` picks, made at :meth:`start` (the fast one serves the subscriptions the
    node has by then). ``close`` stops the thread and joins it before the executor, node and
    context go (an executor shut down under a thread still in ``spin`` once spun on hot, holding
    up the benchmark's exit).

    :param name: the node's name.
    :param namespace: the node's namespace (``""``: none).
    :param fast_subscriptions: spin on :class:`FastSubscriptionExecutor` (else a
        SingleThreadedExecutor).
    """

    def __init__(self, name: str, namespace: str = "", fast_subscriptions: bool = False) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context, namespace=namespace or None)
        self.node.fast_subscriptions = fast_subscriptions
        self.executor: SingleThreadedExecutor | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)

    def start(self) -> BackgroundNode:
        """Start spinning (create the subscriptions first, so that nothing is missed)."""
        self.executor = make_executor(self.node)
        self.executor.add_node(self.node)
        self._thread.start()
        return self

    def _spin(self) -> None:
        while not self._stop.is_set() and self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except (ExternalShutdownException, InvalidHandle):
                return

    def pause(self) -> None:
        """Stop spinning: messages arriving from now on wait in the subscriptions."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=10)

    def close(self) -> None:
        self.pause()
        if self.executor is not None:
            self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

"""Running a node: init, spin, clean shutdown on Ctrl-C, a clear message on a refused config.

rclpy's experimental EventsExecutor has less overhead per callback, but in this rclpy (7.1.6) it
delivered neither the context node's raw subscription nor the simulator's transient-local
context subscription, so every node spins on the default executor.
"""

import ctypes
import os
import signal
from collections.abc import Callable

import rclpy
from rclpy.node import Node

SUPERVISED_ENV = "LEXPOL_SUPERVISOR_PID"
"""Set by ``lexpol up`` to its pid: the node then dies with it."""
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


def run_node(make: Callable[[], Node], cleanup: Callable[[Node], None] | None = None,
             args=None) -> None:
    die_with_supervisor()
    rclpy.init(args=args)
    try:
        node = make()
    except SystemExit as e:  # a refused configuration: say why, exit non-zero
        print(f"{make.__name__}: {e}", flush=True)
        rclpy.try_shutdown()
        raise
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        if cleanup is not None:
            cleanup(node)
        node.destroy_node()
        rclpy.try_shutdown()

"""Running a node: init, spin, clean shutdown on Ctrl-C, a clear message on a refused config.

rclpy's experimental EventsExecutor has less overhead per callback, but in this rclpy (7.1.6) it
delivered neither the context node's raw subscription nor the simulator's transient-local
context subscription, so every node spins on the default executor.
"""

from collections.abc import Callable

import rclpy
from rclpy.node import Node


def run_node(make: Callable[[], Node], cleanup: Callable[[Node], None] | None = None,
             args=None) -> None:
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

"""Shared by the ROS tests: an isolated DDS domain, a background-spinning probe node, and
publishing a task string from a separate process."""

from __future__ import annotations

import subprocess
import sys
import time

from lexpol_nodes.runtime import BackgroundNode, use_private_domain

use_private_domain()  # conftest chose this run's domain; this adds localhost-only discovery

from conftest import ROOT  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from lexpol_msgs.msg import EpisodeSummary, GatedAction, Observation, TaskContext  # noqa: E402
from lexpol_nodes.qos import (  # noqa: E402
    LATCHED,
    STREAM,
    TOPIC_ACTION,
    TOPIC_CONTEXT,
    TOPIC_DIAGNOSTICS,
    TOPIC_EPISODE,
    TOPIC_OBSERVATION,
)


def publish_from_another_process(text: str, namespace: str = "") -> None:
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "task", text, "--namespace",
                          namespace], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr


class Probe:
    """A test-side node that records what the graph publishes."""

    def __init__(self, namespace: str = "") -> None:
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        self.spun = BackgroundNode("probe", namespace=f"/{namespace}")
        self.node = self.spun.node
        deep = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)  # drop nothing
        self.contexts: list[tuple[float, TaskContext]] = []
        self.observations: list[tuple[float, Observation]] = []
        self.actions: list[GatedAction] = []
        self.episodes: list[EpisodeSummary] = []
        self.diagnostics: list[DiagnosticArray] = []
        n = self.node
        n.create_subscription(TaskContext, TOPIC_CONTEXT,
                              lambda m: self.contexts.append((time.monotonic(), m)), LATCHED)
        n.create_subscription(Observation, TOPIC_OBSERVATION,
                              lambda m: self.observations.append((time.monotonic(), m)), deep)
        n.create_subscription(GatedAction, TOPIC_ACTION, self.actions.append, deep)
        n.create_subscription(EpisodeSummary, TOPIC_EPISODE, self.episodes.append, LATCHED)
        n.create_subscription(DiagnosticArray, TOPIC_DIAGNOSTICS, self.diagnostics.append, STREAM)
        self.obs_pub = n.create_publisher(Observation, TOPIC_OBSERVATION, STREAM)
        self.spun.start()  # in the background, so blocking test steps lose no message

    @staticmethod
    def spin_until(cond, timeout: float, what: str) -> None:
        end = time.monotonic() + timeout
        while not cond():
            if time.monotonic() > end:
                raise AssertionError(f"timed out after {timeout} s waiting for {what}")
            time.sleep(0.02)

    def endpoints(self, kind: str, topic: str) -> set[bytes]:
        """The ids of the ``kind`` ("readers" or "writers") of ``topic`` this probe has
        discovered. A SIGKILLed node's stay in discovery until their lease runs out, so its
        respawn shows as an id not seen before the kill, not as a count."""
        info = {"readers": self.node.get_subscriptions_info_by_topic,
                "writers": self.node.get_publishers_info_by_topic}[kind](topic)
        return {bytes(i.endpoint_gid) for i in info}

    def close(self) -> None:
        self.spun.close()

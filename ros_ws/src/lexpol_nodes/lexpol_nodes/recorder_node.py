"""Recorder node: writes the graph's topics, as serialized CDR, into rosbag2-compatible MCAP bags.

Subscribes: every topic in `topics` (default: all of the graph's), raw, as rosbag2 does
Parameters: output_dir (str, "bags"), bag_name (str, "": lexpol_<date>_<time>),
            split (str, "session": one bag; "episode": a new bag after each /episode_summary),
            compression (str, "zstd"), flush_period_s (float, 1.0),
            topics (string array, all graph topics)
A clean stop (Ctrl-C, SIGTERM) writes the index and metadata.yaml; after a SIGKILL the file is
readable up to the last flush and `lexpol bag repair BAG` rebuilds the rest.
"""

import signal
import time
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from lexpol.bags import BagWriter
from lexpol_nodes.qos import GRAPH_TOPICS, TOPIC_EPISODE, message_class
from lexpol_nodes.runtime import run_node


class RecorderNode(Node):
    def __init__(self) -> None:
        super().__init__("recorder")
        p = self.declare_parameter
        self.output_dir = Path(p("output_dir", "bags").value)
        self.bag_name = p("bag_name", "").value or time.strftime("lexpol_%Y%m%d_%H%M%S")
        self.split = p("split", "session").value
        if self.split not in ("session", "episode"):
            raise SystemExit(f"split must be 'session' or 'episode', not {self.split!r}")
        self.compression = p("compression", "zstd").value
        self.flush_period = p("flush_period_s", 1.0).value
        topics = [t.lstrip("/") for t in p("topics", list(GRAPH_TOPICS)).value]
        unknown = [t for t in topics if t not in GRAPH_TOPICS]
        if unknown:
            raise SystemExit(f"unknown topics {unknown}; known: {sorted(GRAPH_TOPICS)}")
        # recorded under their full names, as rosbag2 records them (/arm1/observation, ...)
        self.topics = {t: GRAPH_TOPICS[t] for t in topics}
        self.full_names = {t: self.resolve_topic_name(t) for t in topics}
        self.part = 0
        self.received = 0
        self.writer = self._open()
        for topic, (type_name, latched) in self.topics.items():
            qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                             else DurabilityPolicy.VOLATILE)
            self.create_subscription(message_class(type_name), topic,
                                     lambda data, t=topic: self.on_message(t, data), qos, raw=True)
        self.create_timer(self.flush_period / 2, lambda: self.writer.maybe_flush())
        self.get_logger().info(f"recording {len(self.topics)} topics to {self.writer.path}")

    def _open(self) -> BagWriter:
        name = self.bag_name if self.split == "session" else f"{self.bag_name}_ep{self.part:04d}"
        writer = BagWriter(self.output_dir / name, self.compression, self.flush_period)
        for topic, (type_name, latched) in self.topics.items():
            writer.add_topic(self.full_names[topic], type_name, latched)
        return writer

    def on_message(self, topic: str, data: bytes) -> None:
        self.writer.write(self.full_names[topic], data)
        self.received += 1
        if self.split == "episode" and topic == TOPIC_EPISODE:
            self.writer.close()
            self.part += 1
            self.writer = self._open()

    def close(self) -> None:
        path = self.writer.close()
        self.get_logger().info(f"closed {path}: {self.received} messages in this session")


def _stop(*_) -> None:
    raise KeyboardInterrupt


def main(args=None) -> None:
    signal.signal(signal.SIGTERM, _stop)  # SIGTERM closes the bag like Ctrl-C does
    run_node(RecorderNode, cleanup=lambda node: node.close(), args=args)


if __name__ == "__main__":
    main()

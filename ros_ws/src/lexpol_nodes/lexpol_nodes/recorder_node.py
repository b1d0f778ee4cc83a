"""Recorder node: writes topics, as serialized CDR, into rosbag2-compatible MCAP bags.

Subscribes: the graph's topics (default), or the ones ``topics`` names, plus every discovered
            topic that ``regex`` finds or, with ``all_topics``, every topic; less those
            ``exclude_regex`` finds (``ros2 bag record NAMES -e RE -x RE -a``). A discovered
            topic is subscribed with its publishers' QoS, and its type hash is theirs.
Parameters: see their descriptors (``ros2 param describe /recorder <name>``); all read-only.
Files: ``output_dir/bag_name/bag_name_N.mcap`` and ``metadata.yaml``; the next file starts
after each episode (``split:=episode``) or at ``max_bag_size`` / ``max_bag_duration_s``, and a
latched topic's last message is written again into each new file. An existing bag is never
overwritten; with ``resume`` a bag whose recorder died is continued in its next file. A clean
stop (Ctrl-C, SIGTERM) writes the index and metadata.yaml; after a SIGKILL the files are
readable up to the last flush and ``lexpol bag repair BAG`` rebuilds the rest.
"""

import time
from functools import partial
from pathlib import Path

from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from lexpol.bags import COMPRESSION, BagError, BagWriter, TopicFilter, installed_type_hash
from lexpol_nodes.params import declare
from lexpol_nodes.qos import GRAPH_TOPICS, TOPIC_EPISODE, message_class, rosbag2_qos
from lexpol_nodes.runtime import deliver, run_node, take_waiting

DISCOVERY_PERIOD_S = 0.5


class RecorderNode(Node):
    fast_subscriptions = True  # spin on runtime.FastSubscriptionExecutor

    def __init__(self) -> None:
        super().__init__("recorder")
        fixed = dict(read_only=True)
        output_dir = Path(declare(self, "output_dir", "bags", "directory the bag goes in", **fixed))
        bag_name = declare(self, "bag_name", "", "bag directory name (empty: "
                           "lexpol_DATE_TIME); an existing bag is refused", **fixed)
        self.split = declare(self, "split", "session", "session: one file unless a size or "
                             "duration limit starts the next; episode: also the next file after "
                             "each episode summary", choices=("session", "episode"), **fixed)
        compression = declare(self, "compression", "zstd", "chunk compression",
                              choices=tuple(k for k in COMPRESSION if k), **fixed)
        flush = declare(self, "flush_period_s", 1.0, "longest time between flushes to disk "
                        "(what a SIGKILL can lose)", minimum=0.01, maximum=3600.0, **fixed)
        max_size = declare(self, "max_bag_size", 0, "bytes per file before the next one "
                           "(0: no limit)", minimum=0, maximum=2**31 - 1, **fixed)
        max_duration = declare(self, "max_bag_duration_s", 0.0, "seconds per file before the "
                               "next one (0: no limit)", minimum=0.0, maximum=1e9, **fixed)
        named = declare(self, "topics", Parameter.Type.STRING_ARRAY, "topics to record: graph "
                        "topic names (relative, resolved in this node's namespace) or full "
                        "names (default: the graph's topics, unless regex or all_topics is set)",
                        **fixed)
        regex = declare(self, "regex", "", "also record discovered topics whose full name this "
                        "regular expression finds (ros2 bag record -e)", **fixed)
        exclude = declare(self, "exclude_regex", "", "never record topics whose full name this "
                          "finds (-x)", **fixed)
        all_topics = declare(self, "all_topics", False, "record every discovered topic (-a)",
                             **fixed)
        resume = declare(self, "resume", False, "continue the bag bag_name if its recorder "
                         "died (files but no metadata.yaml): the torn file is rebuilt and "
                         "recording goes on in the next file (lexpol up's respawn sets it)",
                         **fixed)
        self.batch_period_s = declare(
            self, "batch_period_s", 0.02, "the recorder wakes at most once per this period and "
            "writes every message waiting, stamped with its time of receipt (0: a wake-up per "
            "message)", minimum=0.0, maximum=1.0, **fixed)
        if named is None:
            named = [] if regex or all_topics else list(GRAPH_TOPICS)
        try:
            self.filter = TopicFilter(frozenset(self.resolve_topic_name(t) for t in named if t),
                                      regex, exclude, all_topics)
            name = bag_name or time.strftime("lexpol_%Y%m%d_%H%M%S")
            # A message waits up to one batch period to be written, and writes come once per
            # period: the writer flushes two periods sooner, so that flush_period_s stays the
            # longest a received message can be off disk.
            writer_flush = max(0.005, flush - 2 * self.batch_period_s)
            self.writer = BagWriter(output_dir / name, compression, writer_flush, max_size,
                                    max_duration, resume=resume)
        except BagError as e:
            raise SystemExit(f"recorder: {e}") from None
        self.received = 0
        self.subscribed: set[str] = set()
        self.refused: set[str] = set()  # topics that cannot be recorded here, logged once
        self.episode_topic = self.resolve_topic_name(TOPIC_EPISODE)
        for topic in named:  # the graph's own: known types, subscribed before any discovery
            if topic in GRAPH_TOPICS:
                type_name, latched = GRAPH_TOPICS[topic]
                self._record(self.resolve_topic_name(topic), type_name, latched)
        self.create_timer(DISCOVERY_PERIOD_S, self.discover)
        self.create_timer(flush / 2, lambda: self.writer.maybe_flush())
        if self.writer.resumed_files:
            self.get_logger().warning(f"continuing {self.writer.path} after its "
                                      f"{self.writer.resumed_files} earlier file(s)")
        self.get_logger().info(f"recording to {self.writer.path}: {len(self.subscribed)} topics"
                               + (f", and those matching {regex!r}" if regex else "")
                               + (", and every topic" if all_topics else ""))

    def _record(self, topic: str, type_name: str, latched: bool, qos: list[dict] | None = None,
                type_hash: str = "", reliable: bool = True) -> None:
        try:
            cls = message_class(type_name)
            self.writer.add_topic(topic, type_name, latched, qos, type_hash)
        except (BagError, ImportError, AttributeError, ValueError) as e:
            self.refused.add(topic)
            self.get_logger().warning(f"not recording {topic}: its type {type_name} is not "
                                      f"installed here ({type(e).__name__}: {e})")
            return
        profile = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE if reliable
                             else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                             else DurabilityPolicy.VOLATILE)
        self.create_subscription(cls, topic, partial(self.on_message, topic), profile, raw=True)
        self.subscribed.add(topic)

    def discover(self) -> None:
        """Subscribe each newly discovered topic the filter takes, as its publishers offer it
        (rosbag2's rule: reliable and transient local only when every publisher is)."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subscribed or topic in self.refused or not self.filter.takes(topic):
                continue
            pubs = self.get_publishers_info_by_topic(topic)
            if not pubs:
                continue  # only subscribers so far: wait for a publisher's QoS
            type_name = types[0]
            announced = str(pubs[0].topic_type_hash)
            mine = installed_type_hash(type_name)
            if announced.startswith("RIHS01_") and mine and announced != mine:
                self.refused.add(topic)
                self.get_logger().warning(f"not recording {topic}: its publishers' {type_name} "
                                          f"({announced}) differs from the one installed here "
                                          f"({mine})")
                continue
            self._record(topic, type_name,
                         latched=all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                                     for p in pubs),
                         qos=[rosbag2_qos(p.qos_profile) for p in pubs],
                         type_hash=announced if announced.startswith("RIHS01_") else "",
                         reliable=all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                                      for p in pubs))
            if topic in self.subscribed:
                self.get_logger().info(f"recording {topic} ({type_name})")

    def on_message(self, topic: str, data: bytes, info: dict) -> None:
        self.writer.write(topic, data, info.get("received_timestamp") or None)
        self.received += 1
        if self.split == "episode" and topic == self.episode_topic:
            self.writer.split()

    def close(self) -> None:
        deliver(take_waiting(self))  # what arrived since the last wake-up
        path = self.writer.close()
        self.get_logger().info(f"closed {path}: {self.received} messages in this session")


def main(args=None) -> None:
    # SIGINT and SIGTERM close the bag between two messages, never inside a write.
    run_node(RecorderNode, cleanup=lambda node: node.close(), args=args,
             stop_between_callbacks=True)


if __name__ == "__main__":
    main()

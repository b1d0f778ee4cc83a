"""``lexpol task`` and ``lexpol topic``: what ``ros2 topic pub --once`` and ``ros2 topic
list|echo`` do, for machines without ros2cli (it is not on PyPI)."""

from __future__ import annotations

import argparse
import array
import sys
import time


def make_node(name: str, namespace: str = ""):
    """An rclpy node on a freshly initialised context (the commands' own short-lived node), in
    ``namespace`` so that the graph's relative topic names resolve to that graph's."""
    import rclpy

    rclpy.init()
    return rclpy.create_node(name, namespace="/" + namespace.strip("/"))


def graph_publishers(namespace: str = "", discovery_s: float = 5.0) -> int:
    """How many lexpol simulators already publish observations in ``namespace`` on this
    domain. Discovery has no end marker, so this looks until one is seen or ``discovery_s``
    passes (on a loaded machine, discovering a running graph has taken over 2 s)."""
    from lexpol_nodes.qos import TOPIC_OBSERVATION

    node = make_node("lexpol_probe", namespace)
    topic = node.resolve_topic_name(TOPIC_OBSERVATION)
    try:
        end = time.monotonic() + discovery_s
        while True:
            found = sum(info.node_name == "simulator"  # a probe or a replay is not a graph
                        for info in node.get_publishers_info_by_topic(topic))
            if found or time.monotonic() > end:
                return found
            spin_for(node, 0.1)
    finally:
        import rclpy

        node.destroy_node()
        rclpy.try_shutdown()


def refuse_if_taken(command: str, namespace: str) -> None:
    """Exit 2 when another lexpol graph runs in ``namespace`` on this ROS domain: two graphs in
    one namespace would answer each other's observations and read each other's tasks."""
    import os

    if graph_publishers(namespace):
        from lexpol_nodes.qos import TOPIC_OBSERVATION, in_namespace

        where = f"namespace {namespace!r}" if namespace.strip("/") else "the root namespace"
        raise SystemExit(
            f"lexpol {command}: another lexpol graph is running in {where} on ROS_DOMAIN_ID="
            f"{os.environ.get('ROS_DOMAIN_ID', '0')} ({in_namespace(TOPIC_OBSERVATION, namespace)}"
            " has a publisher); stop it, or give this one its own --namespace (or domain)")


def spin_for(node, seconds: float) -> None:
    """Spin ``node`` for ``seconds`` (discovery, delivery)."""
    import rclpy

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)


def context_matched(node, pub) -> bool:
    """Whether the task publisher ``pub`` (of ``node``) has matched the graph's context node and
    every other reader discovered so far: only then does a task string reach the context node
    (the topic is not latched, and a recorder often matches first)."""
    readers = node.get_subscriptions_info_by_topic(pub.topic_name)
    return (any(r.node_name == "context" for r in readers)
            and pub.get_subscription_count() >= len(readers))


def publish_task(text: str | bytes, wait_s: float = 10.0, namespace: str = "") -> bool:
    """Publish one task description to the graph in ``namespace`` (``ros2 topic pub --once``)
    once :func:`context_matched`; True when every matched reader has acknowledged it."""
    import rclpy
    from std_msgs.msg import String

    from lexpol_nodes.qos import STREAM, TOPIC_TASK, serialize_string

    node = make_node("lexpol_task", namespace)
    try:
        pub = node.create_publisher(String, TOPIC_TASK, STREAM)
        end = time.monotonic() + wait_s
        while not context_matched(node, pub) and time.monotonic() < end:
            spin_for(node, 0.05)
        if pub.get_subscription_count() == 0:
            return False
        if not context_matched(node, pub):
            print(f"lexpol task: no lexpol context node on {pub.topic_name}; publishing to the "
                  f"{pub.get_subscription_count()} subscriber(s) there", file=sys.stderr)
        if isinstance(text, bytes):  # raw bytes: published serialized, as given
            pub.publish(serialize_string(text))
        else:
            pub.publish(String(data=text))
        # A matched reader may not yet have matched this writer, and then drops the sample (seen
        # under load): wait until every reader has acknowledged it, so that it is resent.
        from rclpy.duration import Duration

        return pub.wait_for_all_acked(Duration(seconds=max(wait_s, 1.0)))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def cmd_task(args: argparse.Namespace) -> int:
    from lexpol_nodes.qos import TOPIC_TASK, in_namespace

    if not publish_task(args.text, args.wait, args.namespace):
        print(f"lexpol task: no subscriber on {in_namespace(TOPIC_TASK, args.namespace)} "
              f"received it within {args.wait} s (is the graph up?)", file=sys.stderr)
        return 1
    print(f"published: {args.text!r}")
    return 0


def _to_plain(msg, max_array: int = 8):
    if hasattr(msg, "get_fields_and_field_types"):
        return {f: _to_plain(getattr(msg, f), max_array) for f in msg.get_fields_and_field_types()}
    if isinstance(msg, bytes | bytearray | array.array) or hasattr(msg, "dtype"):
        msg = [m.item() if hasattr(m, "item") else m for m in msg]
    if isinstance(msg, list | tuple):
        items = [_to_plain(m, max_array) for m in msg[:max_array]]
        return items + [f"... ({len(msg)} items)"] if len(msg) > max_array else items
    return msg


def cmd_topic(args: argparse.Namespace) -> int:
    import yaml

    node = make_node("lexpol_topic")
    try:
        spin_for(node, args.discovery)
        topics = dict(node.get_topic_names_and_types())
        if args.action == "list":
            for name, types in sorted(topics.items()):
                print(f"{name}  [{', '.join(types)}]" if args.types else name)
            return 0
        if args.topic not in topics:
            print(f"lexpol topic echo: no topic {args.topic!r}; known: {sorted(topics)}",
                  file=sys.stderr)
            return 1
        from lexpol_nodes.qos import GRAPH_TOPICS, LATCHED, STREAM, graph_topic, message_class

        cls = message_class(topics[args.topic][0])
        seen = [0]

        def show(msg) -> None:
            seen[0] += 1
            print(yaml.safe_dump(_to_plain(msg, args.max_array), sort_keys=False).rstrip())
            print("---", flush=True)

        latched = GRAPH_TOPICS.get(graph_topic(args.topic), ("", False))[1]
        node.create_subscription(cls, args.topic, show, LATCHED if latched else STREAM)
        import rclpy

        while args.count <= 0 or seen[0] < args.count:
            rclpy.spin_once(node, timeout_sec=0.1)
        return 0
    except KeyboardInterrupt:
        return 0
    finally:
        node.destroy_node()
        import rclpy

        rclpy.try_shutdown()

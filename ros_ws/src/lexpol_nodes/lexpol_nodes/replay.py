"""``lexpol replay``: republish a bag with its timing (like ``ros2 bag play``), or re-run a
policy on its observations."""

from __future__ import annotations

import argparse
import sys
import time

from lexpol_nodes.topic_tools import make_node, spin_for


def cmd_replay(args: argparse.Namespace) -> int:
    from lexpol.bags import BagError, read_messages

    if args.policy:
        from lexpol.review import replay_policy

        try:
            r = replay_policy(args.bag, args.policy)
        except (BagError, ValueError) as e:
            print(f"lexpol replay: error: {e}", file=sys.stderr)
            return 2
        print(f"{args.policy} on {args.bag}: {r.actions} actions, mean |diff| "
              f"{r.mean_abs_diff:.3g}, max |diff| {r.max_abs_diff:.3g}, identical "
              f"{r.identical_fraction:.1%}")
        return 0
    import rclpy

    from lexpol_nodes.qos import GRAPH_TOPICS, LATCHED, STREAM, graph_topic, message_class

    topics = set(args.topics) if args.topics else None
    try:
        messages = list(read_messages(args.bag, topics))
    except BagError as e:
        print(f"lexpol replay: error: {e}", file=sys.stderr)
        return 2
    if not messages:
        from lexpol.bags import bag_info

        known = sorted(bag_info(args.bag)["topics"])
        wanted = f"on {sorted(topics)}" if topics else "at all"
        print(f"lexpol replay: error: {args.bag} has no messages {wanted}; its topics: {known}",
              file=sys.stderr)
        return 2
    from lexpol.bags import bag_info

    recorded = bag_info(args.bag)["topics"]

    def latched(topic: str) -> bool:  # as recorded (offered QoS), else as the graph has it
        qos = recorded.get(topic, {}).get("qos") or []
        if qos:
            return any(q.get("durability") == "transient_local" for q in qos)
        return GRAPH_TOPICS.get(graph_topic(topic), ("", False))[1]

    node = make_node("lexpol_replay")
    pubs = {}
    for m in messages:
        if m.topic in pubs:
            continue
        try:
            pubs[m.topic] = node.create_publisher(message_class(m.type_name), m.topic,
                                                  LATCHED if latched(m.topic) else STREAM)
        except (ImportError, AttributeError, ValueError):
            pubs[m.topic] = None
            print(f"lexpol replay: {m.topic} ({m.type_name}) is not replayed: the type is not "
                  "installed here", file=sys.stderr)
    skipped = {t for t, p in pubs.items() if p is None}
    messages = [m for m in messages if m.topic not in skipped]
    if messages and args.start_offset > 0:  # each latched topic's last earlier message first
        from dataclasses import replace

        start = messages[0].log_time_ns + round(args.start_offset * 1e9)
        before = {m.topic: replace(m, log_time_ns=start) for m in messages
                  if m.log_time_ns < start and latched(m.topic)}
        messages = list(before.values()) + [m for m in messages if m.log_time_ns >= start]
    if not messages:
        print(f"lexpol replay: error: nothing to replay (types not installed: {sorted(skipped)}"
              f", --start-offset {args.start_offset} s)", file=sys.stderr)
        node.destroy_node()
        rclpy.try_shutdown()
        return 2
    pubs = {t: p for t, p in pubs.items() if p is not None}
    clock = None
    if args.clock:  # like ros2 bag play --clock: the recorded time, for use_sim_time nodes
        from builtin_interfaces.msg import Time
        from rosgraph_msgs.msg import Clock

        from lexpol_nodes.qos import CLOCK_QOS

        clock = node.create_publisher(Clock, "/clock", CLOCK_QOS)
    spin_for(node, 1.0)  # discovery
    if args.wait_for_subscribers:
        end = time.monotonic() + args.wait_for_subscribers
        while any(p.get_subscription_count() == 0 for p in pubs.values()):
            if time.monotonic() > end:
                print("lexpol replay: not every topic has a subscriber; playing anyway",
                      file=sys.stderr)
                break
            spin_for(node, 0.05)
    try:
        while True:
            start_wall, start_bag = time.monotonic(), messages[0].log_time_ns
            for m in messages:
                due = start_wall + (m.log_time_ns - start_bag) * 1e-9 / args.rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                if clock is not None:
                    clock.publish(Clock(clock=Time(sec=m.log_time_ns // 10**9,
                                                   nanosec=m.log_time_ns % 10**9)))
                pubs[m.topic].publish(m.data)  # serialized CDR, republished as recorded
            print(f"replayed {len(messages)} messages on {len(pubs)} topics", flush=True)
            if not args.loop:
                break
    except KeyboardInterrupt:
        pass
    finally:
        from rclpy.duration import Duration

        for pub in pubs.values():  # reliable readers get the last messages before the node goes
            pub.wait_for_all_acked(Duration(seconds=5))
        node.destroy_node()
        rclpy.try_shutdown()
    return 0

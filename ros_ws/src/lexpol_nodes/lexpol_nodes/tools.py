"""What ros2cli would do, for machines without it: `lexpol up|task|topic|demo`.

ros2cli, launch and rosbag2 are not on PyPI, so these live here. ``lexpol`` (the library's CLI)
forwards these subcommands to :func:`main` after putting the built workspace on the path.
"""

from __future__ import annotations

import argparse
import array
import os
import signal
import subprocess
import sys
import threading
import time
from collections import defaultdict
from pathlib import Path

NODES = ("context_node", "gating_policy_node", "simulator_node")
ROOT = Path(__file__).resolve()


def _default_bundle() -> str:
    from lexpol.bundle import COMMITTED_BUNDLES

    return str(COMMITTED_BUNDLES / "mt10-scripted-gate")


BUNDLE_HELP = ("policy bundle: a directory, or a committed bundle's name (mt10-scripted-gate, "
               "the default; mt10-lexpol-sac: end-to-end LEXPOL trained by SAC)")


# --- lexpol up --------------------------------------------------------------------------------
class Graph:
    """The lexpol nodes, each in its own process; stop() ends them all cleanly."""

    def __init__(self, bundle: str, task: str = "reach-v3", sim_params: dict | None = None,
                 quiet: bool = False, log_dir: Path | None = None,
                 record: dict | None = None) -> None:
        params = {
            "context_node": {},
            "gating_policy_node": {"bundle": bundle},
            "simulator_node": {"task": task} | (sim_params or {}),
        }
        if task.startswith("tmaze-"):  # the 2-D T-maze scene: its own sizes and task texts
            params["context_node"]["tasks"] = "TMAZE"
            params["gating_policy_node"] |= {"obs_dim": 3, "act_dim": 2}
        nodes = list(NODES)
        if record is not None:  # recorder parameters, e.g. {"output_dir": "bags"}
            params["recorder_node"] = record
            nodes.insert(0, "recorder_node")  # first, so it hears the first messages
        self.procs: list[subprocess.Popen] = []
        self.names = nodes
        for node in nodes:
            args = [f"{k}:={v}" for k, v in params[node].items()]
            cmd = [sys.executable, "-m", f"lexpol_nodes.{node}", "--ros-args"]
            for a in args:
                cmd += ["-p", a]
            out = subprocess.DEVNULL if quiet else None
            if log_dir is not None:
                out = open(Path(log_dir) / f"{node}.log", "w")  # noqa: SIM115 (lives with the process)
            self.procs.append(subprocess.Popen(
                cmd, stdout=out, stderr=subprocess.STDOUT if out is not None else None,
                start_new_session=True))

    def alive(self) -> bool:
        return all(p.poll() is None for p in self.procs)

    def stop(self, timeout: float = 10.0) -> list[int]:
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        deadline = time.monotonic() + timeout
        for p in self.procs:
            try:
                p.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        return [p.returncode for p in self.procs]


def cmd_up(args: argparse.Namespace) -> int:
    record = {"output_dir": args.record, "split": args.split} if args.record else None
    graph = Graph(args.bundle, args.task, record=record)
    print(f"lexpol up: {len(graph.procs)} nodes (Ctrl-C stops all); bundle {args.bundle}",
          flush=True)
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    while not stop.is_set() and graph.alive():
        stop.wait(0.5)
    codes = graph.stop()
    print(f"lexpol up: stopped (exit codes {codes})", flush=True)
    return 0 if stop.is_set() else 1


# --- small rclpy helpers ----------------------------------------------------------------------
def _node(name: str):
    import rclpy

    rclpy.init()
    return rclpy.create_node(name)


def _spin_for(node, seconds: float) -> None:
    import rclpy

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)


def publish_task(text: str | bytes, wait_s: float = 10.0) -> bool:
    """Publish one task description once a subscriber is matched (``ros2 topic pub --once``)."""
    import rclpy
    from std_msgs.msg import String

    from lexpol_nodes.qos import STREAM, TOPIC_TASK

    node = _node("lexpol_task")
    try:
        pub = node.create_publisher(String, TOPIC_TASK, STREAM)
        end = time.monotonic() + wait_s
        while pub.get_subscription_count() == 0 and time.monotonic() < end:
            _spin_for(node, 0.05)
        if pub.get_subscription_count() == 0:
            return False
        if isinstance(text, bytes):  # raw bytes: published serialized, as given
            pub.publish(_cdr_string(text))
        else:
            pub.publish(String(data=text))
        _spin_for(node, 0.3)  # let reliable delivery finish before the node goes away
        return True
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def _cdr_string(payload: bytes) -> bytes:
    data = payload + b"\0"
    return b"\x00\x01\x00\x00" + len(data).to_bytes(4, "little") + data


def cmd_task(args: argparse.Namespace) -> int:
    if not publish_task(args.text, args.wait):
        print(f"lexpol task: no subscriber on /task_description within {args.wait} s "
              "(is the graph up?)", file=sys.stderr)
        return 1
    print(f"published: {args.text!r}")
    return 0


# --- lexpol topic -----------------------------------------------------------------------------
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

    node = _node("lexpol_topic")
    try:
        _spin_for(node, args.discovery)
        topics = dict(node.get_topic_names_and_types())
        if args.action == "list":
            for name, types in sorted(topics.items()):
                print(f"{name}  [{', '.join(types)}]" if args.types else name)
            return 0
        if args.topic not in topics:
            print(f"lexpol topic echo: no topic {args.topic!r}; known: {sorted(topics)}",
                  file=sys.stderr)
            return 1
        from lexpol_nodes.qos import LATCHED, STREAM, message_class

        cls = message_class(topics[args.topic][0])
        seen = [0]

        def show(msg) -> None:
            seen[0] += 1
            print(yaml.safe_dump(_to_plain(msg, args.max_array), sort_keys=False).rstrip())
            print("---", flush=True)

        latched = args.topic in ("/task_context", "/episode_summary")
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


# --- lexpol demo ------------------------------------------------------------------------------
DEMO_INSTRUCTIONS = (
    "Open a drawer.",
    "please push the drawer shut",
    "Reach a goal position.",
    "shove that puck over to the goal spot",
    "pick up the puck and drop it on the target",
    "open the door please",
    "press the button from above",
    "Insert a peg sideways.",
    "slide the window open",
    "Push and close a window.",
)


def run_demo(bundle: str, instructions=DEMO_INSTRUCTIONS, episode_timeout: float = 60.0,
             quiet: bool = True, record: dict | None = None) -> list[dict]:
    """Bring the graph up, run one episode per instruction, shut down; the per-instruction rows."""
    import numpy as np
    import rclpy
    from lexpol_msgs.msg import EpisodeSummary, GatedAction, TaskContext
    from std_msgs.msg import String

    from lexpol_nodes.qos import (
        LATCHED,
        STREAM,
        TOPIC_ACTION,
        TOPIC_CONTEXT,
        TOPIC_EPISODE,
        TOPIC_TASK,
    )

    graph = Graph(bundle, quiet=quiet, record=record)
    rclpy.init()
    node = rclpy.create_node("lexpol_demo")
    contexts: dict[str, TaskContext] = {}
    summaries: list[EpisodeSummary] = []
    weights: dict[int, list] = defaultdict(list)
    names: list[str] = []

    def on_action(msg: GatedAction) -> None:
        if not msg.hold:
            weights[msg.episode_id].append(np.asarray(msg.gate_weights))
            names[:] = msg.expert_names

    node.create_subscription(TaskContext, TOPIC_CONTEXT, lambda m: contexts.__setitem__(m.text, m),
                             LATCHED)
    node.create_subscription(EpisodeSummary, TOPIC_EPISODE, summaries.append, LATCHED)
    node.create_subscription(GatedAction, TOPIC_ACTION, on_action, STREAM)
    pub = node.create_publisher(String, TOPIC_TASK, STREAM)
    rows = []
    try:
        end = time.monotonic() + 90
        listeners = 2 if record is not None else 1  # the context node (and the recorder)
        while pub.get_subscription_count() < listeners or node.count_publishers(TOPIC_ACTION) == 0:
            if time.monotonic() > end or not graph.alive():
                raise RuntimeError("the graph did not come up (see the node logs above)")
            rclpy.spin_once(node, timeout_sec=0.1)
        for text in instructions:
            t0 = time.monotonic()
            pub.publish(String(data=text))
            row = {"instruction": text, "success": False, "task": "", "expert": "", "steps": 0}
            while time.monotonic() - t0 < episode_timeout:
                rclpy.spin_once(node, timeout_sec=0.05)
                ctx = contexts.get(text)
                done = [s for s in summaries if ctx and s.context_revision == ctx.revision]
                if done:
                    s = done[0]
                    w = np.mean(weights[s.episode_id], axis=0) if weights[s.episode_id] else None
                    row.update(success=bool(s.success), task=s.task, steps=int(s.steps),
                               expert=names[int(w.argmax())] if w is not None else "",
                               weight=float(w.max()) if w is not None else 0.0)
                    break
            row["seconds"] = round(time.monotonic() - t0, 1)
            rows.append(row)
            mark = "ok  " if row["success"] else "FAIL"
            print(f"{mark} {text!r:50s} -> {row['task']:24s} expert {row['expert']:24s} "
                  f"{row['steps']:3d} steps {row['seconds']:5.1f} s", flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        graph.stop()
    return rows


def cmd_demo(args: argparse.Namespace) -> int:
    t0 = time.monotonic()
    record = {"output_dir": args.record, "bag_name": "demo"} if args.record else None
    rows = run_demo(args.bundle, quiet=not args.verbose, record=record)
    ok = sum(r["success"] for r in rows)
    print(f"\n{ok}/{len(rows)} instructions succeeded in {time.monotonic() - t0:.0f} s "
          f"(bundle {args.bundle})")
    return 0 if ok >= args.require else 1


# --- lexpol replay ----------------------------------------------------------------------------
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

    from lexpol_nodes.qos import GRAPH_TOPICS, LATCHED, STREAM, message_class

    topics = set(args.topics) if args.topics else None
    try:
        messages = list(read_messages(args.bag, topics))
    except BagError as e:
        print(f"lexpol replay: error: {e}", file=sys.stderr)
        return 2
    node = _node("lexpol_replay")
    pubs = {}
    for m in messages:
        if m.topic not in pubs:
            latched = GRAPH_TOPICS.get(m.topic, ("", False))[1]
            pubs[m.topic] = node.create_publisher(message_class(m.type_name), m.topic,
                                                  LATCHED if latched else STREAM)
    _spin_for(node, 1.0)  # discovery
    if args.wait_for_subscribers:
        end = time.monotonic() + args.wait_for_subscribers
        while any(p.get_subscription_count() == 0 for p in pubs.values()):
            if time.monotonic() > end:
                print("lexpol replay: not every topic has a subscriber; playing anyway",
                      file=sys.stderr)
                break
            _spin_for(node, 0.05)
    try:
        while True:
            start_wall, start_bag = time.monotonic(), messages[0].log_time_ns
            for m in messages:
                due = start_wall + (m.log_time_ns - start_bag) * 1e-9 / args.rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                pubs[m.topic].publish(m.data)  # serialized CDR, republished as recorded
            print(f"replayed {len(messages)} messages on {len(pubs)} topics", flush=True)
            if not args.loop:
                break
    except KeyboardInterrupt:
        pass
    finally:
        _spin_for(node, 0.3)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def add_subcommands(sub) -> None:
    """Register up/task/topic/demo on the ``lexpol`` argument parser."""
    u = sub.add_parser("up", help="start the ROS 2 graph (one process per node)")
    u.add_argument("--bundle", default=_default_bundle(), help=BUNDLE_HELP)
    u.add_argument("--task", default="reach-v3", help="initial scene")
    u.add_argument("--record", metavar="DIR", help="also run the recorder, writing bags to DIR")
    u.add_argument("--split", choices=["session", "episode"], default="session",
                   help="with --record: one bag, or one per episode")
    u.set_defaults(func=cmd_up)
    t = sub.add_parser("task", help="publish one task description to /task_description")
    t.add_argument("text")
    t.add_argument("--wait", type=float, default=10.0, help="seconds to wait for a subscriber")
    t.set_defaults(func=cmd_task)
    tp = sub.add_parser("topic", help="list or echo topics")
    tp.add_argument("action", choices=["list", "echo"])
    tp.add_argument("topic", nargs="?")
    tp.add_argument("--types", action="store_true", help="list: show message types")
    tp.add_argument("--count", type=int, default=0, help="echo: stop after N messages")
    tp.add_argument("--max-array", type=int, default=8, help="echo: array items shown")
    tp.add_argument("--discovery", type=float, default=1.5, help="seconds of DDS discovery")
    tp.set_defaults(func=cmd_topic)
    r = sub.add_parser("replay", help="republish a bag with its timing (like ros2 bag play)")
    r.add_argument("bag")
    r.add_argument("--rate", type=float, default=1.0, help="playback speed factor")
    r.add_argument("--loop", action="store_true", help="play again and again")
    r.add_argument("--topics", nargs="+", help="only these topics")
    r.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="SECONDS",
                   help="first wait up to this long for a subscriber on every topic")
    r.add_argument("--policy", help="instead: re-run this bundle on the recorded observations "
                   "and report how far its actions are from the recorded ones")
    r.set_defaults(func=cmd_replay)
    d = sub.add_parser("demo", help="bring the graph up and run the demo instructions")
    d.add_argument("--bundle", default=_default_bundle(), help=BUNDLE_HELP)
    d.add_argument("--require", type=int, default=9, help="successes needed for exit status 0")
    d.add_argument("--verbose", action="store_true", help="show the nodes' logs")
    d.add_argument("--record", metavar="DIR", help="record the demo into DIR/demo")
    d.set_defaults(func=cmd_demo)


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="lexpol")
    add_subcommands(p.add_subparsers(dest="command", required=True))
    args = p.parse_args(argv)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return args.func(args)

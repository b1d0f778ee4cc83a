"""The ROS side of the ``lexpol`` command: ``up``, ``task``, ``topic``, ``record``, ``replay``
and ``demo``.

``lexpol`` finds these through the ``lexpol.commands`` entry point that this package declares,
so the library never imports ROS; they are there when the built workspace is sourced
(``source scripts/ros_env.sh``).
"""

from __future__ import annotations

import os

from lexpol_nodes.demo import cmd_demo
from lexpol_nodes.graph import BUNDLE_HELP, CONTEXT_NICE, cmd_up, default_bundle
from lexpol_nodes.record import add_parser as add_record_parser
from lexpol_nodes.replay import cmd_replay
from lexpol_nodes.topic_tools import cmd_task, cmd_topic


def add_subcommands(sub) -> None:
    """Register up/task/topic/replay/demo on the ``lexpol`` argument parser's subcommands."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    u = sub.add_parser("up", help="start the ROS 2 graph (one process per node)")
    u.add_argument("--bundle", default=default_bundle(), help=BUNDLE_HELP)
    u.add_argument("--task", default="reach-v3", help="initial scene")
    u.add_argument("--record", metavar="DIR", help="also run the recorder, writing bags to DIR")
    u.add_argument("--split", choices=["session", "episode"], default="session",
                   help="with --record: one file, or the next file of the bag after each "
                        "episode (the latched context is written again into each)")
    u.add_argument("--namespace", default="", metavar="NS",
                   help="put every node and topic under /NS (two graphs on one domain)")
    u.add_argument("--params", metavar="FILE.yaml",
                   help="a ROS parameters file (simulator: ros__parameters: ..., or /**: for "
                        "every node); its values win over this command's own")
    u.add_argument("--realtime-priority", type=int, default=0, metavar="N",
                   help="run the simulator and the gate (the lockstep loop) on SCHED_FIFO at "
                        "priority N, 1-99 (needs root, CAP_SYS_NICE or ulimit -r; 0: off)")
    u.add_argument("--context-nice", type=int, default=CONTEXT_NICE, metavar="N",
                   help=f"the context node lowers itself to nice N once ready, 0-19 (default "
                        f"{CONTEXT_NICE}: its text encoding takes the time the lockstep loop "
                        "leaves; 0: the loop's own)")
    u.set_defaults(func=cmd_up)
    t = sub.add_parser("task", help="publish one task description to /task_description")
    t.add_argument("text")
    t.add_argument("--wait", type=float, default=10.0, help="seconds to wait for a subscriber")
    t.add_argument("--namespace", default="", metavar="NS", help="the graph under /NS")
    t.set_defaults(func=cmd_task)
    tp = sub.add_parser("topic", help="list or echo topics")
    tp.add_argument("action", choices=["list", "echo"])
    tp.add_argument("topic", nargs="?")
    tp.add_argument("--types", action="store_true", help="list: show message types")
    tp.add_argument("--count", type=int, default=0, help="echo: stop after N messages")
    tp.add_argument("--max-array", type=int, default=8, help="echo: array items shown")
    tp.add_argument("--discovery", type=float, default=1.5, help="seconds of DDS discovery")
    tp.set_defaults(func=cmd_topic)
    add_record_parser(sub)
    r = sub.add_parser("replay", help="republish a bag with its timing (like ros2 bag play)")
    r.add_argument("bag")
    r.add_argument("--rate", type=float, default=1.0, help="playback speed factor")
    r.add_argument("--loop", action="store_true", help="play again and again")
    r.add_argument("--start-offset", type=float, default=0.0, metavar="SECONDS",
                   help="start this far into the bag (latched topics' last earlier message "
                        "is played first)")
    r.add_argument("--topics", nargs="+", help="only these topics")
    r.add_argument("--clock", action="store_true",
                   help="also publish /clock with the recorded time (like ros2 bag play --clock)")
    r.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="SECONDS",
                   help="first wait up to this long for a subscriber on every topic")
    r.add_argument("--policy", help="instead: re-run this bundle on the recorded observations "
                   "and report how far its actions are from the recorded ones")
    r.set_defaults(func=cmd_replay)
    d = sub.add_parser("demo", help="bring the graph up and run the demo instructions")
    d.add_argument("--bundle", default=default_bundle(), help=BUNDLE_HELP)
    d.add_argument("--require", type=int, default=9, help="successes needed for exit status 0")
    d.add_argument("--verbose", action="store_true", help="show the nodes' logs")
    d.add_argument("--record", metavar="DIR", help="record the demo into DIR/demo")
    d.add_argument("--namespace", default="", metavar="NS",
                   help="run the demo's graph under /NS")
    d.set_defaults(func=cmd_demo)

"""``lexpol up``: the graph supervisor that runs each lexpol node in its own process."""

from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from lexpol import tmaze_env

NODES = ("context_node", "gating_policy_node", "simulator_node")
BUNDLE_HELP = ("policy bundle: a directory, or a committed bundle's name (mt10-scripted-gate, "
               "the default; mt10-lexpol-sac: end-to-end LEXPOL trained by SAC)")


def default_bundle() -> str:
    from lexpol.bundle import COMMITTED_BUNDLES

    return str(COMMITTED_BUNDLES / "mt10-scripted-gate")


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
            params["gating_policy_node"] |= {"obs_dim": tmaze_env.OBS_DIM,
                                             "act_dim": tmaze_env.ACT_DIM}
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
                out = open(Path(log_dir) / f"{node}.log", "w")  # lives with the process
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

"""``lexpol up``: the graph supervisor that runs each lexpol node in its own process.

Like launch's ``respawn``, a node that dies is started again after a back-off (1 s, doubling to
30 s, reset once it has run for a minute), and each death is logged. The nodes die with the
supervisor: each asks the kernel for SIGINT when its parent dies (``PR_SET_PDEATHSIG``, see
:mod:`lexpol_nodes.runtime`), so a ``lexpol up`` that is killed outright leaves no node running
on its domain.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from lexpol import tmaze_env
from lexpol_nodes.runtime import (
    NICE_ENV,
    REALTIME_ENV,
    SUPERVISED_ENV,
    check_realtime_priority,
)

BUNDLE_HELP = ("policy bundle: a directory, or a committed bundle's name (mt10-scripted-gate, "
               "the default; mt10-lexpol-sac: end-to-end LEXPOL trained by SAC)")


def default_bundle() -> str:
    from lexpol.bundle import COMMITTED_BUNDLES

    return str(COMMITTED_BUNDLES / "mt10-scripted-gate")


RESPAWN_BACKOFF_S = (1.0, 30.0)
"""First and longest wait before a dead node is started again."""
STABLE_AFTER_S = 60.0
"""A node that ran this long before dying is respawned after the first back-off again."""
REALTIME_NODES = ("simulator_node", "gating_policy_node")
"""The lockstep loop's two nodes: what ``--realtime-priority`` puts on SCHED_FIFO (not the
context node, whose text encoding is seconds of compute, nor the recorder's disk writes)."""
CONTEXT_NICE = 10
"""The context node's default nice value once it is ready (``lexpol up --context-nice``): in a
storm of task strings its encoding would take a core from the lockstep loop; niced, it takes the
time the loop leaves. Its start-up runs un-niced (started niced beside a busy machine it came up in
50 s, against 37 s un-niced)."""


def node_environment(node: str, realtime_priority: int | str, context_nice: int | str) -> dict:
    """The environment variables ``node`` runs with (``Graph`` and the launch file both use it):
    the loop's SCHED_FIFO priority, and the nice value the context node takes once ready."""
    if node in REALTIME_NODES:
        return {REALTIME_ENV: str(realtime_priority)}
    if node == "context_node":
        return {NICE_ENV: str(context_nice)}
    return {}


def _context_parameters(bundle: str) -> dict:
    """The context node's parameters that follow from the bundle (those other than the node's
    defaults): the encoder and the benchmark :func:`lexpol.serving.context_settings` gives. A
    bundle that cannot be read is left to the gating node to refuse, by name."""
    from lexpol.bundle import BundleError
    from lexpol.encoder import DEFAULT_ENCODER
    from lexpol.serving import DEFAULT_TASKS, context_settings

    try:
        encoder, tasks = context_settings(bundle)
    except BundleError:
        return {}
    params = {}
    if tasks != DEFAULT_TASKS:
        params["tasks"] = tasks
    if encoder != DEFAULT_ENCODER:
        params["encoder"] = encoder
    return params


def node_parameters(bundle: str, task: str = "reach-v3", sim_params: dict | None = None,
                    record: dict | None = None) -> dict[str, dict]:
    """The graph's nodes (their ``lexpol_nodes`` module names, in start order) and the
    parameters each gets: what ``lexpol up`` starts and what ``lexpol.launch.py`` launches."""
    params = {  # every node but the clock's source runs on sim time
        "context_node": {"use_sim_time": True},
        "gating_policy_node": {"bundle": bundle, "use_sim_time": True},
        "simulator_node": {"task": task} | (sim_params or {}),
    }
    params["context_node"] |= _context_parameters(bundle)
    if task.startswith("tmaze-"):  # the 2-D T-maze scene: its own sizes and task texts
        params["context_node"]["tasks"] = "TMAZE"
        params["gating_policy_node"] |= {"obs_dim": tmaze_env.OBS_DIM,
                                         "act_dim": tmaze_env.ACT_DIM}
    if record is not None:  # recorder parameters, e.g. {"output_dir": "bags"}; log time is
        # the wall-clock receive time, as rosbag2's; first, so it hears the first messages.
        # The bag is named now, so that a respawned recorder continues it (a new file in it).
        record = {"bag_name": time.strftime("lexpol_%Y%m%d_%H%M%S"), "resume": True} | record
        params = {"recorder_node": record} | params
    return params


def namespace_remaps(namespace: str) -> list[tuple[str, str]]:
    """A graph under ``namespace`` keeps its own clock: /clock is global by convention."""
    ns = namespace.strip("/")
    return [("/clock", f"/{ns}/clock")] if ns else []


class Graph:
    """The lexpol nodes, each in its own process; stop() ends them all cleanly, respawn() starts
    the dead ones again."""

    def __init__(self, bundle: str, task: str = "reach-v3", sim_params: dict | None = None,
                 quiet: bool = False, log_dir: Path | None = None,
                 record: dict | None = None, namespace: str = "",
                 params_file: str | None = None, realtime_priority: int = 0,
                 context_nice: int = CONTEXT_NICE) -> None:
        if realtime_priority:
            check_realtime_priority(realtime_priority)
        if not 0 <= context_nice <= 19:
            raise SystemExit(f"context nice {context_nice} is outside 0-19 (0: the loop's own)")
        self.realtime_priority, self.context_nice = realtime_priority, context_nice
        self.params = node_parameters(bundle, task, sim_params, record)
        self.quiet, self.log_dir = quiet, log_dir
        self.namespace = namespace.strip("/")
        self.params_file = params_file
        self.names = list(self.params)
        self.procs = [self._start(node) for node in self.names]
        self.started = [time.monotonic()] * len(self.names)
        self.backoff = [RESPAWN_BACKOFF_S[0]] * len(self.names)
        self.due: list[float | None] = [None] * len(self.names)
        self.deaths: list[tuple[str, int]] = []
        """Every death seen by :meth:`respawn`: (node, exit code)."""

    def _start(self, node: str) -> subprocess.Popen:
        cmd = [sys.executable, "-m", f"lexpol_nodes.{node}", "--ros-args"]
        for k, v in self.params[node].items():
            cmd += ["-p", f"{k}:={v}"]
        if self.params_file:  # after the -p above: the file's values win
            cmd += ["--params-file", str(self.params_file)]
        if self.namespace:
            cmd += ["-r", f"__ns:=/{self.namespace}"]
        for old, new in namespace_remaps(self.namespace):
            cmd += ["-r", f"{old}:={new}"]
        out = subprocess.DEVNULL if self.quiet else None
        if self.log_dir is not None:  # appended to: a respawned node keeps the earlier log
            prefix = f"{self.namespace.replace('/', '_')}_" if self.namespace else ""
            out = open(Path(self.log_dir) / f"{prefix}{node}.log", "a")  # lives with the process
        env = os.environ | {SUPERVISED_ENV: str(os.getpid())} | node_environment(
            node, self.realtime_priority, self.context_nice)
        return subprocess.Popen(cmd, stdout=out,
                                stderr=subprocess.STDOUT if out is not None else None,
                                start_new_session=True, env=env)

    def alive(self) -> bool:
        return all(p.poll() is None for p in self.procs)

    def respawn(self, log=print) -> None:
        """Start again each node that has died, once its back-off has passed."""
        now = time.monotonic()
        for i, (name, proc) in enumerate(zip(self.names, self.procs, strict=True)):
            if proc.poll() is None:
                continue
            if self.due[i] is None:  # a new death
                if now - self.started[i] > STABLE_AFTER_S:
                    self.backoff[i] = RESPAWN_BACKOFF_S[0]
                self.deaths.append((name, proc.returncode))
                self.due[i] = now + self.backoff[i]
                log(f"lexpol up: {name} died (exit code {proc.returncode}); respawning in "
                    f"{self.backoff[i]:.0f} s")
                self.backoff[i] = min(2 * self.backoff[i], RESPAWN_BACKOFF_S[1])
            elif now >= self.due[i]:
                self.procs[i], self.started[i], self.due[i] = self._start(name), now, None
                log(f"lexpol up: {name} respawned (pid {self.procs[i].pid})")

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
    from lexpol_nodes.topic_tools import refuse_if_taken

    if args.params and not Path(args.params).is_file():
        raise SystemExit(f"lexpol up: no parameters file {args.params}")
    refuse_if_taken("up", args.namespace)
    record = {"output_dir": args.record, "split": args.split} if args.record else None
    graph = Graph(args.bundle, args.task, record=record, namespace=args.namespace,
                  params_file=args.params, realtime_priority=args.realtime_priority,
                  context_nice=args.context_nice)
    where = f" in /{graph.namespace}" if graph.namespace else ""
    print(f"lexpol up: {len(graph.procs)} nodes{where} (Ctrl-C stops all); bundle {args.bundle}",
          flush=True)
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    while not stop.is_set():
        graph.respawn(lambda line: print(line, flush=True))
        stop.wait(0.2)
    codes = graph.stop()
    print(f"lexpol up: stopped (exit codes {codes})", flush=True)
    return 0

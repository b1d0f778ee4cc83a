"""`lexpol up` as a supervisor: a killed node is respawned and the graph recovers; killing the
supervisor takes its nodes down. Real processes, real DDS, SIGKILL."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import ROOT
from graph_helpers import Probe, publish_from_another_process  # the isolated DDS domain
from lexpol_nodes.qos import TOPIC_ACTION


def _children(pid: int) -> dict[str, int]:
    """The supervisor's node processes: module name -> pid."""
    out = subprocess.run(["ps", "-o", "pid=,args=", "--ppid", str(pid)], capture_output=True,
                         text=True).stdout
    found = {}
    for line in out.splitlines():
        child, _, args = line.strip().partition(" ")
        for part in args.split():
            if part.startswith("lexpol_nodes."):
                found[part.removeprefix("lexpol_nodes.")] = int(child)
    return found


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return subprocess.run(["ps", "-o", "stat=", "-p", str(pid)], capture_output=True,
                          text=True).stdout.strip()[:1] not in ("Z", "")


@pytest.fixture()
def supervisor(tmp_path, request):
    """`lexpol up`, with the simulator parameters given by indirect parametrization."""
    log = open(tmp_path / "up.log", "w")
    cmd = [sys.executable, "-m", "lexpol.cli", "up", "--task", "reach-v3"]
    sim = getattr(request, "param", None)
    if sim:
        params = tmp_path / "params.yaml"
        params.write_text("simulator:\n  ros__parameters:\n" + "".join(
            f"    {k}: {v}\n" for k, v in sim.items()))
        cmd += ["--params", str(params)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    probe = Probe()
    yield proc, probe, tmp_path / "up.log"
    probe.close()
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        proc.wait(30)


# At 50 Hz, not lockstep's full speed: at that speed a probe on a loaded machine falls more
# than the publishers' queues behind and loses messages (the answer this test waits for). Opt-in
# (slow) for the suite's time budget.
@pytest.mark.slow
@pytest.mark.parametrize("supervisor", [{"mode": "fixed_rate", "rate_hz": 50.0,
                                         "action_timeout_s": 0.5}], indirect=True)
def test_a_killed_gate_is_respawned_and_the_held_episode_goes_on(supervisor):
    proc, probe, log = supervisor
    probe.spin_until(lambda: probe.node.count_publishers(TOPIC_ACTION) > 0
                     and probe.node.count_subscribers("/task_description") > 0, 90, "the graph")
    publish_from_another_process("Pull the drawer open.")
    probe.spin_until(lambda: any(a.context_revision == 1 and not a.hold for a in probe.actions),
                     30, "gated actions")
    gate = _children(proc.pid)["gating_policy_node"]
    n_obs = len(probe.observations)
    os.kill(gate, signal.SIGKILL)

    def held_key():
        """The first observation the simulator sent twice after the kill: it is holding there
        (the probe may still be working through a backlog, so its last message is no guide)."""
        seen = set()
        for _, o in probe.observations[n_obs:]:
            key = (o.episode_id, o.step)
            if key in seen:
                return key
            seen.add(key)
        return None

    # the arm holds: the observation is sent again (after action_timeout_s, 1 s)
    probe.spin_until(lambda: held_key() is not None, 30, "the held observation sent again")
    held = held_key()
    # the new gate (the old one is dead) gets the latched context and answers the held
    # observation (an answer from the old gate would have stepped the arm, not held it) ...
    probe.spin_until(lambda: any(not a.hold and a.context_revision == 1
                                 and (a.episode_id, a.step) == held for a in probe.actions), 60,
                     "the new gate's answer to the held observation")
    # ... and the same episode goes on from there
    probe.spin_until(lambda: any(o.episode_id == held[0] and o.step > held[1] + 5
                                 for _, o in probe.observations), 30, "steps again")
    assert "gating_policy_node died (exit code -9); respawning in 1 s" in log.read_text()
    assert "gating_policy_node respawned" in log.read_text()
    assert _children(proc.pid)["gating_policy_node"] != gate
    assert proc.poll() is None


@pytest.mark.slow
@pytest.mark.parametrize("supervisor", [{"mode": "fixed_rate", "rate_hz": 50.0}],
                         indirect=True)
@pytest.mark.parametrize("victim", ["context_node", "simulator_node"])
def test_a_killed_context_or_simulator_is_respawned_and_the_graph_serves_on(supervisor, victim):
    """SIGKILL the context node or the simulator mid-episode: `lexpol up` respawns it, and the
    next task string is resolved and driven to its scene."""
    proc, probe, log = supervisor
    probe.spin_until(lambda: len(_children(proc.pid)) == 3 and probe.node.count_publishers(
        TOPIC_ACTION) > 0 and probe.node.count_subscribers("/task_description") > 0, 90,
        "the graph")
    publish_from_another_process("Pull the drawer open.")
    probe.spin_until(lambda: any(o.task == "drawer-open-v3" and o.step > 5
                                 for _, o in probe.observations), 60, "the drawer episode")
    killed = _children(proc.pid)[victim]
    # the victim's new endpoint: the context node reads task strings, the simulator writes
    # observations (the killed one's endpoint stays discovered a while, so a count would pass)
    kind, topic = {"context_node": ("readers", "/task_description"),
                   "simulator_node": ("writers", "/observation")}[victim]
    before = probe.endpoints(kind, topic)
    os.kill(killed, signal.SIGKILL)
    probe.spin_until(lambda: f"{victim} respawned" in log.read_text(), 30, "the respawn")
    probe.spin_until(lambda: _children(proc.pid).get(victim, killed) != killed
                     and probe.endpoints(kind, topic) - before, 90, f"the new {victim}")
    n = len(probe.observations)
    publish_from_another_process("Shut the window.")
    probe.spin_until(lambda: any(o.task == "window-close-v3" and o.step > 5
                                 for _, o in probe.observations[n:]), 60,
                     "the window episode after the respawn")
    assert any(not a.hold and _dominant_expert(a) == "window-close-v3"
               for a in probe.actions[-20:])
    assert f"{victim} died (exit code -9)" in log.read_text() and proc.poll() is None


def _dominant_expert(action) -> str:
    """The expert with the largest gate weight in a GatedAction."""
    return action.expert_names[max(range(len(action.gate_weights)),
                                   key=lambda i: action.gate_weights[i])]


def test_killing_lexpol_up_takes_its_nodes_down(supervisor):
    proc, probe, _ = supervisor
    probe.spin_until(lambda: len(_children(proc.pid)) == 3 and probe.node.count_publishers(
        TOPIC_ACTION) > 0, 90, "the graph")
    nodes = _children(proc.pid)
    assert set(nodes) == {"context_node", "gating_policy_node", "simulator_node"}
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(10)
    end = time.monotonic() + 20
    while any(_alive(pid) for pid in nodes.values()) and time.monotonic() < end:
        time.sleep(0.2)
    assert not [name for name, pid in nodes.items() if _alive(pid)]


def test_two_graphs_in_their_namespaces_serve_two_tasks_at_once(tmp_path):
    """`lexpol up --namespace`: every topic of a graph resolves under its namespace, so two
    graphs on one domain run two tasks without crosstalk; a third in a taken namespace refuses."""
    from lexpol_nodes.graph import Graph

    graphs = {ns: Graph("mt10-scripted-gate", "reach-v3", log_dir=tmp_path, namespace=ns)
              for ns in ("arm1", "arm2")}
    probes = {ns: Probe(ns) for ns in graphs}
    try:
        for ns, probe in probes.items():
            probe.spin_until(lambda p=probe: p.node.count_publishers(TOPIC_ACTION) > 0
                             and p.node.count_subscribers("task_description") > 0, 90,
                             f"the graph in /{ns}")
        publish_from_another_process("Pull the drawer open.", "arm1")
        publish_from_another_process("Shut the window.", "arm2")
        for ns, task in (("arm1", "drawer-open-v3"), ("arm2", "window-close-v3")):
            probe = probes[ns]
            probe.spin_until(lambda p=probe, t=task: any(o.task == t and o.step > 5
                                                         for _, o in p.observations), 60,
                             f"{task} in /{ns}")
            contexts = [c.resolved_task for _, c in probe.contexts]
            assert contexts == [task], (ns, contexts)  # its own instruction only
        assert {o.task for _, o in probes["arm1"].observations} <= {"reach-v3", "drawer-open-v3"}
        assert {o.task for _, o in probes["arm2"].observations} <= {"reach-v3", "window-close-v3"}
        out = subprocess.run([sys.executable, "-m", "lexpol.cli", "up", "--namespace", "arm1"],
                             cwd=ROOT, capture_output=True, text=True, timeout=60)
        assert out.returncode != 0
        assert "another lexpol graph is running in namespace 'arm1'" in out.stderr
        assert "/arm1/observation" in out.stderr
        assert all(g.alive() for g in graphs.values())
    finally:
        for p in probes.values():
            p.close()
        for g in graphs.values():
            g.stop()


def test_your_own_policy_function_drives_the_arm(tmp_path):
    """The external policy node serves a user's `module:function` under the lockstep contract:
    the episode is solved, and a bad answer (wrong size) is logged and held, not fatal."""
    (tmp_path / "my_policy.py").write_text(
        "import numpy as np\n"
        "from lexpol_nodes.external_policy_node import scripted_controller\n"
        "failed = set()\n"
        "def act(task, state):\n"
        "    key = round(float(state[0]), 5)\n"
        "    if len(failed) < 1 and key not in failed:\n"
        "        failed.add(key)\n"
        "        return np.zeros(3)  # one bad answer\n"
        "    return scripted_controller(task, state)\n")
    env = os.environ | {"PYTHONPATH": f"{tmp_path}:{os.environ.get('PYTHONPATH', '')}"}
    logs = {name: open(tmp_path / f"{name}.log", "w") for name in ("sim", "policy")}
    procs = [
        subprocess.Popen([sys.executable, "-m", "lexpol_nodes.simulator_node", "--ros-args", "-p",
                          "task:=drawer-open-v3", "-p", "action_timeout_s:=0.3"],
                         stdout=logs["sim"], stderr=subprocess.STDOUT, env=env),
        subprocess.Popen([sys.executable, "-m", "lexpol_nodes.external_policy_node", "--ros-args",
                          "-p", "policy:=my_policy:act"], stdout=logs["policy"],
                         stderr=subprocess.STDOUT, env=env),
    ]
    probe = Probe()
    try:
        probe.spin_until(lambda: any(s.success for s in probe.episodes), 90, "a solved episode")
        solved = next(s for s in probe.episodes if s.success)
        assert solved.task == "drawer-open-v3" and solved.end_reason == "done"
        text = (tmp_path / "policy.log").read_text()
        assert "policy failed on" in text and "expected 4 finite numbers" in text
        assert all(p.poll() is None for p in procs)
    finally:
        probe.close()
        for p in procs:
            p.send_signal(signal.SIGINT)
            p.wait(30)


def _may_use_sched_fifo(priority: int) -> bool:
    from lexpol_nodes.runtime import check_realtime_priority

    try:
        check_realtime_priority(priority)
    except SystemExit:
        return False
    return True


@pytest.mark.skipif(not _may_use_sched_fifo(7), reason="this user may not take SCHED_FIFO 7")
def test_the_loop_nodes_run_on_sched_fifo_with_a_realtime_priority():
    """`lexpol up --realtime-priority 7`: the simulator and the gate, every thread (DDS's too),
    on SCHED_FIFO 7; the context node on the normal scheduler; the loop still steps."""
    from lexpol_nodes.graph import REALTIME_NODES, Graph, default_bundle

    probe = Probe()
    graph = Graph(default_bundle(), quiet=True, realtime_priority=7)
    try:
        probe.spin_until(lambda: probe.observations and probe.node.count_publishers(
            TOPIC_ACTION) > 0, 90, "the graph")
        time.sleep(1.0)  # the nodes' DDS threads are up
        for name, proc in zip(graph.names, graph.procs, strict=True):
            threads = os.listdir(f"/proc/{proc.pid}/task")
            policies = {os.sched_getscheduler(int(t)) for t in threads}
            if name in REALTIME_NODES:
                assert policies == {os.SCHED_FIFO}, name
                assert {os.sched_getparam(int(t)).sched_priority for t in threads} == {7}
            else:
                assert os.SCHED_FIFO not in policies, name
        assert len(threads) > 1  # rclpy and DDS run threads of their own
        publish_from_another_process("Open a drawer.")
        probe.spin_until(lambda: any(e.success for e in probe.episodes), 60, "a solved episode")
    finally:
        probe.close()
        graph.stop()


def test_a_realtime_priority_out_of_range_or_refused_is_named():
    from lexpol_nodes.runtime import check_realtime_priority

    with pytest.raises(SystemExit, match="outside SCHED_FIFO's 1-99"):
        check_realtime_priority(100)
    out = subprocess.run([sys.executable, "-m", "lexpol_nodes.simulator_node"],
                         env=os.environ | {"LEXPOL_REALTIME_PRIORITY": "high"},
                         capture_output=True, text=True, timeout=60)
    assert out.returncode != 0
    assert "LEXPOL_REALTIME_PRIORITY must be an integer, not 'high'" in out.stdout + out.stderr


def test_a_context_nice_out_of_range_is_named_before_any_node_starts():
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "up", "--context-nice", "20"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode != 0
    assert "context nice 20 is outside 0-19" in out.stdout + out.stderr


def test_a_policy_that_cannot_be_loaded_is_refused_by_name():
    out = subprocess.run([sys.executable, "-m", "lexpol_nodes.external_policy_node", "--ros-args",
                          "-p", "policy:=no_such_module:act"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode != 0
    assert "policy 'no_such_module:act' cannot be loaded" in out.stdout + out.stderr


def test_lexpol_up_takes_a_ros_parameters_file(tmp_path):
    params = tmp_path / "params.yaml"
    params.write_text("simulator:\n  ros__parameters:\n    episode_steps: 20\n"
                      "    terminate_on_success: false\n    task: window-close-v3\n")
    log = open(tmp_path / "up.log", "w")
    proc = subprocess.Popen([sys.executable, "-m", "lexpol.cli", "up", "--params", str(params)],
                            cwd=ROOT, stdout=log, stderr=subprocess.STDOUT)
    probe = Probe()
    try:
        probe.spin_until(lambda: probe.node.count_publishers(TOPIC_ACTION) > 0
                         and probe.node.count_subscribers("task_description") > 0
                         and probe.observations, 90, "the graph")
        # the file's initial scene wins over lexpol up's default (reach-v3)
        assert probe.observations[0][1].task == "window-close-v3"
        publish_from_another_process("Reach a goal position.")
        probe.spin_until(lambda: any(s.end_reason == "done" for s in probe.episodes), 90,
                         "an episode run to its end")
        done = [s for s in probe.episodes if s.end_reason == "done"]
        assert {s.steps for s in done} == {20}
    finally:
        probe.close()
        proc.send_signal(signal.SIGINT)
        proc.wait(30)
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "up", "--params", "nope.yaml"],
                         cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert out.returncode != 0 and "no parameters file nope.yaml" in out.stderr


def test_lexpol_up_keeps_discovery_on_localhost_by_default():
    """Started from an environment that says nothing about discovery, every node of `lexpol up`
    runs with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST."""
    env = {k: v for k, v in os.environ.items() if k != "ROS_AUTOMATIC_DISCOVERY_RANGE"}
    up = subprocess.Popen([sys.executable, "-m", "lexpol.cli", "up", "--namespace", "discovery"],
                          cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL)
    try:
        end = time.monotonic() + 60
        while len(_children(up.pid)) < 3:
            assert time.monotonic() < end and up.poll() is None, "lexpol up did not start"
            time.sleep(0.2)
        for name, pid in _children(up.pid).items():
            environ = open(f"/proc/{pid}/environ", "rb").read().split(b"\0")
            assert b"ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST" in environ, name
    finally:
        up.send_signal(signal.SIGINT)
        up.wait(timeout=30)


def test_the_launch_file_starts_what_lexpol_up_starts():
    """No `ros2 launch` here (launch is not on PyPI), so the launch file is read: its arguments
    are `lexpol up`'s options with the same defaults, and its only nodes are the ones
    `node_parameters` gives, the function `lexpol up`'s Graph starts from, with the same
    namespace remaps and respawn."""
    import ast

    from lexpol_nodes.graph import Graph, default_bundle, namespace_remaps, node_parameters

    from lexpol.cli import build_parser

    tree = ast.parse((ROOT / "ros_ws/src/lexpol_nodes/launch/lexpol.launch.py").read_text())
    table = next(n.value for n in tree.body if isinstance(n, ast.Assign)
                 and getattr(n.targets[0], "id", "") == "ARGUMENTS")
    launch_defaults = {k.value: v.elts[0] for k, v in zip(table.keys, table.values, strict=True)}
    sub = next(a for a in build_parser()._actions if a.dest == "command" or a.choices)
    up = sub.choices["up"]
    up_options = {a.dest: a.default for a in up._actions if a.dest not in ("help", "func")}
    renamed = {"params_file": "params"}
    assert {renamed.get(k, k) for k in launch_defaults} == set(up_options)
    for name, default in launch_defaults.items():
        expected = up_options[renamed.get(name, name)]
        if isinstance(default, ast.Constant):
            assert default.value == (str(expected) if expected else ""), name  # launch: strings
        else:
            assert ast.unparse(default) == "default_bundle()" and expected == default_bundle()
    nodes = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
             and getattr(n.func, "id", "") == "Node"]
    loop = next(n for n in ast.walk(tree) if isinstance(n, ast.For))
    assert len(nodes) == 1 and nodes[0] in list(ast.walk(loop))
    assert "node_parameters(" in ast.unparse(loop.iter)
    keywords = {k.arg: ast.unparse(k.value) for k in nodes[0].keywords}
    assert keywords["remappings"] == "namespace_remaps(arg['namespace'])"
    assert keywords["respawn"] == "True"
    assert keywords["additional_env"].startswith("node_environment(module, ")
    # and Graph starts exactly those nodes with those parameters and remaps
    record = {"output_dir": "bags", "split": "episode"}
    assert list(node_parameters("b", "reach-v3", record=record)) == [
        "recorder_node", "context_node", "gating_policy_node", "simulator_node"]
    assert namespace_remaps("arm1") == [("/clock", "/arm1/clock")] and namespace_remaps("") == []
    assert Graph.__init__.__code__.co_names.count("node_parameters") == 1


def test_the_context_node_follows_the_bundle(tmp_path, mt10):
    """The context node resolves to the bundle's tasks and encodes with the bundle's encoder."""
    import torch
    from lexpol_nodes.graph import node_parameters

    from lexpol.bundle import GatedPolicy, save_bundle
    from lexpol.catalogue import load_catalogue
    from lexpol.experts import ScriptedExperts
    from lexpol.models import GatingNetwork

    def bundle(name, encoder, dim, tasks):
        gate = GatingNetwork(dim, len(tasks))
        gate.fit_normalizer(torch.randn(4, dim))
        policy = GatedPolicy(ScriptedExperts(tasks), gate, encoder, tasks)
        return str(save_bundle(policy, tmp_path / name))

    mt50 = load_catalogue().benchmark("MT50")
    assert node_parameters(bundle("a", "all-MiniLM-L6-v2", 384, mt10))["context_node"] == {
        "use_sim_time": True}
    words = node_parameters(bundle("b", "all-MiniLM-L6-v2+words", 768, mt50))["context_node"]
    assert words == {"use_sim_time": True, "tasks": "MT50", "encoder": "all-MiniLM-L6-v2+words"}
    goal = node_parameters(bundle("c", "all-MiniLM-L6-v2+goal+words", 768, mt50))["context_node"]
    assert goal["encoder"] == "all-MiniLM-L6-v2+goal+words"
    # a bundle that cannot be read is left to the gating node to refuse
    assert node_parameters(str(tmp_path / "missing"))["context_node"] == {"use_sim_time": True}

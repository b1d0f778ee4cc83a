"""The live ROS 2 graph: real nodes in their own processes over real DDS, real MuJoCo.

Each test module run uses its own ROS_DOMAIN_ID and localhost-only discovery.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import COMMITTED_BUNDLE, ROOT

# `make test` sources the ROS env; without it these imports fail (the tests must not skip)
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from graph_helpers import Probe, publish_from_another_process  # noqa: E402
from lexpol_msgs.msg import (  # noqa: E402
    Observation,
)
from lexpol_msgs.srv import LoadBundle  # noqa: E402
from lexpol_nodes.graph import Graph  # noqa: E402
from lexpol_nodes.qos import (  # noqa: E402
    TOPIC_ACTION,
    loop_figures,
)
from lexpol_nodes.runtime import autogroups_on  # noqa: E402

REPORT = json.loads((COMMITTED_BUNDLE / "report.json").read_text())
TASKS = REPORT["matrix"]["tasks"]
SOLVES = np.array(REPORT["matrix"]["solves"])


@pytest.fixture()
def graph_factory(tmp_path):
    graphs, probes = [], []

    def make(sim_params: dict | None = None, task: str = "reach-v3"):
        g = Graph(str(COMMITTED_BUNDLE), task, sim_params, log_dir=tmp_path)
        graphs.append(g)
        p = Probe()
        probes.append(p)
        p.spin_until(lambda: p.node.count_publishers(TOPIC_ACTION) > 0
                     and p.node.count_subscribers("/task_description") > 0, 90, "the graph")
        return g, p

    yield make
    for p in probes:
        p.close()
    for g in graphs:
        g.stop()


def log_of(tmp_path, node: str) -> str:
    return (tmp_path / f"{node}.log").read_text()


def test_graph_solves_a_published_task(graph_factory):
    graph, probe = graph_factory()
    # once ready the context node runs niced, every thread of it (its encoding takes the time the
    # loop leaves); the loop does not
    own = os.getpriority(os.PRIO_PROCESS, 0)

    def nice_of_threads(pid: int) -> set[int]:
        return {os.getpriority(os.PRIO_PROCESS, int(t)) for t in os.listdir(f"/proc/{pid}/task")}

    procs = dict(zip(graph.names, graph.procs, strict=True))
    context = procs.pop("context_node").pid
    probe.spin_until(lambda: nice_of_threads(context) == {min(own + 10, 19)}, 30,
                     "the context node niced")
    if autogroups_on():
        # its session's share too (see lexpol_nodes.runtime.nice_when_ready)
        assert Path(f"/proc/{context}/autogroup").read_text().split()[-1] == "10"
    assert {n: nice_of_threads(p.pid) for n, p in procs.items()} == {n: {own} for n in procs}
    publish_from_another_process("Open a drawer.")
    probe.spin_until(lambda: probe.contexts, 30, "the task context")
    ctx = probe.contexts[-1][1]
    assert ctx.resolved_task == "drawer-open-v3" and len(ctx.embedding) == 384
    probe.spin_until(lambda: any(e.context_revision == ctx.revision for e in probe.episodes),
                     60, "the episode for the context")
    episode = next(e for e in probe.episodes if e.context_revision == ctx.revision)
    assert episode.task == "drawer-open-v3" and episode.success
    time.sleep(0.5)
    answered = {(a.episode_id, a.step) for a in probe.actions}
    observed = {(o.episode_id, o.step) for _, o in probe.observations
                if o.episode_id == episode.episode_id}
    assert len(observed) == episode.steps + 1  # steps 0..N, none missed by the probe
    assert set(observed) <= answered  # an action answered every observation
    weights = np.mean([a.gate_weights for a in probe.actions
                       if a.episode_id == episode.episode_id and not a.hold], axis=0)
    dominant = probe.actions[-1].expert_names[int(weights.argmax())]
    assert SOLVES[TASKS.index("drawer-open-v3"), TASKS.index(dominant)], dominant
    # the simulator reports its loop on /diagnostics once a second
    def loop_reports():
        return [pair for d in probe.diagnostics for pair in loop_figures(d)]

    probe.spin_until(lambda: any(f["actions"] > 10 for _, f in loop_reports()), 5,
                     "a /diagnostics report of the stepping loop")
    status, figures = next((s, f) for s, f in loop_reports() if f["actions"] > 10)
    assert status.hardware_id == "drawer-open-v3" and figures["steps_per_s"] > 10
    assert 0 < figures["round_trip_p50_ms"] <= figures["round_trip_p99_ms"] \
        <= figures["round_trip_max_ms"]
    assert status.level == (DiagnosticStatus.WARN if figures["holds"] else DiagnosticStatus.OK)
    assert graph.alive()


def test_gate_switches_mid_episode_within_steps_of_a_new_context(graph_factory):
    # fixed-rate, scene pinned: reach is routed to one expert, peg-insert-side only to its own
    graph, probe = graph_factory({"follow_context": False, "mode": "fixed_rate",
                                  "rate_hz": 50.0, "terminate_on_success": False})
    publish_from_another_process("Reach a goal position.")
    probe.spin_until(lambda: any(a.context_revision == 1 for a in probe.actions), 30,
                     "actions under the first context")
    # published from the probe early in an episode, so that the switch cannot coincide with an
    # episode boundary (150 steps, 3 s at 50 Hz) even when delivery lags by a second
    from lexpol_nodes.qos import STREAM, TOPIC_TASK
    from std_msgs.msg import String

    task_pub = probe.node.create_publisher(String, TOPIC_TASK, STREAM)
    probe.spin_until(lambda: task_pub.get_subscription_count() > 0, 30, "the context node")
    probe.spin_until(lambda: probe.observations and 5 <= probe.observations[-1][1].step <= 20,
                     30, "an early step of an episode")
    task_pub.publish(String(data="Insert a peg sideways."))
    probe.spin_until(lambda: any(c.revision == 2 for _, c in probe.contexts), 30, "context 2")
    t_ctx = next(t for t, c in probe.contexts if c.revision == 2)
    probe.spin_until(lambda: any(a.context_revision == 2 for a in probe.actions), 10,
                     "actions under the second context")
    time.sleep(0.3)
    revs = [a.context_revision for a in probe.actions if not a.hold]
    first = revs.index(2)
    assert all(r == 2 for r in revs[first:])  # once switched, it stays switched
    acts = [a for a in probe.actions if not a.hold]
    before, after = acts[first - 1], acts[first]
    names = list(after.expert_names)
    assert names[int(np.argmax(before.gate_weights))] != names[int(np.argmax(after.gate_weights))]
    assert names[int(np.argmax(after.gate_weights))] == "peg-insert-side-v3"
    # The node gates each observation with the latest context it holds, so the switch comes
    # mid-episode, as soon as the context reaches it. Observations are 20 ms apart; the policy
    # node's own delivery can trail the probe's under load (one CI run: 2 observations), so
    # allow 10 (200 ms), far below an episode (150 steps), the alternative this rules out.
    first_after = [(o.episode_id, o.step) for t, o in probe.observations if t > t_ctx]
    assert after.episode_id == before.episode_id and after.step > 0  # mid-episode
    lag = next(i for i, key in enumerate(first_after) if key >= (after.episode_id, after.step))
    print(f"switched {lag} observation(s) after the probe saw the context")
    assert lag <= 10
    assert graph.alive()


def test_bad_inputs_are_logged_and_the_graph_keeps_running(graph_factory, tmp_path):
    graph, probe = graph_factory()
    publish_from_another_process("Reach a goal position.")
    probe.spin_until(lambda: probe.contexts, 30, "the first context")
    from lexpol_nodes.topic_tools import publish_task

    for bad in ["", "   \t ", "x" * 100_000]:
        assert publish_task(bad)
    assert publish_task(b"\xff\xfeopen the drawer")  # not UTF-8
    time.sleep(1.0)
    log = log_of(tmp_path, "context_node")
    assert log.count("rejected task description") == 4
    assert "empty or whitespace" in log and "100000 characters" in log
    assert "not valid UTF-8" in log
    # a NaN observation: the gate holds and says why
    nan = Observation(task="reach-v3", episode_id=999_999, step=7, state=[float("nan")] * 39)
    probe.obs_pub.publish(nan)
    probe.spin_until(lambda: any(a.episode_id == 999_999 for a in probe.actions), 10,
                     "the answer to the NaN observation")
    answer = next(a for a in probe.actions if a.episode_id == 999_999)
    assert answer.hold and list(answer.action) == [0.0] * 4
    # a wrong bundle is refused by name and the old one keeps serving
    bad = tmp_path / "bad-bundle"
    shutil.copytree(COMMITTED_BUNDLE, bad)
    manifest = json.loads((bad / "manifest.json").read_text())
    manifest["obs_dim"] = 12
    (bad / "manifest.json").write_text(json.dumps(manifest))
    client = probe.node.create_client(LoadBundle, "/gating_policy/load_bundle")
    assert client.wait_for_service(timeout_sec=10)
    future = client.call_async(LoadBundle.Request(path=str(bad)))
    probe.spin_until(future.done, 20, "the load_bundle response")
    assert not future.result().ok and "observation size 12" in future.result().message
    # still alive and still answering with the good bundle and the last good context
    publish_from_another_process("Open a drawer.")
    n_before = len(probe.episodes)
    probe.spin_until(lambda: len(probe.episodes) > n_before and probe.episodes[-1].success,
                     60, "another successful episode")
    assert probe.contexts[-1][1].revision == 2  # the four bad strings never became contexts
    assert graph.alive()


def test_gating_node_refuses_a_bundle_that_does_not_fit(tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(COMMITTED_BUNDLE, bad)
    (bad / "weights.safetensors").unlink()
    out = subprocess.run([sys.executable, "-m", "lexpol_nodes.gating_policy_node", "--ros-args",
                          "-p", f"bundle:={bad}"], capture_output=True, text=True, timeout=60)
    assert out.returncode != 0
    assert "missing weights.safetensors" in out.stdout + out.stderr


@pytest.mark.parametrize("param", ["rate_hz:=0.0", "action_timeout_s:=-1.0"])
def test_simulator_refuses_a_rate_or_timeout_out_of_its_range(param):
    out = subprocess.run([sys.executable, "-m", "lexpol_nodes.simulator_node", "--ros-args",
                          "-p", "mode:=fixed_rate", "-p", param], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode != 0
    assert f"{param.split(':=')[0]} must be within [0.001, " in out.stdout + out.stderr
    assert "ZeroDivisionError" not in out.stderr


@pytest.mark.parametrize("bundle, text, task", [
    # the two MT10 network bundles take the code path of mt50-distilled: opt-in (-m slow)
    pytest.param("mt10-lexpol-sac", "Reach the goal position.", "reach-v3",
                 marks=pytest.mark.slow),
    pytest.param("mt10-distilled", "Reach the goal position.", "reach-v3",
                 marks=pytest.mark.slow),
    ("mt50-distilled", "Unplug the peg sideways.", "peg-unplug-side-v3"),  # not in MT10
    ("mt50-scripted-gate", "the door is locked, so unlock it", "door-unlock-v3"),  # +goal+words
    ("mt50-residual-weakest", "take the nut off the peg", "disassemble-v3"),  # base + correction
    ("mt50-scripted-gate-minilm-mpnet", "Don't push the mug toward the coffee machine; pull it "
     "back out and away from it.", "coffee-pull-v3"),  # a joint encoder's context
])
def test_a_committed_bundle_serves_by_name(tmp_path, bundle, text, task):
    """A committed bundle (network experts SAC-trained or distilled by DAgger, the MT50 gate
    over scripted controllers on one encoder or two, or a residual correction of that gate),
    named, drives the arm:
    texts resolve to the bundle's own tasks, the context comes from the bundle's encoder, and
    every served action is the bundle's own action for that observation and context; the
    context node logs how it read a text its encoder rewrites, and the encoders that give its
    task classifier second opinions (all-mpnet-base-v2 for MT50)."""
    from lexpol.bundle import load_bundle
    from lexpol.encoder import TextEncoder
    from lexpol.serving import classifier_encoders, context_settings

    graph = Graph(bundle, "reach-v3", log_dir=tmp_path)
    probe = Probe()
    try:
        probe.spin_until(lambda: probe.node.count_publishers(TOPIC_ACTION) > 0
                         and probe.node.count_subscribers("/task_description") > 0, 90,
                         "the graph")
        publish_from_another_process(text)
        probe.spin_until(lambda: probe.contexts, 30, "the task context")
        ctx = probe.contexts[-1][1]
        assert ctx.resolved_task == task
        for encoder_id in classifier_encoders(context_settings(bundle)[1]):
            assert f"second opinion from {encoder_id}" in log_of(tmp_path, "context_node")
        read_as = TextEncoder(ctx.encoder_id).read_as(text)
        if read_as != text:  # the context node's log says how it read the text
            assert f"{text!r} read as {read_as!r} -> {task}" in log_of(tmp_path, "context_node")
        probe.spin_until(lambda: sum(a.context_revision == ctx.revision and not a.hold
                                     for a in probe.actions) >= 20, 60, "20 served actions")
        policy = load_bundle(bundle)
        assert ctx.encoder_id == policy.encoder_id
        states = {(o.episode_id, o.step): np.array(o.state) for _, o in probe.observations}
        served = [a for a in probe.actions if a.context_revision == ctx.revision and not a.hold
                  and (a.episode_id, a.step) in states]
        assert len(served) >= 20
        assert len(served[0].gate_weights) == policy.experts.k
        for a in served:
            expected = policy.act(states[(a.episode_id, a.step)], np.array(ctx.embedding))
            np.testing.assert_allclose(a.action, expected.action[0], atol=1e-4)
        assert graph.alive()
    finally:
        probe.close()
        graph.stop()


def test_an_episode_cut_short_is_summarised_with_its_reason(graph_factory):
    """A new context and a reset each end the running episode early; each such episode gets its
    EpisodeSummary (the instruction it started with, the steps it ran, the reason)."""
    from lexpol_msgs.msg import EpisodeSummary
    from lexpol_msgs.srv import ResetEpisode

    # 10,000 steps (200 s at 50 Hz): the new context must end the episode, not its length, also
    # on a loaded machine (1,000 did not: one run's switch took longer than its 20 s)
    graph, probe = graph_factory({"mode": "fixed_rate", "rate_hz": 50.0, "episode_steps": 10_000,
                                  "terminate_on_success": False}, task="window-close-v3")
    publish_from_another_process("Reach a goal position.")
    probe.spin_until(lambda: any(o.task == "reach-v3" for _, o in probe.observations), 30,
                     "the reach episode")
    first_episode = next(o.episode_id for _, o in probe.observations if o.task == "reach-v3")
    probe.spin_until(lambda: any(o.episode_id == first_episode and o.step >= 10
                                 for _, o in probe.observations), 20, "10 steps")
    publish_from_another_process("Open a drawer.")
    probe.spin_until(lambda: any(s.episode_id == first_episode for s in probe.episodes), 30,
                     "the first episode's summary")
    cut = next(s for s in probe.episodes if s.episode_id == first_episode)
    assert cut.end_reason == EpisodeSummary.END_CONTEXT, (cut.end_reason, cut.steps)
    assert (cut.task, cut.instruction, cut.context_revision) == ("reach-v3",
                                                                  "Reach a goal position.", 1)
    assert 10 <= cut.steps < 10_000

    probe.spin_until(lambda: any(o.task == "drawer-open-v3" and o.step >= 5
                                 for _, o in probe.observations), 20, "the drawer episode")
    drawer_episode = next(o.episode_id for _, o in probe.observations
                          if o.task == "drawer-open-v3")
    client = probe.node.create_client(ResetEpisode, "/simulator/reset_episode")
    assert client.wait_for_service(timeout_sec=10)
    future = client.call_async(ResetEpisode.Request(task="", seed=-1))
    probe.spin_until(future.done, 20, "the reset response")
    assert future.result().ok
    probe.spin_until(lambda: any(s.episode_id == drawer_episode for s in probe.episodes), 20,
                     "the drawer episode's summary")
    reset = next(s for s in probe.episodes if s.episode_id == drawer_episode)
    assert reset.end_reason == EpisodeSummary.END_RESET
    assert (reset.task, reset.instruction, reset.context_revision) == ("drawer-open-v3",
                                                                        "Open a drawer.", 2)
    assert graph.alive()


def test_simulator_parameters_are_described_and_change_live(graph_factory):
    """Descriptors (description, range, read-only) are served; a live rate_hz changes the step
    rate, an out-of-range or read-only set is refused by name and changes nothing."""
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import DescribeParameters, SetParameters

    graph, probe = graph_factory({"mode": "fixed_rate", "rate_hz": 50.0,
                                  "terminate_on_success": False, "episode_steps": 10_000})
    publish_from_another_process("Reach a goal position.")  # actions flow: the arm steps
    probe.spin_until(lambda: any(not a.hold for a in probe.actions), 30, "gated actions")

    def call(srv, name, request):
        client = probe.node.create_client(srv, f"/simulator/{name}")
        assert client.wait_for_service(timeout_sec=10)
        future = client.call_async(request)
        probe.spin_until(future.done, 20, name)
        return future.result()

    described = call(DescribeParameters, "describe_parameters",
                     DescribeParameters.Request(names=["rate_hz", "seed", "mode"]))
    rate, seed, mode = described.descriptors
    assert "fixed_rate" in rate.description and "(live)" in rate.description
    assert rate.floating_point_range[0].from_value == pytest.approx(0.001)
    assert seed.read_only and not rate.read_only
    assert "lockstep" in mode.description and "fixed_rate" in mode.description

    def set_param(name, value):
        kind = ParameterType.PARAMETER_DOUBLE if isinstance(value, float) else \
            ParameterType.PARAMETER_INTEGER
        pv = ParameterValue(type=kind, double_value=value) if isinstance(value, float) else \
            ParameterValue(type=kind, integer_value=value)
        return call(SetParameters, "set_parameters",
                    SetParameters.Request(parameters=[Parameter(name=name, value=pv)])).results[0]

    def rate_now(seconds=1.5):
        probe.spin_until(lambda: probe.observations, 20, "observations")
        n0, t0 = len(probe.observations), time.monotonic()
        time.sleep(seconds)
        return (len(probe.observations) - n0) / (time.monotonic() - t0)

    before = rate_now()
    assert set_param("rate_hz", 10.0).successful
    time.sleep(0.3)
    after = rate_now(2.0)
    assert 6.0 < after < 14.0 and before > 30.0, (before, after)
    refused = set_param("rate_hz", 0.0)
    assert not refused.successful
    assert not set_param("seed", 5).successful
    time.sleep(0.3)
    assert 6.0 < rate_now(1.5) < 14.0  # the refused value changed nothing
    assert graph.alive()


def test_fixed_rate_never_steps_on_a_stale_action(graph_factory):
    """In fixed_rate the arm holds while no fresh action comes (no context yet: the gate answers
    hold), and steps once actions flow."""
    graph, probe = graph_factory({"mode": "fixed_rate", "rate_hz": 50.0,
                                  "action_timeout_s": 0.2})
    time.sleep(2.0)
    assert probe.observations and {o.step for _, o in probe.observations} == {0}
    publish_from_another_process("Reach a goal position.")
    probe.spin_until(lambda: any(o.step >= 10 for _, o in probe.observations), 30, "steps")
    assert graph.alive()


@pytest.mark.parametrize("clock_rate_hz", [0.0, 100.0])
def test_the_simulator_is_the_clock_and_stamps_are_sim_time(graph_factory, clock_rate_hz):
    """Sim time advances one control period (12.5 ms) per step; /clock carries it, once per step
    (clock_rate_hz 0) or at most 100 times per wall-clock second (the default), never going
    back; observations carry it, and the gate stamps each answer with the time of the
    observation it answers."""
    from rosgraph_msgs.msg import Clock

    graph, probe = graph_factory({"clock_rate_hz": clock_rate_hz})
    ticks: list[int] = []
    probe.node.create_subscription(
        Clock, "/clock", lambda m: ticks.append(m.clock.sec * 10**9 + m.clock.nanosec), 100)
    publish_from_another_process("Open a drawer.")
    probe.spin_until(lambda: len(ticks) > 30 and len(probe.actions) > 300, 60, "steps")
    t0, n0 = time.monotonic(), len(ticks)
    time.sleep(2.0)
    rate = (len(ticks) - n0) / (time.monotonic() - t0)

    def ns(t) -> int:
        return t.sec * 10**9 + t.nanosec

    assert sorted(ticks) == ticks  # sim time never goes back
    # /clock is keep-last 10: a probe that falls behind the loop misses ticks, never reorders them
    gaps = [b - a for a, b in zip(ticks, ticks[1:], strict=False) if b > a]
    assert gaps and all(g % 12_500_000 == 0 for g in gaps)
    if clock_rate_hz == 0:
        assert gaps.count(12_500_000) > len(gaps) / 2  # one tick per step
    else:
        assert rate <= 1.2 * clock_rate_hz
        assert max(gaps) > 12_500_000  # the loop steps faster than /clock is sent
    by_key = {(o.episode_id, o.step): ns(o.header.stamp) for _, o in probe.observations}
    steps = sorted(k for k in by_key if k[0] == max(by_key)[0])
    for a, b in zip(steps, steps[1:], strict=False):
        assert by_key[b] - by_key[a] == 12_500_000 * (b[1] - a[1])
    assert max(by_key.values()) - max(ticks) <= 12_500_000 * 200  # /clock keeps up with steps
    answered = [a for a in probe.actions if (a.episode_id, a.step) in by_key and not a.hold]
    assert answered
    for a in answered[-20:]:
        assert ns(a.observation_stamp) == by_key[(a.episode_id, a.step)]
        assert ns(a.header.stamp) == ns(a.observation_stamp)
    assert max(ticks) < 10**9 * 60 * 60  # sim time, not the host's epoch clock
    assert graph.alive()


def test_tf_frames_match_the_observation_and_the_camera_is_described(graph_factory):
    """/tf carries world -> hand, object, goal at each observation's stamp, read from it (ROS
    quaternion order, unit); /tf_static the camera and its optical frame; every image comes with
    a CameraInfo of its size in the optical frame."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import CameraInfo, Image
    from tf2_msgs.msg import TFMessage

    from lexpol.frames import object_quaternion

    graph, probe = graph_factory({"camera_enabled": True, "camera_rate_hz": 50.0,
                                  "tf_rate_hz": 0.0})  # /tf with every observation
    tf, static, infos, images = [], [], [], []
    node = probe.node
    node.create_subscription(TFMessage, "/tf", tf.append, 1000)
    node.create_subscription(TFMessage, "/tf_static", static.append, QoSProfile(
        depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
        reliability=ReliabilityPolicy.RELIABLE))
    node.create_subscription(CameraInfo, "/camera/camera_info", infos.append, 100)
    node.create_subscription(Image, "/camera/image", images.append, 100)
    publish_from_another_process("Push the puck to a goal.")
    probe.spin_until(lambda: sum(o.task == "push-v3" and o.step > 10
                                 for _, o in probe.observations) > 20 and infos and images
                     and static, 60, "push-v3 steps, camera info and static frames")

    def ns(t) -> int:
        return t.sec * 10**9 + t.nanosec

    by_stamp = {ns(t.transforms[0].header.stamp): {x.child_frame_id: x for x in t.transforms}
                for t in tf}
    checked = 0
    for _, o in probe.observations:
        if o.task != "push-v3" or o.step == 0 or o.done or ns(o.header.stamp) not in by_stamp:
            continue  # a reset shares its stamp with the episode's last step (time stands)
        frames = by_stamp[ns(o.header.stamp)]
        assert set(frames) == {"hand", "object", "goal"}  # push has one object
        assert all(f.header.frame_id == "world" for f in frames.values())
        s = np.asarray(o.state)
        for name, pos in (("hand", s[0:3]), ("object", s[4:7]), ("goal", s[36:39])):
            t = frames[name].transform.translation
            assert np.allclose([t.x, t.y, t.z], pos, atol=1e-6), name
        q = frames["object"].transform.rotation
        assert np.allclose([q.x, q.y, q.z, q.w], object_quaternion("push-v3", s[7:11]), atol=1e-6)
        assert abs(np.linalg.norm([q.x, q.y, q.z, q.w]) - 1) < 1e-6
        checked += 1
    assert checked > 20
    static_frames = {(x.header.frame_id, x.child_frame_id) for x in static[-1].transforms}
    assert static_frames == {("world", "camera"), ("camera", "camera_optical")}
    info, image = infos[-1], images[-1]
    assert image.header.frame_id == info.header.frame_id == "camera_optical"
    assert (info.width, info.height) == (image.width, image.height) == (128, 128)
    fx, _, cx, _, fy, cy = info.k[:6]
    assert fx == fy > 0 and (cx, cy) == (64.0, 64.0)
    assert graph.alive()


def test_gating_node_refuses_code_experts_unless_allowed(tmp_path):
    """A bundle whose experts are code does not load in a gating node unless
    allow_code_experts is set; with it, the node starts and serves."""
    from test_bundle import python_experts

    from lexpol.bundle import GatedPolicy, save_bundle
    from lexpol.experts import CodeExperts
    from lexpol.models import GatingNetwork

    bundle = save_bundle(GatedPolicy(CodeExperts(python_experts, ["x", "y"], 39, 4),
                                     GatingNetwork(384, 2), "all-MiniLM-L6-v2"), tmp_path / "code")
    out = subprocess.run([sys.executable, "-m", "lexpol_nodes.gating_policy_node", "--ros-args",
                          "-p", f"bundle:={bundle}"], capture_output=True, text=True, timeout=60,
                         cwd=ROOT / "tests")
    assert out.returncode != 0 and "allow_code_experts" in out.stdout + out.stderr
    node = subprocess.Popen([sys.executable, "-m", "lexpol_nodes.gating_policy_node",
                             "--ros-args", "-p", f"bundle:={bundle}", "-p",
                             "allow_code_experts:=true"], cwd=ROOT / "tests",
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=os.environ | {"PYTHONPATH": os.pathsep.join(
                                [str(ROOT / "tests"), os.environ.get("PYTHONPATH", "")])})
    probe = Probe()
    try:
        probe.spin_until(lambda: probe.node.count_publishers(TOPIC_ACTION) > 0, 60,
                         "the gating node with code experts")
        assert node.poll() is None
    finally:
        probe.close()
        node.send_signal(signal.SIGINT)
        log = node.communicate(timeout=30)[0]
    assert "loaded" in log and "2 experts (x, y)" in log

"""Recording, repair, replay and review of bags: real recorder node, independent readers."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import graph_helpers  # noqa: F401,E402  (the isolated DDS domain; fails loudly without ROS env)
import numpy as np
import pytest
import yaml
from conftest import COMMITTED_BUNDLE, ROOT

from lexpol.bags import BagError, BagWriter, bag_info, msg_definition, read_messages, repair

SAMPLE = ROOT / "bags" / "sample" / "demo"
RERUN = str(ROOT / ".venv" / "bin" / "rerun")


def anyreader_messages(bag: Path):
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:
        return [(c.topic, t, reader.deserialize(raw, c.msgtype))
                for c, t, raw in reader.messages()]


def test_schema_spells_dependencies_as_fields_do():
    text = msg_definition("lexpol_msgs/msg/GatedAction")
    assert "\nMSG: std_msgs/Header\n" in text and "\nMSG: builtin_interfaces/Time\n" in text
    assert "std_msgs/msg/Header" not in text
    assert text.count("=" * 80) == 2


def test_sample_bag_reads_with_rosbags_and_rerun(tmp_path):
    msgs = anyreader_messages(SAMPLE)
    meta_count = bag_info(SAMPLE)["count"]
    assert len(msgs) == meta_count > 100
    topics = {t for t, _, _ in msgs}
    assert {"/observation", "/gated_action", "/task_context", "/episode_summary"} <= topics
    action = next(m for t, _, m in msgs if t == "/gated_action" and not m.hold)
    assert len(action.expert_names) == 10 and abs(float(np.sum(action.gate_weights)) - 1) < 1e-4
    rrd = tmp_path / "raw.rrd"
    out = subprocess.run([RERUN, "mcap", "convert", str(next(SAMPLE.glob("*.mcap"))), "-o",
                          str(rrd)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    out = subprocess.run([RERUN, "rrd", "verify", str(rrd)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0 and "verified without error" in out.stdout + out.stderr


def test_view_writes_a_verified_recording(tmp_path):
    from lexpol.review import write_rerun

    counts = write_rerun(SAMPLE, tmp_path / "demo.rrd")
    assert counts["/gated_action"] > 0 and counts["/task_context"] > 0
    out = subprocess.run([RERUN, "rrd", "verify", str(tmp_path / "demo.rrd")],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    import rerun as rr

    chunks = list(rr.chunk.RrdReader(str(tmp_path / "demo.rrd")).stream().to_chunks())
    paths = {str(c.entity_path) for c in chunks}
    assert any(p.startswith("/gate/") for p in paths) and "/task" in paths
    # the 3-D scene, from the observations: hand, its path, the object and the goal
    assert {"/world/hand", "/world/hand_path", "/world/object", "/world/goal"} <= paths


def test_policy_replay_matches_the_recording():
    from lexpol.review import replay_policy

    report = replay_policy(SAMPLE, COMMITTED_BUNDLE)
    assert report.actions > 100 and report.identical_fraction == 1.0


def test_bad_files_give_clear_errors(tmp_path):
    mcap = next(SAMPLE.glob("*.mcap")).read_bytes()
    text = tmp_path / "notes.txt"
    text.write_text("hello")
    with pytest.raises(BagError, match="is not an MCAP bag"):
        list(read_messages(text))
    with pytest.raises(BagError, match="no .mcap file"):
        list(read_messages(tmp_path))
    with pytest.raises(BagError, match="does not exist"):
        list(read_messages(tmp_path / "nope.mcap"))
    truncated = tmp_path / "truncated"
    truncated.mkdir()
    (truncated / "t_0.mcap").write_bytes(mcap[: len(mcap) // 2])
    with pytest.raises(BagError, match="truncated or corrupt.*lexpol bag repair"):
        list(read_messages(truncated))
    report = repair(truncated)
    assert report.messages > 0 and (truncated / "metadata.yaml").is_file()
    assert len(anyreader_messages(truncated)) == report.messages
    corrupt = tmp_path / "corrupt.mcap"
    middle = len(mcap) // 2
    corrupt.write_bytes(mcap[:middle] + bytes(4096) + mcap[middle + 4096:])
    with pytest.raises(BagError, match="truncated or corrupt"):
        list(read_messages(corrupt))


def test_unknown_message_type_is_refused_by_name(tmp_path):
    from lexpol.review import decode_bag

    w = BagWriter(tmp_path / "twist")
    w.add_topic("/cmd_vel", "geometry_msgs/msg/Twist")
    w.write("/cmd_vel", bytes(4 + 48))
    w.close()
    with pytest.raises(BagError, match="'geometry_msgs/msg/Twist', which lexpol cannot review"):
        list(decode_bag(tmp_path / "twist"))
    with pytest.raises(BagError, match="unknown message type 'fly_msgs/msg/Wing'"):
        BagWriter(tmp_path / "wing").add_topic("/w", "fly_msgs/msg/Wing")


def _recording_graph(tmp_path: Path, bag_name: str, **sim_params):
    """The graph at 100 Hz fixed-rate with its recorder (bag ``tmp_path/bag_name``, flushed every
    0.5 s), and a probe, once the recorder listens."""
    from graph_helpers import Probe
    from lexpol_nodes.graph import Graph

    graph = Graph(str(COMMITTED_BUNDLE), sim_params={"terminate_on_success": False,
                                                     "mode": "fixed_rate", "rate_hz": 100.0}
                  | sim_params, log_dir=tmp_path,
                  # unflushed data is at most one period old (plus a message interval): 0.5 s
                  # keeps "older than 1 s" safe
                  record={"output_dir": str(tmp_path), "bag_name": bag_name,
                          "flush_period_s": 0.5})
    probe = Probe()
    try:  # ready: the recorder listens on /observation (besides the gate and this probe); what
        # the simulator published before that, at its start-up, no recorder could have heard
        probe.spin_until(lambda: probe.node.count_subscribers("/task_description") >= 2
                         and probe.node.count_subscribers("/observation") >= 3, 90,
                         "the graph and the recorder")
    except AssertionError:
        probe.close()
        graph.stop()
        raise
    time.sleep(1.0)  # this probe sees the recorder's reader before the simulator matches it
    return graph, probe


def _sigkill_the_recorder_mid_episode(graph, probe):
    """Drive the drawer task until 150 observations are over a second old, then SIGKILL the
    recorder: ``(its process, when the task went out, when it was killed)``."""
    from graph_helpers import publish_from_another_process

    t_ready = time.monotonic()
    publish_from_another_process("Open a drawer.")
    probe.spin_until(lambda: _older_than_a_second(probe, t_ready) > 150, 60,
                     "observations older than a second")
    recorder = graph.procs[graph.names.index("recorder_node")]
    t_kill = time.monotonic()
    os.kill(recorder.pid, signal.SIGKILL)
    recorder.wait()
    return recorder, t_ready, t_kill


def _older_than_a_second(probe, since: float) -> int:
    """Distinct observations (episode, step) the probe received after ``since`` and over a
    second ago (what a recorder killed now must already have on disk, flushed every 0.5 s); an
    observation sent again while the arm holds counts once, as the tests' sets count it."""
    now = time.monotonic()
    return len({(o.episode_id, o.step) for t, o in list(probe.observations)
                if since < t < now - 1.0})


def test_sigkilled_recorder_keeps_everything_older_than_one_second(tmp_path):
    graph, probe = _recording_graph(tmp_path, "killed", camera_enabled=True)
    try:
        recorder, t_ready, t_kill = _sigkill_the_recorder_mid_episode(graph, probe)
        old = {(o.episode_id, o.step) for t, o in probe.observations
               if t_ready < t < t_kill - 1.0}
    finally:
        probe.close()
        graph.stop()
    bag = tmp_path / "killed"
    assert not (bag / "metadata.yaml").exists()  # the recorder never got to close it
    report = repair(bag)
    messages = anyreader_messages(bag)
    recorded = {(m.episode_id, m.step) for topic, _, m in messages if topic == "/observation"}
    assert len(old) > 150
    assert old <= recorded, sorted(old - recorded)[:5]
    assert report.messages == bag_info(bag)["count"]
    # the camera came through too, and the review shows it
    image = next(m for topic, _, m in messages if topic == "/camera/image")
    assert (image.height, image.width, image.encoding) == (128, 128, "rgb8")
    from lexpol.review import write_rerun

    # the simulator's loop reports are in the bag by default, and the review plots them
    loop = [m for topic, _, m in messages if topic == "/diagnostics"]
    assert loop and loop[0].status[0].name == "/simulator: control loop"
    counts = write_rerun(bag, tmp_path / "killed.rrd")
    assert counts["/camera/image"] > 0 and counts["/diagnostics"] == len(loop)
    import rerun as rr

    paths = {str(c.entity_path)
             for c in rr.chunk.RrdReader(str(tmp_path / "killed.rrd")).stream().to_chunks()}
    assert {"/world/camera", "/world/camera/optical", "/world/hand"} <= paths  # pose, frustum
    assert "/diagnostics/simulator_control_loop/steps_per_s" in paths


def test_replay_republishes_with_timing():
    """Every observation at 4x with the timing kept; with --clock, /clock carries the recorded
    time (so use_sim_time nodes follow the bag)."""
    from graph_helpers import Probe
    from rosgraph_msgs.msg import Clock

    probe = Probe()
    ticks: list[int] = []
    probe.node.create_subscription(
        Clock, "/clock", lambda m: ticks.append(m.clock.sec * 10**9 + m.clock.nanosec), 5000)
    try:
        info = bag_info(SAMPLE)
        expected = info["topics"]["/observation"]["count"]
        duration = (info["end"] - info["start"]) / 1e9
        t0 = time.monotonic()
        out = subprocess.run([sys.executable, "-m", "lexpol.cli", "replay", str(SAMPLE),
                              "--topics", "/observation", "--rate", "4", "--clock",
                              "--wait-for-subscribers", "20"], cwd=ROOT,
                             capture_output=True, text=True, timeout=120)
        elapsed = time.monotonic() - t0
        assert out.returncode == 0, out.stderr
        probe.spin_until(lambda: len(probe.observations) >= expected, 30, "all observations")
        assert len(probe.observations) == expected
        stamps = [t for t, _ in probe.observations]
        assert stamps[-1] - stamps[0] == pytest.approx(duration / 4, rel=0.25, abs=0.5)
        assert elapsed > duration / 4
        recorded = [m.log_time_ns for m in read_messages(SAMPLE, {"/observation"})]
        probe.spin_until(lambda: len(ticks) >= len(recorded), 10, "every clock tick")
        assert ticks == recorded
    finally:
        probe.close()


def test_replay_of_a_topic_the_bag_lacks_names_the_bag_topics():
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "replay", str(SAMPLE), "--topics",
                          "/none"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert "no messages on ['/none']" in out.stderr and "/observation" in out.stderr


def _string_bag(path: Path, times_s, topic: str = "/chatter") -> Path:
    from lexpol_nodes.qos import serialize_string

    w = BagWriter(path)
    w.add_topic(topic, "std_msgs/msg/String")
    for t in times_s:
        w.write(topic, serialize_string(f"hello {t}".encode()), log_time_ns=int(t * 1e9))
    w.close()
    return path


def _split_bag(tmp_path: Path) -> Path:
    """A bag split as rosbag2 splits one: split_0.mcap, split_1.mcap, ..., split_10.mcap."""
    from lexpol.bags import write_metadata

    bag = tmp_path / "split"
    bag.mkdir(parents=True)
    for i in range(11):
        part = _string_bag(tmp_path / f"part{i}", [10 * i + j for j in range(3)])
        (part / f"part{i}_0.mcap").rename(bag / f"split_{i}.mcap")
    write_metadata(bag)
    return bag


def test_a_split_bag_is_read_whole_in_order(tmp_path):
    """Every file of a split bag counts: info (from metadata.yaml), the reader, rosbags."""
    bag = _split_bag(tmp_path)
    info = bag_info(bag)
    assert info["source"] == "metadata.yaml" and info["count"] == 33
    assert info["files"] == [f"split_{i}.mcap" for i in range(11)]
    times = [m.log_time_ns for m in read_messages(bag)]
    assert times == sorted(times) and len(times) == 33
    assert times[-1] == int(102 * 1e9)
    assert len(anyreader_messages(bag)) == 33
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "bag", "info", str(bag)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and "33 messages" in out.stdout and "11 file(s)" in out.stdout


def test_a_bag_whose_files_and_metadata_disagree_is_refused_by_name(tmp_path):
    missing = _split_bag(tmp_path / "missing")
    (missing / "split_3.mcap").unlink()
    with pytest.raises(BagError, match=r"lists \['split_3.mcap'\], which are not in the bag"):
        list(read_messages(missing))
    stray = _split_bag(tmp_path / "stray")
    _string_bag(tmp_path / "x", [600.0])
    (tmp_path / "x" / "x_0.mcap").rename(stray / "stray.mcap")
    with pytest.raises(BagError, match=r"\['stray.mcap'\] are in the bag but not in metadata"):
        bag_info(stray)


def test_view_leaves_out_types_it_does_not_review_and_says_so(tmp_path):
    from lexpol.review import write_rerun

    bag = tmp_path / "talker"
    w = BagWriter(bag)
    w.add_topic("/task_description", "std_msgs/msg/String")
    w.add_topic("/rosout", "rcl_interfaces/msg/Log")
    from lexpol_nodes.qos import serialize_string

    for i in range(4):
        w.write("/task_description", serialize_string(f"open the drawer {i}".encode()),
                log_time_ns=(i + 1) * 10**9)
        w.write("/rosout", bytes(64), log_time_ns=(i + 1) * 10**9 + 1)
    w.close()
    skipped: dict[str, int] = {}
    counts = write_rerun(bag, tmp_path / "talker.rrd", skipped=skipped)
    assert counts == {"/task_description": 4}
    assert skipped == {"/rosout (rcl_interfaces/msg/Log)": 4}
    out = subprocess.run([sys.executable, "-m", "lexpol.cli", "view", str(bag), "--no-viewer"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "left out (types lexpol does not review): /rosout (rcl_interfaces/msg/Log) 4" \
        in out.stdout


def _mcap_topics(file: Path) -> dict[str, int]:
    """Messages per topic of one .mcap file, read on its own with the mcap library."""
    from mcap.reader import make_reader

    counts: dict[str, int] = {}
    with open(file, "rb") as f:
        for _, channel, _ in make_reader(f).iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return counts


def test_record_takes_topics_by_pattern_with_their_qos_and_splits_keep_latched(tmp_path):
    """`lexpol record -e` records the discovered topics it finds (/tf, /tf_static and a user's
    best-effort topic), each with its publishers' QoS and type hash, and nothing else; the
    graph's recorder with split:=episode writes one file per episode into one bag, each file
    holding the latched context and static frames on its own."""
    import yaml
    from graph_helpers import Probe, publish_from_another_process
    from lexpol_nodes.graph import Graph
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from lexpol.bags import installed_type_hash

    graph = Graph(str(COMMITTED_BUNDLE), sim_params={"camera_enabled": True}, log_dir=tmp_path,
                  record={"output_dir": str(tmp_path), "bag_name": "episodes",
                          "split": "episode"})
    probe = Probe()
    chatter = probe.node.create_publisher(String, "/chatter", QoSProfile(
        depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))
    record = subprocess.Popen([sys.executable, "-m", "lexpol.cli", "record", "-e",
                               "^/(tf|tf_static|chatter)$", "-x", "static", "-o",
                               str(tmp_path / "pattern")], cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=open(tmp_path / "record.log", "w"))
    try:
        probe.spin_until(lambda: probe.node.count_subscribers("/task_description") >= 2
                         and probe.node.count_subscribers("/tf") >= 1
                         and chatter.get_subscription_count() >= 1, 90,
                         "the graph and both recorders")
        for i in range(20):
            chatter.publish(String(data=f"hello {i}"))
            time.sleep(0.05)
        publish_from_another_process("Reach a goal position.")
        probe.spin_until(lambda: len({o.episode_id for _, o in probe.observations}) >= 4, 90,
                         "four episodes")
    finally:
        record.send_signal(signal.SIGINT)
        record.wait(timeout=30)
        probe.close()
        graph.stop()
    # -e/-x: /tf and /chatter, not /tf_static (excluded) and no graph topic
    pattern = tmp_path / "pattern"
    info = bag_info(pattern)
    assert set(info["topics"]) == {"/tf", "/chatter"}, info["topics"]
    assert info["topics"]["/chatter"]["count"] >= 10
    meta = yaml.safe_load((pattern / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    by_name = {t["topic_metadata"]["name"]: t["topic_metadata"]
               for t in meta["topics_with_message_count"]}
    assert by_name["/chatter"]["offered_qos_profiles"][0]["reliability"] == "best_effort"
    assert by_name["/tf"]["offered_qos_profiles"][0]["reliability"] == "reliable"
    assert by_name["/tf"]["type_description_hash"] == installed_type_hash("tf2_msgs/msg/TFMessage")
    tf = [m for topic, _, m in anyreader_messages(pattern) if topic == "/tf"]
    assert {x.child_frame_id for x in tf[-1].transforms} >= {"hand", "object", "goal"}
    # split:=episode: one bag, a file per episode, each with the latched topics
    bag = tmp_path / "episodes"
    files = bag_info(bag)["files"]
    assert len(files) >= 3 and files[:3] == [f"episodes_{i}.mcap" for i in range(3)]
    for name in files[1:-1]:
        counts = _mcap_topics(bag / name)
        for latched in ("/task_context", "/tf_static", "/episode_summary"):
            assert counts.get(latched, 0) >= 1, (name, latched, counts)
        assert counts["/observation"] > 0
    whole = anyreader_messages(bag)  # the independent reader takes the files as one bag
    assert sum(t == "/observation" for t, _, _ in whole) == bag_info(bag)["topics"][
        "/observation"]["count"]


def test_a_bag_is_never_overwritten(tmp_path):
    w = BagWriter(tmp_path / "b")
    w.add_topic("/x", "std_msgs/msg/String")
    w.close()
    with pytest.raises(BagError, match="already holds a bag"):
        BagWriter(tmp_path / "b")
    with pytest.raises(BagError, match="compression 'gzip'"):
        BagWriter(tmp_path / "c", compression="gzip")


def test_a_size_limit_splits_files_and_each_file_keeps_the_latched_topics(tmp_path):
    """max_file_bytes starts the next file of the same bag; the latched topic's last message is
    written again at the start of each; the whole bag reads back in order, every file counted."""
    from lexpol_nodes.qos import serialize_string

    w = BagWriter(tmp_path / "sized", compression="none", max_file_bytes=4000)
    w.add_topic("/latched", "std_msgs/msg/String", latched=True)
    w.add_topic("/data", "std_msgs/msg/String")
    w.write("/latched", serialize_string(b"context 1"), 1)
    for i in range(200):
        w.write("/data", serialize_string(f"message {i:03d} ".encode() * 4), 10 + i)
    w.close()
    info = bag_info(tmp_path / "sized")
    files = info["files"]
    assert len(files) >= 3
    for name in files:
        assert _mcap_topics(tmp_path / "sized" / name).get("/latched") == 1, name
    data = [m for m in read_messages(tmp_path / "sized") if m.topic == "/data"]
    assert len(data) == info["topics"]["/data"]["count"] == 200
    assert [m.log_time_ns for m in data] == list(range(10, 210))
    assert info["topics"]["/latched"]["count"] == len(files)


def test_replay_from_an_offset_sends_the_latched_context_first():
    """--start-offset skips what came before, except each latched topic's last message."""
    from graph_helpers import Probe

    info = bag_info(SAMPLE)
    offset = (info["end"] - info["start"]) / 2e9
    cut = info["start"] + round(offset * 1e9)
    later = sum(m.log_time_ns >= cut for m in read_messages(SAMPLE, {"/observation"}))
    earlier_context = [m for m in read_messages(SAMPLE, {"/task_context"})
                       if m.log_time_ns < cut]
    assert earlier_context and 0 < later < info["topics"]["/observation"]["count"]
    probe = Probe()
    try:
        out = subprocess.run([sys.executable, "-m", "lexpol.cli", "replay", str(SAMPLE),
                              "--topics", "/observation", "/task_context", "--rate", "4",
                              "--start-offset", str(offset), "--wait-for-subscribers", "20"],
                             cwd=ROOT, capture_output=True, text=True, timeout=120)
        assert out.returncode == 0, out.stderr
        probe.spin_until(lambda: len(probe.observations) >= later and probe.contexts, 30,
                         "the observations after the offset")
        time.sleep(0.5)
        assert len(probe.observations) == later
        assert probe.contexts[0][0] <= probe.observations[0][0]  # the context came first
    finally:
        probe.close()


def test_a_respawned_recorder_continues_its_bag_and_loses_nothing_flushed(tmp_path):
    """SIGKILL the recorder mid-episode; `lexpol up`'s respawn starts it again on the same bag:
    it rebuilds the torn file, goes on in the next file (with the latched context), and the
    closed bag holds every observation older than the flush period before the kill."""
    graph, probe = _recording_graph(tmp_path, "crash")
    try:
        readers = probe.endpoints("readers", "/observation")
        recorder, t_ready, t_kill = _sigkill_the_recorder_mid_episode(graph, probe)

        def respawned() -> bool:
            graph.respawn(log=lambda line: None)
            return graph.procs[graph.names.index("recorder_node")] is not recorder

        probe.spin_until(respawned, 10, "the recorder's respawn")
        probe.spin_until(lambda: probe.endpoints("readers", "/observation") - readers, 60,
                         "the respawned recorder's reader")
        time.sleep(1.0)  # this probe sees the recorder's reader before the simulator matches it
        n = len(probe.observations)
        probe.spin_until(lambda: len(probe.observations) > n + 200, 30, "more observations")
        time.sleep(1.0)
        old = {(o.episode_id, o.step) for t, o in probe.observations
               if t_ready < t < t_kill - 1.0}
        seen = {(o.episode_id, o.step) for _, o in probe.observations}
    finally:
        probe.close()
        graph.stop()
    bag = tmp_path / "crash"
    info = bag_info(bag)  # from the metadata.yaml the respawned recorder wrote at its stop
    assert info["source"] == "metadata.yaml" and info["files"] == ["crash_0.mcap", "crash_1.mcap"]
    recorded = {(m.episode_id, m.step) for topic, _, m in anyreader_messages(bag)
                if topic == "/observation"}
    assert len(old) > 150 and old <= recorded, sorted(old - recorded)[:5]
    # once the respawned recorder runs, it misses nothing: every observation between the first
    # and the last of its file
    from lexpol.review import decode_bag

    second = [(m.episode_id, m.step) for _, _, _, m in decode_bag(bag / "crash_1.mcap",
                                                                  {"/observation"})]
    between = {k for k in seen if second[0] <= k <= second[-1]}
    assert len(second) > 100 and between <= set(second), sorted(between - set(second))[:5]
    assert _mcap_topics(bag / "crash_1.mcap").get("/task_context") == 1  # latched, again
    assert "continuing" in (tmp_path / "recorder_node.log").read_text()


def test_replay_names_and_skips_a_type_not_installed_and_plays_the_rest(tmp_path):
    """A bag from elsewhere with a message type this machine lacks: replay says which topic it
    skips and why, and republishes every other message."""
    from graph_helpers import Probe
    from lexpol_nodes.qos import serialize_string
    from mcap.writer import Writer

    from lexpol.bags import msg_definition, write_metadata

    bag = tmp_path / "foreign"
    bag.mkdir()
    with open(bag / "foreign_0.mcap", "wb") as f:
        w = Writer(f)
        w.start(profile="ros2", library="test")
        wing = w.register_schema("fly_msgs/msg/Wing", "ros2msg", b"float64 span\n")
        text = w.register_schema("std_msgs/msg/String", "ros2msg",
                                 msg_definition("std_msgs/msg/String").encode())
        wings = w.register_channel("/wing", "cdr", wing)
        tasks = w.register_channel("/task_description", "cdr", text)
        for i in range(5):
            w.add_message(wings, log_time=10**9 + i * 10**8, data=bytes(12),
                          publish_time=10**9 + i * 10**8)
            w.add_message(tasks, log_time=10**9 + i * 10**8 + 1,
                          data=serialize_string(f"open the drawer {i}".encode()),
                          publish_time=10**9 + i * 10**8 + 1)
        w.finish()
    write_metadata(bag)
    probe = Probe()
    received: list = []
    from std_msgs.msg import String

    probe.node.create_subscription(String, "/task_description", received.append, 100)
    try:
        out = subprocess.run([sys.executable, "-m", "lexpol.cli", "replay", str(bag),
                              "--wait-for-subscribers", "5"], cwd=ROOT, capture_output=True,
                             text=True, timeout=120)
        assert out.returncode == 0, out.stderr
        assert "/wing (fly_msgs/msg/Wing) is not replayed: the type is not installed here" \
            in out.stderr
        probe.spin_until(lambda: len(received) >= 5, 20, "the task strings")
        assert [m.data for m in received] == [f"open the drawer {i}" for i in range(5)]
    finally:
        probe.close()


ROSBAG2_BAGS = ROOT / "tests" / "data" / "rosbag2"


def _mcap_counts(bag: Path) -> dict[str, int]:
    """Messages per topic over every .mcap file of a bag, read with the mcap library alone."""
    counts: dict[str, int] = {}
    for file in sorted(bag.glob("*.mcap")):
        for topic, n in _mcap_topics(file).items():
            counts[topic] = counts.get(topic, 0) + n
    return counts


@pytest.mark.parametrize("name", ["wbag", "talker"])
def test_bags_written_by_rosbag2_are_read_whole(name, tmp_path):
    """rosbag2's own test bags (multi-file; /rosout's Log, a type view does not review): bag
    info, the reader and view account for every message the files hold."""
    from lexpol.review import write_rerun

    bag = ROSBAG2_BAGS / name
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    in_files = _mcap_counts(bag)
    assert sum(in_files.values()) == meta["message_count"]
    info = bag_info(bag)
    assert info["count"] == meta["message_count"]
    assert {t: v["count"] for t, v in info["topics"].items() if v["count"]} == in_files
    read: dict[str, int] = {}
    for m in read_messages(bag):
        read[m.topic] = read.get(m.topic, 0) + 1
    assert read == in_files
    skipped: dict[str, int] = {}
    shown = write_rerun(bag, tmp_path / f"{name}.rrd", skipped=skipped)
    assert sum(shown.values()) + sum(skipped.values()) == meta["message_count"]
    if name == "talker":
        assert skipped == {"/rosout (rcl_interfaces/msg/Log)": 10}


def test_replay_plays_a_rosbag2_bag_with_types_lexpol_does_not_review():
    """rosbag2's talker bag replays whole: /topic (String) and /rosout (rcl_interfaces Log)."""
    from graph_helpers import Probe
    from rcl_interfaces.msg import Log
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import String

    probe = Probe()
    got: dict[str, list] = {"/topic": [], "/rosout": []}
    # replay publishes reliable (the graph's stream or latched profile): a reliable reader gets
    # every message (a best-effort one may lose some on a loaded machine)
    reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    probe.node.create_subscription(String, "/topic", got["/topic"].append, reliable)
    probe.node.create_subscription(Log, "/rosout", got["/rosout"].append, reliable)
    try:
        out = subprocess.run([sys.executable, "-m", "lexpol.cli", "replay",
                              str(ROSBAG2_BAGS / "talker"), "--topics", "/topic", "/rosout",
                              "--rate", "5", "--wait-for-subscribers", "20"], cwd=ROOT,
                             capture_output=True, text=True, timeout=120)
        assert out.returncode == 0, out.stderr
        probe.spin_until(lambda: len(got["/topic"]) >= 10 and len(got["/rosout"]) >= 10, 30,
                         f"every message of the talker bag (stderr: {out.stderr[-300:]!r})")
        recorded = [deserialize_message(m.data, String).data
                    for m in read_messages(ROSBAG2_BAGS / "talker", {"/topic"})]
        assert [s.data for s in got["/topic"]] == recorded and len(recorded) == 10
        assert all(isinstance(m, Log) for m in got["/rosout"]) and len(got["/rosout"]) == 10
    finally:
        probe.close()

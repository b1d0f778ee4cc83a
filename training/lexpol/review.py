"""Reviewing recorded bags without ROS: a Rerun recording, and re-running a policy on a bag.

Messages are decoded from the schemas embedded in the bag (``mcap_ros2``), so a bag recorded
elsewhere reviews the same.
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lexpol.bags import BagError, read_messages
from lexpol.frames import CAMERA_OPTICAL, scene_frames

__all__ = ["PolicyReplayReport", "decode_bag", "replay_policy", "write_rerun"]

KNOWN = {
    "lexpol_msgs/msg/Observation", "lexpol_msgs/msg/GatedAction", "lexpol_msgs/msg/TaskContext",
    "lexpol_msgs/msg/EpisodeSummary", "sensor_msgs/msg/JointState", "sensor_msgs/msg/Image",
    "std_msgs/msg/String", "tf2_msgs/msg/TFMessage", "sensor_msgs/msg/CameraInfo",
    "diagnostic_msgs/msg/DiagnosticArray",
}


def decode_bag(path: str | Path, topics: set[str] | None = None,
               skipped: dict[str, int] | None = None):
    """Yield ``(topic, type_name, log_time_ns, decoded message)`` of a bag.

    Raises :class:`~lexpol.bags.BagError` for an unreadable bag, or for a message type that is
    not the graph's (its schema is embedded, but lexpol does not know how to review it) unless
    ``skipped`` is given: then such messages are counted there per ``topic (type)`` instead.
    """
    from mcap_ros2.decoder import DecoderFactory

    factory = DecoderFactory()
    decoders = {}
    for m in read_messages(path, topics):
        if m.type_name not in KNOWN and skipped is not None:
            key = f"{m.topic} ({m.type_name})"
            skipped[key] = skipped.get(key, 0) + 1
            continue
        if m.type_name not in KNOWN:
            raise BagError(f"{path}: topic {m.topic} has message type {m.type_name!r}, which "
                           f"lexpol cannot review (known: {sorted(KNOWN)})")
        if m.type_name not in decoders:
            from mcap.records import Schema

            # the factory caches decoders by schema id: one id per type
            schema = Schema(id=len(decoders) + 1, name=m.type_name, encoding="ros2msg",
                            data=m.schema_text.encode())
            decoders[m.type_name] = factory.decoder_for("cdr", schema)
        yield m.topic, m.type_name, m.log_time_ns, decoders[m.type_name](m.data)


def write_rerun(bag: str | Path, rrd: str | Path, spawn: bool = False,
                skipped: dict[str, int] | None = None) -> dict[str, int]:
    """Write a Rerun recording of a bag: a 3-D scene (hand path, hand, objects and goal from each
    observation, the camera's pose and frustum from /tf_static and CameraInfo), camera images,
    joints, gate weights per expert, actions, reward, success markers and the task text, with a
    saved layout. Messages of other types
    (``/rosout``, a user's own topics) are left out and counted in ``skipped``; returns the
    logged messages per topic."""
    import rerun as rr
    import rerun.blueprint as rrb

    counts: dict[str, int] = defaultdict(int)
    rec = rr.RecordingStream("lexpol_review")
    rec.save(str(rrd))
    t0 = None
    skipped = {} if skipped is None else skipped
    hand_path: list = []
    episode = None
    for topic, type_name, t_ns, msg in decode_bag(bag, skipped=skipped):
        t0 = t_ns if t0 is None else t0
        rec.set_time("time", duration=(t_ns - t0) * 1e-9)
        counts[topic] += 1
        if type_name.endswith("Observation"):
            rec.set_time("step", sequence=int(msg.step))
            if episode != (msg.task, msg.episode_id):
                episode, hand_path = (msg.task, msg.episode_id), []
            for f in scene_frames(msg.task, np.asarray(msg.state, np.float64)):
                rec.log(f"world/{f.child}", rr.Points3D([f.translation], labels=[f.child],
                                                         radii=0.01))
                if f.child in ("hand", "agent"):
                    hand_path.append(f.translation)
            rec.log("world/hand_path", rr.LineStrips3D([np.asarray(hand_path)], radii=0.003))
            rec.log("reward", rr.Scalars(float(msg.reward)))
            rec.log("success", rr.Scalars(float(msg.success)))
            if msg.done:
                rec.log("events", rr.TextLog(
                    f"episode {msg.episode_id} ended at step {msg.step}: "
                    f"{'success' if msg.success else 'no success'}",
                    level="INFO" if msg.success else "WARN"))
        elif type_name.endswith("GatedAction") and not msg.hold:
            for name, w in zip(msg.expert_names, msg.gate_weights, strict=True):
                rec.log(f"gate/{name}", rr.Scalars(float(w)))
            for i, a in enumerate(msg.action):
                rec.log(f"action/{i}", rr.Scalars(float(a)))
        elif type_name.endswith("TaskContext"):
            rec.log("task", rr.TextDocument(
                f"**{msg.text}**\n\nresolved task: {msg.resolved_task} (similarity "
                f"{msg.similarity:.2f}), revision {msg.revision}", media_type="text/markdown"))
            rec.log("events", rr.TextLog(f"task: {msg.text!r} -> {msg.resolved_task}"))
        elif type_name.endswith("JointState"):
            for name, q in zip(msg.name, msg.position, strict=True):
                rec.log(f"joints/{name}", rr.Scalars(float(q)))
        elif type_name.endswith("TFMessage") and topic.endswith("tf_static"):
            for x in msg.transforms:  # the camera: world -> camera -> camera_optical
                path = {"camera": "world/camera",
                        CAMERA_OPTICAL: "world/camera/optical"}.get(x.child_frame_id)
                if path:
                    t, q = x.transform.translation, x.transform.rotation
                    rec.log(path, rr.Transform3D(translation=[t.x, t.y, t.z],
                                                 quaternion=rr.Quaternion(xyzw=[q.x, q.y, q.z,
                                                                                q.w])),
                            static=True)
        elif type_name.endswith("CameraInfo"):
            if counts[topic] == 1:  # its frustum in the 3-D view (optical frame: x right, y down)
                rec.log("world/camera/optical", rr.Pinhole(
                    focal_length=[msg.k[0], msg.k[4]], principal_point=[msg.k[2], msg.k[5]],
                    width=msg.width, height=msg.height, image_plane_distance=0.1), static=True)
        elif type_name.endswith("Image"):
            img = np.frombuffer(bytes(msg.data), np.uint8).reshape(msg.height, msg.width, -1)
            rec.log("camera", rr.Image(img))
        elif type_name.endswith("DiagnosticArray"):  # the simulator's loop: steps/s, round trip
            for status in msg.status:
                path = "diagnostics/" + re.sub(r"[^A-Za-z0-9]+", "_", status.name).strip("_")
                for kv in status.values:
                    try:
                        rec.log(f"{path}/{kv.key}", rr.Scalars(float(kv.value)))
                    except ValueError:  # a text value
                        continue
                if status.level != 0:
                    rec.log("events", rr.TextLog(f"{status.name}: {status.message}",
                                                 level="WARN" if status.level == 1 else "ERROR"))
        elif type_name.endswith("EpisodeSummary"):
            rec.log("events", rr.TextLog(
                f"summary: episode {msg.episode_id} {msg.task} {msg.steps} steps "
                f"success={msg.success} ({msg.instruction!r}), ended: "
                f"{getattr(msg, 'end_reason', '') or 'done'}"))  # bags before end_reason
    rec.send_blueprint(rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(rrb.Spatial3DView(origin="world", name="scene"),
                     rrb.Spatial2DView(origin="camera", name="camera")),
        rrb.Vertical(rrb.TextDocumentView(origin="task", name="task"),
                     rrb.TextLogView(origin="events", name="events")),
        rrb.Vertical(rrb.TimeSeriesView(origin="gate", name="gate weight per expert"),
                     rrb.TimeSeriesView(origin="action", name="action"),
                     rrb.TimeSeriesView(origin="joints", name="arm joints"),
                     rrb.TimeSeriesView(origin="/", contents=["reward", "success"],
                                        name="reward and success"),
                     rrb.TimeSeriesView(origin="diagnostics", name="control loop")))))
    rec.flush()
    if spawn:  # the viewer, on the recording just written (rr.spawn() would open an empty one)
        import subprocess
        import sys

        subprocess.Popen([sys.executable, "-m", "rerun", str(rrd)], start_new_session=True)
    return dict(counts)


@dataclass(frozen=True)
class PolicyReplayReport:
    """How far a policy's actions are from the ones recorded in a bag."""

    actions: int
    mean_abs_diff: float
    max_abs_diff: float
    identical_fraction: float
    """Share of actions within 1e-5 of the recorded one in every dimension."""


def replay_policy(bag: str | Path, bundle: str | Path) -> PolicyReplayReport:
    """Re-run ``bundle`` on the recorded observations under the recorded contexts and compare
    its actions with the recorded gated actions (a regression check between two bundles)."""
    from lexpol.bundle import load_bundle

    policy = load_bundle(bundle)
    context: dict[int, np.ndarray] = {}
    obs: dict[tuple[int, int], np.ndarray] = {}
    diffs = []
    for _, type_name, _, msg in decode_bag(bag):
        if type_name.endswith("TaskContext"):
            context[int(msg.revision)] = np.asarray(msg.embedding, np.float32)
        elif type_name.endswith("Observation"):
            obs[(msg.episode_id, msg.step)] = np.asarray(msg.state, np.float32)
        elif type_name.endswith("GatedAction") and not msg.hold:
            key = (msg.episode_id, msg.step)
            if key in obs and msg.context_revision in context:
                mine = policy.act(obs[key][None], context[msg.context_revision]).action[0]
                diffs.append(np.abs(mine - np.asarray(msg.action, np.float32)))
    if not diffs:
        raise BagError(f"{bag}: no recorded observation/action/context triple to compare")
    d = np.stack(diffs)
    return PolicyReplayReport(len(d), float(d.mean()), float(d.max()),
                              float((d.max(1) <= 1e-5).mean()))

"""QoS profiles, topic names, message types and the CDR string codec shared by the lexpol nodes
and tools."""

import importlib

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Contexts are latched: a node that starts later still receives the current task.
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL,
                     reliability=ReliabilityPolicy.RELIABLE)
# Observations and actions: reliable, a small queue (lockstep never has more than one in flight).
STREAM = QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST,
                    reliability=ReliabilityPolicy.RELIABLE)

# Topic names are relative: they resolve under the node's namespace (`lexpol up --namespace arm1`
# puts the whole graph under /arm1; without one they are /task_description, ...).
TOPIC_TASK = "task_description"
TOPIC_CONTEXT = "task_context"
TOPIC_OBSERVATION = "observation"
TOPIC_ACTION = "gated_action"
TOPIC_JOINTS = "joint_states"
TOPIC_IMAGE = "camera/image"
TOPIC_EPISODE = "episode_summary"
TOPIC_TF = "tf"
"""world -> hand, object(s), goal per observation (tf2_msgs/TFMessage); ``/tf`` in the root
namespace, like every graph topic ``/NS/tf`` under one (remap a tf2 listener's /tf to it)."""
TOPIC_TF_STATIC = "tf_static"
"""world -> camera -> camera_optical, latched, sent again when the scene changes."""
TOPIC_CAMERA_INFO = "camera/camera_info"
TOPIC_CLOCK = "clock"
"""The simulator's sim time (rosgraph_msgs/Clock): ``/clock`` in the root namespace; a graph
under a namespace remaps its nodes' ``/clock`` to ``/NS/clock``."""
TOPIC_DIAGNOSTICS = "diagnostics"
"""The simulator's control-loop health (diagnostic_msgs/DiagnosticArray, 1 Hz): ``/diagnostics``
in the root namespace, where diagnostic_aggregator and rqt_robot_monitor look for it."""
LOOP_STATUS = "control loop"
"""The simulator's status in each /diagnostics report is named ``"<node>: control loop"``."""


def loop_figures(msg) -> list[tuple[object, dict[str, float]]]:
    """The control-loop statuses of a /diagnostics message (DiagnosticArray) with their numeric
    values (steps_per_s, round_trip_p99_ms, ...): ``[(status, {key: value}), ...]``."""
    return [(s, {kv.key: float(kv.value) for kv in s.values}) for s in msg.status
            if s.name.endswith(f": {LOOP_STATUS}")]


# /clock as the ROS time source subscribes to it (best effort would lose ticks: keep reliable).
CLOCK_QOS = QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST,
                       reliability=ReliabilityPolicy.RELIABLE)

# tf2's own profiles: /tf reliable with a deep queue, /tf_static latched.
TF_QOS = QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                    reliability=ReliabilityPolicy.RELIABLE)
TF_STATIC_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL,
                           reliability=ReliabilityPolicy.RELIABLE)

# The graph's topics (relative names): ROS type name and whether the topic is latched.
GRAPH_TOPICS = {
    TOPIC_TASK: ("std_msgs/msg/String", False),
    TOPIC_CONTEXT: ("lexpol_msgs/msg/TaskContext", True),
    TOPIC_OBSERVATION: ("lexpol_msgs/msg/Observation", False),
    TOPIC_ACTION: ("lexpol_msgs/msg/GatedAction", False),
    TOPIC_JOINTS: ("sensor_msgs/msg/JointState", False),
    TOPIC_IMAGE: ("sensor_msgs/msg/Image", False),
    TOPIC_CAMERA_INFO: ("sensor_msgs/msg/CameraInfo", False),
    TOPIC_TF: ("tf2_msgs/msg/TFMessage", False),
    TOPIC_TF_STATIC: ("tf2_msgs/msg/TFMessage", True),
    TOPIC_EPISODE: ("lexpol_msgs/msg/EpisodeSummary", True),
    TOPIC_DIAGNOSTICS: ("diagnostic_msgs/msg/DiagnosticArray", False),
}


def rosbag2_qos(profile: QoSProfile) -> dict:
    """A QoS profile as rosbag2 writes it into ``offered_qos_profiles``."""
    def duration(d) -> dict:
        return {"sec": d.nanoseconds // 10**9, "nsec": d.nanoseconds % 10**9}

    return {"history": profile.history.name.lower(), "depth": profile.depth,
            "reliability": profile.reliability.name.lower(),
            "durability": profile.durability.name.lower(), "deadline": duration(profile.deadline),
            "lifespan": duration(profile.lifespan), "liveliness": profile.liveliness.name.lower(),
            "liveliness_lease_duration": duration(profile.liveliness_lease_duration),
            "avoid_ros_namespace_conventions": profile.avoid_ros_namespace_conventions}


def message_class(type_name: str):
    """The Python class of a ROS message type ``pkg/msg/Type``."""
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def serialize_string(payload: bytes) -> bytes:
    """``payload`` as a CDR-serialized std_msgs/String, bytes as given (even if not UTF-8)."""
    data = payload + b"\0"
    return b"\x00\x01\x00\x00" + len(data).to_bytes(4, "little") + data


def deserialize_string(raw: bytes) -> bytes:
    """The payload bytes of a CDR-serialized std_msgs/String (4-byte header, u32 length)."""
    n = int.from_bytes(raw[4:8], "little")
    return raw[8:8 + n].rstrip(b"\0")


def in_namespace(topic: str, namespace: str = "") -> str:
    """The full name of the graph topic ``topic`` (relative) in ``namespace`` ('' or '/': none)."""
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    return f"{ns}/{topic}"


def graph_topic(full_name: str) -> str | None:
    """The graph topic (relative name) that the full name ``full_name`` ends with, if any."""
    for topic in sorted(GRAPH_TOPICS, key=len, reverse=True):
        if full_name == f"/{topic}" or full_name.endswith(f"/{topic}"):
            return topic
    return None

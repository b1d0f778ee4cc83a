"""QoS profiles shared by the lexpol nodes and tools."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Contexts are latched: a node that starts later still receives the current task.
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL,
                     reliability=ReliabilityPolicy.RELIABLE)
# Observations and actions: reliable, a small queue (lockstep never has more than one in flight).
STREAM = QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST,
                    reliability=ReliabilityPolicy.RELIABLE)

TOPIC_TASK = "/task_description"
TOPIC_CONTEXT = "/task_context"
TOPIC_OBSERVATION = "/observation"
TOPIC_ACTION = "/gated_action"
TOPIC_JOINTS = "/joint_states"
TOPIC_IMAGE = "/camera/image"
TOPIC_EPISODE = "/episode_summary"

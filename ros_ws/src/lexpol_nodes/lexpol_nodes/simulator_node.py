"""Simulator node: a MetaWorld scene in MuJoCo, stepped by the gated actions it receives.

Publishes:  /observation (lexpol_msgs/Observation), /joint_states (sensor_msgs/JointState),
            /tf (world -> hand, object, object_2, goal; agent and goals in a T-maze, read from
            the observation, at tf_rate_hz), /tf_static (world -> camera -> camera_optical,
            latched),
            /camera/image and /camera/camera_info (sensor_msgs, when camera_enabled; frame
            camera_optical), /clock (rosgraph_msgs/Clock, sim time, at clock_rate_hz),
            /episode_summary (lexpol_msgs/EpisodeSummary: one per episode, also when a new
            context, a reset or a scene switch cuts it short; end_reason says which),
            /diagnostics (diagnostic_msgs/DiagnosticArray, once a second: the control loop's
            steps/s, observation-to-action round trip p50/p99/max and holds; WARN after a hold)
Subscribes: /gated_action (lexpol_msgs/GatedAction), /task_context (lexpol_msgs/TaskContext)
Services:   ~/reset_episode (lexpol_msgs/ResetEpisode), ~/set_scene (lexpol_msgs/SetScene)
Parameters: see their descriptors (`ros2 param describe /simulator <name>`); those marked
  live (follow_context, mode, rate_hz, action_timeout_s, camera_rate_hz, joint_state_rate_hz,
  tf_rate_hz, clock_rate_hz) take effect when set on the running node, the others are read-only.
"""

import time

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TransformStamped
from lexpol_msgs.msg import EpisodeSummary, GatedAction, Observation, TaskContext
from lexpol_msgs.srv import ResetEpisode, SetScene
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, JointState
from tf2_msgs.msg import TFMessage

from lexpol.catalogue import UnknownTaskError, load_catalogue
from lexpol.episodes import EpisodeRunner, LoopStats, StepRecord
from lexpol.frames import CAMERA_OPTICAL, Frame, scene_frames
from lexpol_nodes.params import declare
from lexpol_nodes.qos import (
    CLOCK_QOS,
    LATCHED,
    LOOP_STATUS,
    STREAM,
    TF_QOS,
    TF_STATIC_QOS,
    TOPIC_ACTION,
    TOPIC_CAMERA_INFO,
    TOPIC_CLOCK,
    TOPIC_CONTEXT,
    TOPIC_DIAGNOSTICS,
    TOPIC_EPISODE,
    TOPIC_IMAGE,
    TOPIC_JOINTS,
    TOPIC_OBSERVATION,
    TOPIC_TF,
    TOPIC_TF_STATIC,
)
from lexpol_nodes.runtime import run_node

MODES = ("lockstep", "fixed_rate")
# sensor: (parameter, default Hz, description, min, max); 0 Hz: with every observation
SENSOR_RATES = {
    "camera": ("camera_rate_hz", 10.0, "camera image rate (live)", 0.001, 1000.0),
    "joints": ("joint_state_rate_hz", 50.0, "/joint_states rate (0: with every observation) "
               "(live)", 0.0, 10_000.0),
    "tf": ("tf_rate_hz", 50.0, "/tf rate (0: with every observation) (live)", 0.0, 10_000.0),
    # every node with use_sim_time wakes for each /clock message: one per step cost a tenth of
    # the lockstep rate. Sim time still advances one control period per step; /clock carries
    # the latest step's time at most this often (Gazebo's /clock publish_rate is the same idea)
    "clock": ("clock_rate_hz", 100.0, "/clock messages per wall-clock second, each with the "
              "latest step's sim time (0: one per step) (live)", 0.0, 10_000.0),
}
SENSOR_OF_PARAM = {param: sensor for sensor, (param, *_) in SENSOR_RATES.items()}


def period(rate_hz: float) -> float:
    """Seconds between messages at ``rate_hz`` (0: no wait, with every observation)."""
    return 1.0 / rate_hz if rate_hz > 0 else 0.0


def camera_info(fx: float, fy: float, cx: float, cy: float, width: int,
                height: int) -> CameraInfo:
    """An ideal pinhole camera's CameraInfo (MuJoCo renders without distortion)."""
    return CameraInfo(width=width, height=height, distortion_model="plumb_bob", d=[0.0] * 5,
                      k=[fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
                      r=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                      p=[fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0])


def transform(frame: Frame, stamp: Time) -> TransformStamped:
    msg = TransformStamped()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, frame.parent, frame.child
    t, q = msg.transform.translation, msg.transform.rotation
    t.x, t.y, t.z = (float(v) for v in frame.translation)
    q.x, q.y, q.z, q.w = (float(v) for v in frame.rotation)
    return msg


class SimulatorNode(Node):
    fast_subscriptions = True  # spin on runtime.FastSubscriptionExecutor

    def __init__(self) -> None:
        super().__init__("simulator")
        task = declare(self, "task", "reach-v3", "initial scene (a catalogue task name)",
                       read_only=True)
        self.follow_context = declare(self, "follow_context", True, "switch the scene to each "
                                      "new context's resolved task and start an episode (live)")
        self.mode = declare(self, "mode", "lockstep", "lockstep: step when the action for the "
                            "current observation arrives; fixed_rate: step at rate_hz with the "
                            "latest action (live)", choices=MODES)
        self.rate_hz = declare(self, "rate_hz", 50.0, "steps per second in fixed_rate mode (live)",
                               minimum=0.001, maximum=10_000.0)
        self.action_timeout = declare(self, "action_timeout_s", 1.0, "without a fresh action "
                                      "for this long the arm holds and the observation is sent "
                                      "again (both modes) (live)", minimum=0.001,
                                      maximum=3600.0)
        # the sensor topics published with observations, each at most at its own rate
        self.sensor_period = {name: period(declare(self, param, default, doc, minimum=low,
                                                   maximum=high))
                              for name, (param, default, doc, low, high) in SENSOR_RATES.items()}
        self.sensor_last = dict.fromkeys(SENSOR_RATES, 0.0)
        fixed = dict(read_only=True)
        self.runner = EpisodeRunner(
            task,
            seed=declare(self, "seed", 0, "scene seed", minimum=0, **fixed),
            episode_steps=declare(self, "episode_steps", 150, "episode length", minimum=1,
                                  **fixed),
            terminate_on_success=declare(self, "terminate_on_success", True,
                                         "end an episode at its first success", **fixed),
            render=declare(self, "camera_enabled", False, "publish camera images", **fixed),
            camera=declare(self, "camera_name", "corner", "MetaWorld camera name", **fixed),
            width=declare(self, "camera_width", 128, "image width", minimum=16, maximum=4096,
                          **fixed),
            height=declare(self, "camera_height", 128, "image height", minimum=16,
                           maximum=4096, **fixed))
        self.instruction, self.context_revision = "", 0
        self.episode_context = ("", 0)  # (instruction, revision) the running episode started with
        self.latest_action = np.zeros(self.runner.act_dim)
        self.last_publish = 0.0
        self.last_action_time = -float("inf")

        # Sim time: the simulator is the graph's clock. It advances one control period per step
        # (12.5 ms in MetaWorld) and stands still while the arm holds; every stamp it writes is
        # this time, and the other nodes follow it on /clock (at clock_rate_hz) with
        # use_sim_time (lexpol up).
        self.sim_time_ns = 0
        self.clock_pub = self.create_publisher(Clock, TOPIC_CLOCK, CLOCK_QOS)
        self.obs_pub = self.create_publisher(Observation, TOPIC_OBSERVATION, STREAM)
        self.joint_pub = self.create_publisher(JointState, TOPIC_JOINTS, STREAM)
        self.image_pub = self.create_publisher(Image, TOPIC_IMAGE, STREAM)
        self.camera_info_pub = self.create_publisher(CameraInfo, TOPIC_CAMERA_INFO, STREAM)
        self.tf_pub = self.create_publisher(TFMessage, TOPIC_TF, TF_QOS)
        self.tf_static_pub = self.create_publisher(TFMessage, TOPIC_TF_STATIC, TF_STATIC_QOS)
        self.static_scene = ""  # the scene whose static frames were last sent
        self.episode_pub = self.create_publisher(EpisodeSummary, TOPIC_EPISODE, LATCHED)
        self.loop = LoopStats(time.perf_counter())
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, TOPIC_DIAGNOSTICS, STREAM)
        self.create_timer(1.0, self.on_diagnostics)
        self.create_subscription(GatedAction, TOPIC_ACTION, self.on_action, STREAM)
        self.create_subscription(TaskContext, TOPIC_CONTEXT, self.on_context, LATCHED)
        self.create_service(ResetEpisode, "~/reset_episode", self.on_reset)
        self.create_service(SetScene, "~/set_scene", self.on_set_scene)
        self.timer = None
        self.start_timer()
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.start_episode()

    def start_timer(self) -> None:
        """The fixed-rate stepper or the lockstep watchdog, for the current mode and rates."""
        if self.timer is not None:
            self.destroy_timer(self.timer)
        if self.mode == "fixed_rate":
            self.timer = self.create_timer(1.0 / self.rate_hz, self.on_tick)
        else:
            self.timer = self.create_timer(min(0.1, self.action_timeout / 2), self.on_watchdog)

    def on_set_parameters(self, params) -> SetParametersResult:
        """Live changes (ranges and read-only are enforced by rclpy from the descriptors)."""
        for param in params:
            if param.name == "mode" and param.value not in MODES:
                return SetParametersResult(successful=False,
                                           reason=f"mode must be one of {list(MODES)}")
        for param in params:
            if param.name == "mode":
                self.mode = param.value
            elif param.name == "rate_hz":
                self.rate_hz = param.value
            elif param.name == "action_timeout_s":
                self.action_timeout = param.value
            elif param.name == "follow_context":
                self.follow_context = param.value
            elif param.name in SENSOR_OF_PARAM:
                self.sensor_period[SENSOR_OF_PARAM[param.name]] = period(param.value)
        if {p.name for p in params} & {"mode", "rate_hz", "action_timeout_s"}:
            self.start_timer()
            self.get_logger().info(f"mode {self.mode}, rate_hz {self.rate_hz}, "
                                   f"action_timeout_s {self.action_timeout}")
        return SetParametersResult(successful=True)

    # --- episodes -------------------------------------------------------------------------
    def start_episode(self, task: str | None = None, seed: int | None = None,
                      reason: str = EpisodeSummary.END_DONE) -> StepRecord:
        """Start the next episode; one still running is summarised first, as cut short by
        ``reason``. Raises UnknownTaskError for an unknown ``task`` (the episode runs on)."""
        if task:
            load_catalogue().task(task)
        if self.runner.episode_id and not self.runner.last.done and self.runner.last.step > 0:
            self.summarise(self.runner.last, reason)
        rec = self.runner.reset(task, seed)
        self.episode_context = (self.instruction, self.context_revision)
        if len(self.latest_action) != self.runner.act_dim:  # a scene of another kind
            self.latest_action = np.zeros(self.runner.act_dim)
        self.get_logger().info(f"episode {rec.episode_id}: {rec.task}")
        if rec.task != self.static_scene and self.runner.render_opts:
            self.static_scene = rec.task  # the camera's pose and intrinsics, once per scene
            self.tf_static_pub.publish(TFMessage(transforms=[
                transform(f, self.sim_stamp()) for f in self.runner.camera_frames()]))
            self.camera_info = camera_info(*self.runner.camera_intrinsics(),
                                           *self.runner.image_size)
        self.publish(rec)
        return rec

    def sim_stamp(self) -> Time:
        return Time(sec=self.sim_time_ns // 10**9, nanosec=self.sim_time_ns % 10**9)

    def publish(self, rec: StepRecord) -> None:
        now = self.sim_stamp()
        msg = Observation(task=rec.task, episode_id=rec.episode_id, step=rec.step,
                          state=rec.state, reward=rec.reward, success=rec.success,
                          done=rec.done)
        msg.header.stamp, msg.header.frame_id = now, "world"
        wall = time.monotonic()
        if self.sensor_due("clock", wall):  # before the observation: no stamp ahead of /clock
            self.clock_pub.publish(Clock(clock=now))
        self.loop.sent((rec.episode_id, rec.step), time.perf_counter())
        self.obs_pub.publish(msg)
        self.last_publish = wall
        if self.sensor_due("tf", wall):
            self.tf_pub.publish(TFMessage(transforms=[
                transform(f, now) for f in scene_frames(rec.task, rec.state)]))
        if self.sensor_due("joints", wall):
            names, pos, vel = self.runner.joint_state()
            joints = JointState(name=names, position=pos, velocity=vel)
            joints.header.stamp = now
            self.joint_pub.publish(joints)
        if self.runner.render_opts and self.sensor_due("camera", wall):
            rgb = self.runner.render()
            img = Image(height=rgb.shape[0], width=rgb.shape[1], encoding="rgb8",
                        step=rgb.shape[1] * 3, data=rgb.tobytes())
            img.header.stamp, img.header.frame_id = now, CAMERA_OPTICAL
            self.image_pub.publish(img)
            self.camera_info.header = img.header
            self.camera_info_pub.publish(self.camera_info)

    def sensor_due(self, sensor: str, wall: float) -> bool:
        """Whether ``sensor`` is due at wall time ``wall`` (and, if so, it counts as sent)."""
        if wall - self.sensor_last[sensor] < self.sensor_period[sensor]:
            return False
        self.sensor_last[sensor] = wall
        return True

    def advance(self, action: np.ndarray) -> None:
        rec = self.runner.step(action)
        self.sim_time_ns += round(self.runner.control_period * 1e9)
        self.publish(rec)
        if rec.done:
            self.summarise(rec, EpisodeSummary.END_DONE)
            self.start_episode()

    def summarise(self, rec: StepRecord, reason: str) -> None:
        instruction, revision = self.episode_context
        summary = EpisodeSummary(episode_id=rec.episode_id, task=rec.task, steps=rec.step,
                                 success=rec.episode_success, total_reward=rec.total_reward,
                                 instruction=instruction, context_revision=revision,
                                 end_reason=reason)
        summary.header.stamp = self.sim_stamp()
        self.episode_pub.publish(summary)
        self.get_logger().info(f"episode {rec.episode_id} ({rec.task}) ended after {rec.step} "
                               f"steps ({reason}): success={rec.episode_success}")

    # --- callbacks ------------------------------------------------------------------------
    def on_action(self, msg: GatedAction) -> None:
        last = self.runner.last
        if not msg.hold:
            self.loop.answered((msg.episode_id, msg.step), time.perf_counter())
        if not msg.hold and len(msg.action) == self.runner.act_dim:
            self.latest_action = np.asarray(msg.action, dtype=np.float64)
            self.last_action_time = time.monotonic()
        if self.mode != "lockstep" or msg.hold:
            return  # a hold: the arm stays; the watchdog republishes the observation
        if (msg.episode_id, msg.step) != (last.episode_id, last.step):
            return  # a stale answer to an earlier observation
        self.advance(self.latest_action)

    def on_tick(self) -> None:
        if time.monotonic() - self.last_action_time > self.action_timeout:
            self.on_watchdog()  # no fresh action (the gate is gone or holds): the arm holds
            return
        self.advance(self.latest_action)

    def on_watchdog(self) -> None:
        if time.monotonic() - self.last_publish >= self.action_timeout:
            self.loop.held()
            self.publish(self.runner.last)  # no action in time: hold the arm, ask again

    def on_diagnostics(self) -> None:
        figures = self.loop.report(time.perf_counter())
        warn, message = LoopStats.summary(figures)
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if warn else DiagnosticStatus.OK,
            name=f"{self.get_fully_qualified_name()}: {LOOP_STATUS}",
            message=message, hardware_id=self.runner.task,
            values=[KeyValue(key=k, value=f"{v:.3f}") for k, v in figures.items()])
        out = DiagnosticArray(status=[status])
        out.header.stamp = self.sim_stamp()
        self.diagnostics_pub.publish(out)

    def on_context(self, msg: TaskContext) -> None:
        self.instruction, self.context_revision = msg.text, msg.revision
        if self.follow_context and msg.resolved_task:
            try:
                self.start_episode(msg.resolved_task, reason=EpisodeSummary.END_CONTEXT)
            except UnknownTaskError as e:
                self.get_logger().error(f"context {msg.revision}: {e}")

    def on_reset(self, request, response):
        try:
            rec = self.start_episode(request.task or None,
                                     None if request.seed < 0 else request.seed,
                                     reason=EpisodeSummary.END_RESET)
        except UnknownTaskError as e:
            response.ok, response.message = False, str(e)
            return response
        response.ok, response.message, response.episode_id = True, "reset", rec.episode_id
        return response

    def on_set_scene(self, request, response):
        try:
            self.start_episode(request.task, reason=EpisodeSummary.END_SCENE)
        except UnknownTaskError as e:
            response.ok, response.message = False, str(e)
            return response
        response.ok, response.message = True, f"scene {request.task}"
        return response


def main(args=None) -> None:
    run_node(SimulatorNode, cleanup=lambda node: node.runner.close(), args=args)


if __name__ == "__main__":
    main()

"""Gating-policy node: answers every observation with a gated action from a policy bundle.

Subscribes: /observation (lexpol_msgs/Observation), /task_context (lexpol_msgs/TaskContext)
Publishes:  /gated_action (lexpol_msgs/GatedAction)
Services:   ~/load_bundle (lexpol_msgs/LoadBundle)
Parameters: bundle (str, required: policy bundle directory),
            obs_dim (int, 39) and act_dim (int, 4): the scene's sizes (the T-maze: 3 and 2),
            allow_code_experts (bool, false: bundles whose experts are code are refused);
            see their descriptors (``ros2 param describe /gating_policy <name>``)
A new context takes effect at the next observation. No context yet, a context from another
encoder, a NaN observation, or code experts that raise: the answer is a hold (zero action,
hold=true), with an error logged. A bundle that does not fit refuses to load, naming the mismatch.
"""

import numpy as np
from lexpol_msgs.msg import GatedAction, Observation, TaskContext
from lexpol_msgs.srv import LoadBundle
from rclpy.node import Node

from lexpol.bundle import BundleError, GatedPolicy, load_bundle
from lexpol.spaces import ACT_DIM, OBS_DIM, InvalidObservationError
from lexpol_nodes.params import declare
from lexpol_nodes.qos import LATCHED, STREAM, TOPIC_ACTION, TOPIC_CONTEXT, TOPIC_OBSERVATION
from lexpol_nodes.runtime import run_node


class GatingPolicyNode(Node):
    fast_subscriptions = True  # spin on runtime.FastSubscriptionExecutor

    def __init__(self) -> None:
        super().__init__("gating_policy")
        fixed = dict(read_only=True)
        path = declare(self, "bundle", "", "policy bundle: a directory or a committed bundle's "
                       "name (~/load_bundle replaces it)", **fixed)
        self.obs_dim = declare(self, "obs_dim", OBS_DIM, "observation size of the scene",
                               minimum=1, maximum=100_000, **fixed)
        self.act_dim = declare(self, "act_dim", ACT_DIM, "action size of the scene", minimum=1,
                               maximum=10_000, **fixed)
        self.allow_code = declare(self, "allow_code_experts", False, "load bundles whose "
                                  "experts are code (torchscript, python): only bundles you "
                                  "trust", **fixed)
        self.policy: GatedPolicy | None = None
        self.task_context: TaskContext | None = None
        self.embedding: np.ndarray | None = None
        self.weights: np.ndarray | None = None  # cached for context-only gates
        if path:
            ok, message = self._load(path)
            if not ok:
                raise SystemExit(message)
        else:
            self.get_logger().error("no bundle parameter: every answer is a hold until "
                                    "~/load_bundle is called")
        self.pub = self.create_publisher(GatedAction, TOPIC_ACTION, STREAM)
        self.create_subscription(TaskContext, TOPIC_CONTEXT, self.on_context, LATCHED)
        self.create_subscription(Observation, TOPIC_OBSERVATION, self.on_observation, STREAM)
        self.create_service(LoadBundle, "~/load_bundle", self.on_load_bundle)

    def _load(self, path: str) -> tuple[bool, str]:
        try:
            policy = load_bundle(path, obs_dim=self.obs_dim, act_dim=self.act_dim,
                                 allow_code=self.allow_code)
        except BundleError as e:
            self.get_logger().error(f"refused bundle: {e}")
            return False, str(e)
        self.policy = policy
        message = (f"loaded {path}: {policy.experts.k} experts ({', '.join(policy.expert_names)})"
                   f", encoder {policy.encoder_id}")
        self.get_logger().info(message)
        if self.task_context is not None:
            self.on_context(self.task_context)  # re-check the context against the new bundle
        return True, message

    def on_load_bundle(self, request, response):
        response.ok, response.message = self._load(request.path)
        return response

    def on_context(self, msg: TaskContext) -> None:
        self.task_context, self.embedding, self.weights = msg, None, None
        if self.policy is None:
            return
        want_id, want_dim = self.policy.encoder_id, self.policy.gate.ctx_dim
        if msg.encoder_id != want_id or len(msg.embedding) != want_dim:
            self.get_logger().error(
                f"context {msg.revision} is from encoder {msg.encoder_id!r} "
                f"({len(msg.embedding)}-d); the bundle needs {want_id!r} ({want_dim}-d): holding")
            return
        self.embedding = np.asarray(msg.embedding, dtype=np.float32)
        if not self.policy.gate.state_dim:
            self.weights = self.policy.gate_weights(self.embedding)

    def on_observation(self, obs: Observation) -> None:
        out = GatedAction(observation_stamp=obs.header.stamp, episode_id=obs.episode_id,
                          step=obs.step, hold=True, action=[0.0] * self.act_dim)
        if self.policy is not None:
            out.expert_names = list(self.policy.expert_names)
        if self.policy is not None and self.embedding is not None:
            try:
                answer = self.policy.act(np.frombuffer(obs.state, dtype=np.float32)[None],
                                         self.embedding, self.weights)
            except InvalidObservationError as e:
                self.get_logger().error(f"observation {obs.episode_id}/{obs.step}: {e}; holding")
            except Exception as e:  # code experts are a user's: their failure is a hold
                self.get_logger().error(f"observation {obs.episode_id}/{obs.step}: the policy "
                                        f"raised {type(e).__name__}: {e}; holding")
            else:
                out.hold = False
                out.action = answer.action[0].astype(np.float32)
                out.expert_actions = answer.expert_actions[:, 0].astype(np.float32).ravel()
                out.gate_weights = answer.weights[0].astype(np.float32)
                out.context_revision = self.task_context.revision
        out.header.stamp = obs.header.stamp  # data derived from a message carries its time
        self.pub.publish(out)


def main(args=None) -> None:
    run_node(GatingPolicyNode, args=args)


if __name__ == "__main__":
    main()

"""External policy node: your own policy in the lexpol graph, as a plain Python function.

The lockstep contract, which any policy in place of the gating node keeps:
- subscribe ``observation`` (lexpol_msgs/Observation);
- answer each with one ``gated_action`` (lexpol_msgs/GatedAction) carrying the same
  ``episode_id`` and ``step`` and ``action`` (act_dim floats, clipped to [-1, 1]); or with
  ``hold: true``, and the arm stays (the simulator sends the observation again after
  ``action_timeout_s``);
- an answer with another (episode_id, step) is stale and ignored.

Parameter ``policy`` names the function as ``module:function``; it is called as
``function(task: str, state: np.ndarray) -> action`` (see Observation.msg for the state's
layout). An exception or a wrong-sized or non-finite action is logged and answered with a hold,
so the graph keeps running. The default, :func:`scripted_controller`, drives each scene with
MetaWorld's own scripted controller for it.
"""

from __future__ import annotations

import importlib

import numpy as np
from lexpol_msgs.msg import GatedAction, Observation
from rclpy.node import Node

from lexpol_nodes.params import declare
from lexpol_nodes.qos import STREAM, TOPIC_ACTION, TOPIC_OBSERVATION
from lexpol_nodes.runtime import run_node

_controllers: dict = {}


def scripted_controller(task: str, state: np.ndarray) -> np.ndarray:
    """MetaWorld's scripted controller of ``task`` (the example policy)."""
    from lexpol.experts import ScriptedExperts

    if task not in _controllers:
        _controllers[task] = ScriptedExperts([task])
    return _controllers[task].actions(state[None])[0, 0]


def load_function(spec: str):
    """The callable named ``module:function``."""
    module, sep, name = spec.partition(":")
    if not sep or not module or not name:
        raise SystemExit(f"policy must be 'module:function', not {spec!r}")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        raise SystemExit(f"policy {spec!r} cannot be loaded: {e}") from None


class ExternalPolicyNode(Node):
    def __init__(self) -> None:
        super().__init__("external_policy")
        spec = declare(self, "policy", "lexpol_nodes.external_policy_node:scripted_controller",
                       "the policy function, module:function, called as f(task, state) -> "
                       "action", read_only=True)
        self.act_dim = declare(self, "act_dim", 4, "action size", minimum=1, read_only=True)
        self.policy = load_function(spec)
        self.pub = self.create_publisher(GatedAction, TOPIC_ACTION, STREAM)
        self.create_subscription(Observation, TOPIC_OBSERVATION, self.on_observation, STREAM)
        self.get_logger().info(f"serving {spec}")

    def on_observation(self, obs: Observation) -> None:
        out = GatedAction(observation_stamp=obs.header.stamp, episode_id=obs.episode_id,
                          step=obs.step, hold=True, action=[0.0] * self.act_dim)
        try:
            action = np.asarray(self.policy(obs.task, np.asarray(obs.state, dtype=np.float64)),
                                dtype=np.float32).ravel()
            if action.shape != (self.act_dim,) or not np.isfinite(action).all():
                raise ValueError(f"expected {self.act_dim} finite numbers, got {action!r}")
        except Exception as e:  # the user's code: log, hold, keep serving
            self.get_logger().error(f"policy failed on {obs.episode_id}/{obs.step}: "
                                    f"{type(e).__name__}: {e}; holding")
        else:
            out.hold, out.action = False, action.clip(-1.0, 1.0)
        out.header.stamp = obs.header.stamp  # data derived from a message carries its time
        self.pub.publish(out)


def main(args=None) -> None:
    run_node(ExternalPolicyNode, args=args)


if __name__ == "__main__":
    main()

"""Does a T-maze SAC expert stay up once it has learned? Setting 1's red expert under variants
of the SAC options, on one seed: the blue expert is trained first exactly as ``lexpol tmaze``
trains it (so the red one starts from the same random state as in that command), then the red
one for ``--red-steps`` steps with each variant's options.

Prints each variant's red success curve (20 evaluation episodes every ``eval_every`` steps) and
the lowest success after the first 1.0. The variants:
- ``alpha_lr=3e-4``: SAC's usual temperature learning rate (the T-maze's before it was 3e-5);
- ``default``: the committed TMazeConfig (``alpha_lr`` 3e-5: the temperature adapts 10x slower);
- with ``alpha_lr`` 3e-4, as measured before 3e-5 became the default:
  ``target_entropy=-4`` (the temperature aims at a lower entropy), ``critic_lr=1e-4`` (the
  critics learn 3x slower), ``reward_scale=0.1`` (rewards 10x smaller), ``tau=0.002`` (slower
  target critics).
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np
import torch

from lexpol.encoder import TextEncoder
from lexpol.sac import SAC
from lexpol.tmaze import TMazeConfig, _sac_config, _train
from lexpol.tmaze_env import ACT_DIM, OBS_DIM, TASK_TEXTS

VARIANTS = {
    "alpha_lr=3e-4": {"alpha_lr": 3e-4},
    "default": {},
    "target_entropy=-4": {"alpha_lr": 3e-4, "sac": {"target_entropy": -4.0}},
    "critic_lr=1e-4": {"alpha_lr": 3e-4, "sac": {"critic_lr": 1e-4}},
    "reward_scale=0.1": {"alpha_lr": 3e-4, "reward_scale": 0.1},
    "tau=0.002": {"alpha_lr": 3e-4, "sac": {"tau": 0.002}},
}


def red_curve(base: TMazeConfig, variant: TMazeConfig, red_steps: int
              ) -> list[tuple[int, float]]:
    """The red expert's curve: blue trained with ``base`` (as :func:`lexpol.tmaze.run_experiment`
    does), then red with ``variant`` for ``red_steps`` steps."""
    torch.manual_seed(base.seed)
    rng = np.random.default_rng(base.seed)
    encoder = TextEncoder(base.encoder)
    for task, cfg, steps in (("blue", base, base.expert_steps), ("red", variant, red_steps)):
        ctx = torch.as_tensor(encoder.encode(TASK_TEXTS[task]))[None]
        agent = SAC(_sac_config(cfg, num_experts=1), ctx, obs_dim=OBS_DIM, act_dim=ACT_DIM)
        curve, _ = _train(agent, task, steps, cfg, task, rng, agent.actor.experts)
    return curve


def after_first_success(curve: list[tuple[int, float]]) -> float:
    """The lowest success at or after the first evaluation at 1.0 (NaN: never reached 1.0)."""
    scores = [s for _, s in curve]
    return min(scores[scores.index(1.0):]) if 1.0 in scores else float("nan")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--red-steps", type=int, default=12_000)
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    args = p.parse_args()
    torch.set_num_threads(1)
    base = TMazeConfig(seed=args.seed)
    print(f"red expert, seed {args.seed}: success every {base.eval_every} steps", flush=True)
    for name in args.variants:
        curve = red_curve(base, replace(base, **VARIANTS[name]), args.red_steps)
        print(f"{name:20s} " + " ".join(f"{s:.2f}" for _, s in curve)
              + f"   lowest after the first 1.0: {after_first_success(curve):.2f}", flush=True)


if __name__ == "__main__":
    main()

"""Refit the gate of a finished ``exploration: ucb`` gate run with another config's gate and fit
(``lexpol.gate_training.refit_gate``), evaluate it as the trainer does (its evaluation env seed,
``eval_episodes`` per task, canonical descriptions) and write the bundle:

    python scripts/refit_gate.py training/lexpol/configs/mt50-scripted-gate.yaml \\
        training/results/mt50-scripted-gate/bandit.csv --bundle training/bundles/mt50-scripted-gate

The statistics are a finished run's checkpoint.pt or the bandit.csv it wrote (the committed one
above reproduces the committed bundle from a fresh clone). The bandit picks its experts without
the gate, so a run trained with the config from the start reaches the same statistics; this saves
the episodes."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from lexpol.bundle import save_bundle
from lexpol.catalogue import load_catalogue
from lexpol.config import load_config
from lexpol.encoder import TextEncoder
from lexpol.envs import make_vector_env
from lexpol.evaluation import evaluate
from lexpol.gate_training import GateTrainConfig, refit_gate


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("config", help="gate config whose gate_hidden, fit and texts to use")
    p.add_argument("statistics", help="checkpoint.pt or bandit.csv of a finished ucb run on the "
                   "same tasks")
    p.add_argument("--bundle", required=True, help="where to write the refit bundle")
    args = p.parse_args()
    cfg = load_config(GateTrainConfig, args.config)
    policy = refit_gate(cfg, args.statistics)
    catalogue = load_catalogue()
    ctx = TextEncoder(policy.encoder_id).encode([catalogue.task(t).description
                                                 for t in policy.tasks])
    envs = make_vector_env(cfg.benchmark, seed=cfg.seed + 1000, episode_steps=cfg.episode_steps,
                           terminate_on_success=True)
    result = evaluate(lambda o: policy.act(o, ctx).action, envs, cfg.eval_episodes)
    envs.close()
    save_bundle(policy, args.bundle)
    summary = {"mean_success": result.mean, "per_task": result.per_task,
               "env_seed": cfg.seed + 1000, "episodes_per_task": cfg.eval_episodes,
               "refit_from": args.statistics}
    (Path(args.bundle) / "refit.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"refit gate: mean success {result.mean:.3f} on the canonical descriptions (env seed "
          f"{cfg.seed + 1000}, {cfg.eval_episodes} episodes per task); bundle {args.bundle}")


if __name__ == "__main__":
    main()

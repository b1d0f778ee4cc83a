"""Does bf16 autocast learn the same as fp32? Trains LEXPOL-SAC twice on one task, same seed.

Prints both learning curves (mean success of periodic evaluations and the training episodes'
mean return), the wall time of each and the fp32/bf16 time ratio. Writes
``runs/check-bf16/curves.png``. One run in one process, sequentially: fp32 first, then bf16.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from lexpol.evaluation import LearningCurve, plot_curves
from lexpol.sac import SACConfig, train_sac


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--task", default="reach-v3")
    p.add_argument("--steps", type=int, default=15_000, help="env steps per run")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--eval-every", type=int, default=2500)
    p.add_argument("--out", default="runs/check-bf16")
    args = p.parse_args()
    curves, returns, minutes = {}, {}, {}
    for bf16 in (False, True):
        label = "bf16" if bf16 else "fp32"
        cfg = SACConfig(benchmark=args.task, total_steps=args.steps, eval_every=args.eval_every,
                        checkpoint_every=args.steps, bf16=bf16, seed=args.seed, device="cpu",
                        out_dir=f"{args.out}/{label}")
        t = time.monotonic()
        summary = train_sac(cfg)
        minutes[label] = (time.monotonic() - t) / 60
        curves[label] = LearningCurve.read_csv(f"{cfg.out_dir}/curve.csv")
        rows = Path(f"{cfg.out_dir}/returns.csv").read_text().split()
        returns[label] = [float(r.split(",")[1]) for r in rows]
        print(f"{label}: best mean success {summary['best_mean_success']:.2f}, "
              f"{minutes[label]:.1f} min")
    plot_curves({k: [v] for k, v in curves.items()}, f"{args.out}/curves.png")
    print("\n  step   success fp32 / bf16   mean training return fp32 / bf16")
    for i, step in enumerate(curves["fp32"].steps):
        s32, s16 = curves["fp32"].results[i].mean, curves["bf16"].results[i].mean
        print(f"{step:6d}   {s32:5.2f} / {s16:5.2f}"
              f"          {returns['fp32'][i]:8.1f} / {returns['bf16'][i]:8.1f}")
    print(f"\nwall time fp32/bf16 = {minutes['fp32'] / minutes['bf16']:.2f}x "
          f"(includes env stepping and evaluation)")


if __name__ == "__main__":
    main()

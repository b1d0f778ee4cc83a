"""Does bf16 autocast learn the same as fp32? An fp32 twin of an experiment's bf16 runs.

Runs (or resumes) one method's seeds of a bf16 experiment config again with ``bf16: false``, up
to ``--steps`` steps per task, as the experiment ``{name}-fp32-{steps}`` next to the original.
Then compares each run's best evaluation up to ``--steps`` with the bf16 runs' (those that have
got that far): mean +- stderr per precision, a two-sided Welch t-test, the mean training
return, and both curves in ``{out_dir}/{name}-fp32-{steps}/bf16_vs_fp32.png``. Progress lines
come from the experiment runner.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from lexpol.config import load_config
from lexpol.evaluation import compare_methods, mean_stderr, plot_curves
from lexpol.experiment import ExperimentConfig, run_experiment
from lexpol.results import collect_runs


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("config", help="experiment YAML whose runs use bf16 (e.g. configs/mt10-100k)")
    p.add_argument("--method", default="lexpol", help="the method to compare (default lexpol)")
    p.add_argument("--seeds", type=int, nargs="+", help="default: the config's for the method")
    p.add_argument("--steps", type=int, default=30_000, help="budget per task of the comparison")
    p.add_argument("--parallel", type=int, help="fp32 runs at once (default: the config's)")
    p.add_argument("--threads", type=int, help="torch threads per fp32 run (default: the config's)")
    p.add_argument("--bf16-runs", type=Path, help="experiment folder of the bf16 runs (default: "
                   "the config's out_dir/name; e.g. a committed training/results folder)")
    args = p.parse_args(argv)

    exp = load_config(ExperimentConfig, args.config)
    if not exp.sac.get("bf16"):
        raise SystemExit(f"{args.config}: its runs are not bf16 (sac: bf16 is not true)")
    if args.method not in exp.methods:
        raise SystemExit(f"{args.config} has no method {args.method!r}: {list(exp.methods)}")
    seeds = tuple(args.seeds or exp.seeds_per_method.get(args.method, exp.seeds))
    twin = dataclasses.replace(
        exp, name=f"{exp.name}-fp32-{args.steps}", methods=(args.method,), seeds=seeds,
        seeds_per_method={}, total_steps=args.steps, sac={**exp.sac, "bf16": False},
        results_dir=None,
        parallel=args.parallel or exp.parallel, threads=args.threads or exp.threads)
    run_experiment(twin)

    sides = {"bf16": args.bf16_runs or exp.folder, "fp32": twin.folder}
    curves, scores, returns = {}, {}, {}
    for label, folder in sides.items():
        runs = [r for r in collect_runs(folder).get(args.method, []) if r.seed in seeds]
        short = [f"seed {r.seed} at {r.steps_done:,}" for r in runs if r.steps_done < args.steps]
        if short:
            print(f"{label}: left out, not at {args.steps:,} steps yet: {', '.join(short)}")
        runs = [r for r in runs if r.steps_done >= args.steps]
        curves[label] = [r.curve.up_to(args.steps) for r in runs]
        scores[label] = [c.best for c in curves[label]]
        returns[label] = [r.returns.get(args.steps, np.nan) for r in runs]

    print(f"\n{args.method}, {exp.benchmark}, best evaluation up to {args.steps:,} steps per task")
    print("precision  runs  best mean success    training return at the budget")
    for label in sides:
        mean, se = mean_stderr(scores[label]) if scores[label] else (np.nan, np.nan)
        print(f"{label:9s}  {len(scores[label]):4d}  {mean:.3f} +- {se:.3f}      "
              f"{np.nanmean(returns[label]) if returns[label] else np.nan:8.0f}"
              f"    per seed: {', '.join(f'{s:.2f}' for s in scores[label])}")
    if min(len(s) for s in scores.values()) > 1:
        row = compare_methods(scores, "fp32")[0]
        print(f"Welch t-test bf16 vs fp32: t = {row['t']:.2f}, p = {row['p']:.3f}")
    else:
        print("Welch t-test: n/a (fewer than 2 runs on a side)")
    png = twin.folder / "bf16_vs_fp32.png"
    plot_curves({k: v for k, v in curves.items() if v}, png, xlabel="steps per task")
    print(f"curves: {png}")


if __name__ == "__main__":
    main()

"""The paper's tables and learning curves from experiment folders (``lexpol results``).

A run's score is its best periodic evaluation (the protocol, :mod:`lexpol.evaluation`); a
method's score is the mean over its seeds with the standard error; each method is compared with
LEXPOL by a two-sided Welch t-test, Bonferroni-corrected over the methods compared. Runs still in
progress are included and marked with the steps they reached.
"""

from __future__ import annotations

import json
import math
import shutil
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from lexpol.config import load_config
from lexpol.evaluation import EvalResult, LearningCurve, compare_methods, mean_stderr, plot_curves
from lexpol.experiment import SINGLE_TASK
from lexpol.run_folder import RUN_FILES
from lexpol.sac import SACConfig

__all__ = ["LABELS", "RunResult", "collect_runs", "paper_results", "write_results"]

LABELS = {
    "lexpol": "LEXPOL",
    "lexpol_care": "LEXPOL + CARE",
    "care": "SAC + CARE",
    "amesac": "SAC + MoE (AMESAC-style)",
    "soft_modularization": "Soft Modularization",
    "film": "SAC + FiLM",
    "mtsac": "Multi-task SAC",
    SINGLE_TASK: "Single-task SAC (one per task)",
}
"""Table names of the methods, in the table's order."""


@dataclass
class RunResult:
    """What one run folder holds: its curve and how far it got."""

    method: str
    seed: int
    curve: LearningCurve
    total_steps: int
    benchmark: str
    folders: tuple[Path, ...]
    returns: dict[int, float]
    """Mean return of the training episodes that ended in each evaluation interval, by step."""
    tasks_missing: int = 0
    """single_sac: planned one-task runs without an evaluation yet (left out of the curve)."""

    @property
    def steps_done(self) -> int:
        return self.curve.steps[-1] if self.curve.steps else 0

    @property
    def complete(self) -> bool:
        return self.steps_done >= self.total_steps and not self.tasks_missing


def paper_results() -> dict:
    """The paper's rows: ``{benchmark: {steps: {method: (mean, stderr)}}}``."""
    text = resources.files("lexpol").joinpath("data/paper_results.yaml").read_text()
    return yaml.safe_load(text)


def _read_run(method: str, seed: int, folder: Path) -> RunResult | None:
    if not (folder / "curve.csv").is_file():
        return None
    cfg = load_config(SACConfig, folder / "config.yaml")
    returns: dict[int, float] = {}
    if (folder / "returns.csv").is_file():  # a resumed run may repeat a step: the last one counts
        for line in (folder / "returns.csv").read_text().split():
            step, value = line.split(",")
            returns[int(step)] = float(value)
    return RunResult(method, seed, LearningCurve.read_csv(folder / "curve.csv"), cfg.total_steps,
                     cfg.benchmark, (folder,), returns)


def _merge_single_task(seed: int, parts: list[RunResult], planned: int) -> RunResult:
    """One curve from one-task runs: at each step all of them evaluated, their per-task results."""
    steps = sorted(set.intersection(*(set(p.curve.steps) for p in parts)))
    curve = LearningCurve()
    for step in steps:
        per_task: dict[str, float] = {}
        for p in parts:
            per_task.update(p.curve.results[p.curve.steps.index(step)].per_task)
        curve.add(step, EvalResult(per_task))
    returns = {s: float(np.mean([p.returns.get(s, np.nan) for p in parts])) for s in steps}
    return RunResult(SINGLE_TASK, seed, curve, parts[0].total_steps, f"{planned} tasks",
                     tuple(f for p in parts for f in p.folders), returns, planned - len(parts))


def collect_runs(experiment: str | Path) -> dict[str, list[RunResult]]:
    """Every run with at least one evaluation under ``experiment``, by method, seeds in order."""
    root = Path(experiment)
    if not root.is_dir():
        raise FileNotFoundError(f"no experiment folder {root}")
    found: dict[str, list[RunResult]] = {}
    for method_dir in sorted(p for p in root.iterdir() if p.is_dir() and p.name in LABELS):
        for seed_dir in sorted(method_dir.glob("seed*"), key=lambda p: int(p.name[4:])):
            seed = int(seed_dir.name[4:])
            if method_dir.name == SINGLE_TASK:
                planned = [d for d in sorted(seed_dir.iterdir()) if (d / "config.yaml").is_file()]
                parts = [r for d in planned if (r := _read_run(SINGLE_TASK, seed, d)) is not None]
                if parts:
                    found.setdefault(SINGLE_TASK, []).append(
                        _merge_single_task(seed, parts, len(planned)))
            elif (run := _read_run(method_dir.name, seed, seed_dir)) is not None:
                found.setdefault(method_dir.name, []).append(run)
    if not found:
        raise FileNotFoundError(f"no run with a curve.csv under {root}")
    return {m: found[m] for m in LABELS if m in found}


def _fmt_p(row: dict | None) -> str:
    if row is None or math.isnan(row["p"]):
        return "n/a"
    return f"{row['p_bonferroni']:.3f}" + (" *" if row["significant"] else "")


def write_results(experiment: str | Path, out: str | Path | None = None) -> str:
    """Write ``table.md``, ``results.json`` and ``curves.png`` for ``experiment`` into ``out``.

    :param experiment: an experiment folder (``{out_dir}/{name}`` of ``lexpol experiment``).
    :param out: where to write (default: the experiment folder); the run files (config, curve,
        returns, summary; not checkpoints or logs) are copied there in the same layout, so the
        output can be committed and read again as an experiment folder.
    :returns: the markdown table.
    """
    root = Path(experiment)
    dest = Path(out) if out else root
    runs = collect_runs(root)
    first = next(iter(runs.values()))[0]
    benchmark, budget = first.benchmark, first.total_steps
    paper = paper_results().get(benchmark, {}).get(budget, {})
    # A method's score is over its complete runs once it has any; unfinished runs are then listed
    # apart, so runs at different budgets are never averaged together.
    scored = {m: [r for r in rs if r.complete] or rs for m, rs in runs.items()}
    scores = {m: [r.curve.best for r in rs] for m, rs in scored.items()}
    tests: dict[str, dict] = {}
    finished = {m: s for m, s in scores.items()
                if len(s) > 1 and all(r.complete for r in scored[m])}
    if "lexpol" in finished:
        tests = {row["method"]: row for row in compare_methods(finished, "lexpol")}

    lines = [f"# {root.name}: {benchmark}, {budget:,} steps per task", "",
             "Score: best mean success over the periodic evaluations of a run (the protocol), "
             "mean +- stderr over the method's complete runs (over its unfinished ones, marked, "
             "until one is complete). p: two-sided Welch t-test against LEXPOL over complete "
             "runs, Bonferroni-corrected (* below 0.05; n/a under 2 complete runs in either).", "",
             "| method | ours | seeds | steps reached | last evaluation | training return, "
             "last interval | paper, same budget | p vs LEXPOL | unfinished runs (not in the "
             "score) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    report: dict = {"benchmark": benchmark, "steps_per_task": budget, "methods": {}}
    for method, rs in scored.items():
        mean, se = mean_stderr(scores[method])
        n_scored = len(scores[method])
        score_txt = f"{mean:.3f} +- {se:.3f}" if n_scored > 1 else f"{mean:.3f} (one run)"
        last = [r.curve.results[-1].mean for r in rs]
        ret = [r.returns.get(r.steps_done, np.nan) for r in rs]
        reached = sorted({r.steps_done for r in rs})
        reached_txt = "/".join(f"{s:,}" for s in reached) + ("" if all(r.complete for r in rs)
                                                             else " (in progress)")
        missing = sum(r.tasks_missing for r in rs)
        if missing:
            reached_txt += f", {missing} one-task runs not evaluated yet"
        apart = ([r for r in runs[method] if not r.complete] if rs[0].complete else [])
        apart_txt = "; ".join(
            f"seed {r.seed}: {r.curve.best:.2f} by {r.steps_done:,}"
            + (f", {r.tasks_missing} one-task runs not evaluated yet" if r.tasks_missing else "")
            for r in apart) or "-"
        ref = paper.get(method)
        ref_txt = f"{ref[0]:.2f} +- {ref[1]:.3f}" if ref else "-"
        p_txt = "-" if method == "lexpol" else _fmt_p(tests.get(method))
        lines.append(f"| {LABELS[method]} | {score_txt} | {len(rs)} | {reached_txt} | "
                     f"{np.mean(last):.3f} | {np.mean(ret):.0f} | {ref_txt} | {p_txt} | "
                     f"{apart_txt} |")
        report["methods"][method] = {
            "mean": mean, "stderr": se if n_scored > 1 else None, "scores": scores[method],
            "seeds": [r.seed for r in rs],
            "steps_reached": [r.steps_done for r in rs], "complete": all(r.complete for r in rs),
            "last_evaluation": last, "training_return": ret, "paper": ref,
            "welch": tests.get(method),
            "unfinished": [{"seed": r.seed, "best": r.curve.best, "steps_reached": r.steps_done}
                           for r in apart]}

    tasks = list(first.curve.results[-1].per_task)
    lines += ["", "Success per task at each scored run's last evaluation (mean over seeds):", "",
              "| method | " + " | ".join(t.removesuffix("-v3") for t in tasks) + " |",
              "| --- |" + " --- |" * len(tasks)]
    for method, rs in scored.items():
        per_task = [np.mean([r.curve.results[-1].per_task.get(t, np.nan) for r in rs])
                    for t in tasks]
        lines.append(f"| {LABELS[method]} | " + " | ".join(f"{v:.2f}" for v in per_task) + " |")
        report["methods"][method]["last_per_task"] = dict(zip(tasks, per_task, strict=True))

    dest.mkdir(parents=True, exist_ok=True)
    if dest.resolve() != root.resolve():
        for rs in runs.values():
            for r in rs:
                for folder in r.folders:
                    target = dest / folder.relative_to(root)
                    target.mkdir(parents=True, exist_ok=True)
                    for name in RUN_FILES:
                        if (folder / name).is_file():
                            shutil.copy2(folder / name, target / name)
    plot_curves({f"{LABELS[m]}": [r.curve for r in rs] for m, rs in runs.items()},
                dest / "curves.png", xlabel="steps per task")
    lines += ["", "![learning curves](curves.png)", ""]
    table = "\n".join(lines)
    (dest / "table.md").write_text(table)
    (dest / "results.json").write_text(json.dumps(report, indent=2, default=float) + "\n")
    return table

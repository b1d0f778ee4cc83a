"""Evaluation by the paper's protocol, learning curves and significance tests.

Protocol (CARE / LEXPOL): evaluate periodically during training, 5 episodes per task; the score
of one evaluation is the mean success over tasks; a run's score is the best score over its
evaluations; a method's score is the mean of its runs' scores across seeds, with the standard
error. An episode succeeds when the task's success flag is raised at any step.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lexpol.envs import step_success, vector_task_names
from lexpol.plotting import grid_and_legend, saved_figure

__all__ = [
    "EvalResult",
    "LearningCurve",
    "compare_methods",
    "evaluate",
    "mean_stderr",
    "plot_curves",
]

ActFn = Callable[[np.ndarray], np.ndarray]
"""Maps observations ``(n_envs, obs_dim)`` to actions ``(n_envs, act_dim)``."""


@dataclass(frozen=True)
class EvalResult:
    """One evaluation: success rate per task and their mean."""

    per_task: dict[str, float]

    @property
    def mean(self) -> float:
        return float(np.mean(list(self.per_task.values())))


def evaluate(act: ActFn, envs, episodes: int = 5, reset_seed: int | None = None) -> EvalResult:
    """Run ``episodes`` episodes in every sub-env of ``envs`` with ``act``; success per task.

    :param act: the policy, called once per vector step.
    :param envs: a MetaWorld vector env (one task per sub-env).
    :param episodes: episodes per task (the protocol uses 5).
    :param reset_seed: seed for the initial reset (``None``: continue the env's RNG).
    """
    names = vector_task_names(envs)
    obs, _ = envs.reset(seed=reset_seed)
    wins = np.zeros(len(names))
    done_count = np.zeros(len(names), dtype=int)
    in_episode_success = np.zeros(len(names), dtype=bool)
    while (done_count < episodes).any():
        obs, _, term, trunc, infos = envs.step(act(obs))
        done = term | trunc
        in_episode_success |= step_success(infos, done)
        counting = done & (done_count < episodes)
        wins[counting] += in_episode_success[counting]
        done_count[done] += 1
        in_episode_success[done] = False
    return EvalResult({n: float(w / episodes) for n, w in zip(names, wins, strict=True)})


@dataclass
class LearningCurve:
    """Evaluations of one run over training, written as CSV and plotted."""

    steps: list[int] = field(default_factory=list)
    results: list[EvalResult] = field(default_factory=list)

    def add(self, step: int, result: EvalResult) -> None:
        self.steps.append(step)
        self.results.append(result)

    @property
    def best(self) -> float:
        """The protocol's score: the best mean success over evaluations."""
        return max((r.mean for r in self.results), default=float("nan"))

    def up_to(self, step: int) -> LearningCurve:
        """The evaluations at or before ``step`` (a run's curve at a smaller budget)."""
        kept = [(s, r) for s, r in zip(self.steps, self.results, strict=True) if s <= step]
        return LearningCurve([s for s, _ in kept], [r for _, r in kept])

    def write_csv(self, path: str | Path) -> None:
        tasks = list(self.results[0].per_task) if self.results else []
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["step", "mean_success", *tasks])
            for step, r in zip(self.steps, self.results, strict=True):
                w.writerow([step, f"{r.mean:.4f}", *(f"{r.per_task[t]:.4f}" for t in tasks)])

    @classmethod
    def read_csv(cls, path: str | Path) -> LearningCurve:
        curve = cls()
        with open(path) as f:
            for row in csv.DictReader(f):
                step = int(row.pop("step"))
                row.pop("mean_success")
                curve.add(step, EvalResult({k: float(v) for k, v in row.items()}))
        return curve


def mean_curve(runs: Sequence[LearningCurve]) -> tuple[np.ndarray, np.ndarray, int]:
    """Mean success over seeds at each evaluation step any seed reached.

    :returns: the steps, the mean over the seeds that reached each step, and how many leading
        steps every seed reached.
    """
    steps = np.array(max(runs, key=lambda r: len(r.steps)).steps)
    mu = np.array([np.mean([r.results[i].mean for r in runs if len(r.results) > i])
                   for i in range(len(steps))])
    return steps, mu, min(len(r.steps) for r in runs)


def plot_curves(
    curves: dict[str, Sequence[LearningCurve]], path: str | Path, xlabel: str = "step"
) -> None:
    """Mean success vs. training step, one line per method (mean over seeds, stderr band).

    The line is solid over the steps every seed reached. Where only some seeds went further
    (a run still training), it goes on dashed as the mean of the seeds that reached each step.
    """
    with saved_figure(path) as (_, ax):
        for label, runs in curves.items():
            steps, mu, n = mean_curve(runs)
            (line,) = ax.plot(steps[:n], mu[:n], label=f"{label} (n={len(runs)})")
            if n < len(steps):
                start = max(n - 1, 0)  # join the solid line at its last point
                ax.plot(steps[start:], mu[start:], "--", color=line.get_color(),
                        label=f"{label} (fewer seeds)")
            if len(runs) > 1 and n > 0:
                full = np.array([[res.mean for res in r.results[:n]] for r in runs])
                se = full.std(0, ddof=1) / math.sqrt(len(runs))
                ax.fill_between(steps[:n], mu[:n] - se, mu[:n] + se, alpha=0.25)
        grid_and_legend(ax, xlabel=xlabel, ylabel="mean success", ylim=(-0.02, 1.02))


def mean_stderr(values: Sequence[float]) -> tuple[float, float]:
    """Mean and standard error (0 for a single value)."""
    arr = np.asarray(values, dtype=float)
    se = float(arr.std(ddof=1) / math.sqrt(len(arr))) if len(arr) > 1 else 0.0
    return float(arr.mean()), se


def median_seed(scores: dict[int, float]) -> int:
    """The seed whose figures stand for a set of runs: the median by score (the lower of the two
    middle ones for an even count; ties broken by the lower seed)."""
    ranked = sorted(scores, key=lambda seed: (scores[seed], seed))
    return ranked[(len(ranked) - 1) // 2]


def compare_methods(
    scores: dict[str, Sequence[float]], reference: str, alpha: float = 0.05
) -> list[dict]:
    """Two-sided Welch t-tests of ``reference`` against every other method, Bonferroni-corrected.

    :param scores: per-seed protocol scores of each method.
    :param reference: the method compared against all others.
    :param alpha: family-wise significance level.
    """
    from scipy import stats

    others = [m for m in scores if m != reference]
    rows = []
    for m in others:
        t, p = stats.ttest_ind(scores[reference], scores[m], equal_var=False)
        p_corr = min(1.0, float(p) * len(others))
        rows.append({"method": m, "t": float(t), "p": float(p), "p_bonferroni": p_corr,
                     "significant": p_corr < alpha})
    return rows

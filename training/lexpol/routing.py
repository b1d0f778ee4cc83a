"""Where phrasings go: the expert-by-task success matrix and routing reports.

An expert *solves* a task when its success on it is at least ``min(0.8, best)``, where ``best``
is the highest success any expert reaches on that task (peg-insert-side's own controller only
reaches ~0.6 in 150 steps, and no other expert solves it at all).
"""

from __future__ import annotations

import csv
import textwrap
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lexpol.bundle import GatedPolicy
from lexpol.encoder import TextEncoder
from lexpol.envs import EPISODE_STEPS, make_vector_env
from lexpol.evaluation import evaluate
from lexpol.experts import FrozenExperts
from lexpol.plotting import saved_figure

__all__ = ["RoutingReport", "expert_task_matrix", "plot_gate_weights", "plot_task_heatmap",
           "read_matrix", "route_texts", "routing_report", "solves", "write_matrix"]

SOLVE_THRESHOLD = 0.8


def expert_task_matrix(
    experts: FrozenExperts, benchmark: str = "MT10", episodes: int = 5, seed: int = 1,
    episode_steps: int = EPISODE_STEPS, log: Callable[[str], object] = lambda _: None,
) -> tuple[tuple[str, ...], np.ndarray]:
    """Success of every expert on every task: ``(tasks, matrix[task, expert])``; a progress line
    per expert goes to ``log``."""
    envs = make_vector_env(benchmark, seed=seed, episode_steps=episode_steps,
                           terminate_on_success=True)
    tasks = None
    cols = []
    for e in range(experts.k):
        result = evaluate(lambda o, e=e: experts.actions(o, which=np.full(len(o), e)), envs,
                          episodes, reset_seed=seed)
        tasks = tuple(result.per_task)
        cols.append([result.per_task[t] for t in tasks])
        solved = [t.removesuffix("-v3") for t in tasks if result.per_task[t] >= SOLVE_THRESHOLD]
        log(f"[matrix] expert {e + 1}/{experts.k} ({experts.names[e]}): mean success "
            f"{result.mean:.3f}, solves {len(solved)} task(s): {' '.join(solved)}")
    envs.close()
    return tasks, np.array(cols).T


def solves(matrix: np.ndarray) -> np.ndarray:
    """Boolean ``[task, expert]``: does the expert solve the task (see module doc)."""
    best = matrix.max(axis=1, keepdims=True)
    return (matrix >= np.minimum(SOLVE_THRESHOLD, best)) & (matrix > 0)


def route_texts(policy: GatedPolicy, encoder: TextEncoder, texts: Sequence[str]) -> np.ndarray:
    """Gate weights ``(len(texts), k)`` for each text (a context-only gate)."""
    return policy.gate_weights(encoder.encode(list(texts)))


@dataclass(frozen=True)
class RoutingReport:
    """How a set of phrasings is routed."""

    n: int
    """Number of phrasings."""
    to_solver: float
    """Fraction whose preferred expert solves the phrasing's task."""
    to_own: float
    """Fraction whose preferred expert is the task's own expert (when it has one)."""
    routed_success: float
    """Mean success (from the matrix) of the preferred expert on the phrasing's task."""
    misrouted: tuple[tuple[str, str, str], ...]
    """``(task, text, preferred expert)`` of every phrasing not sent to a solver."""


def routing_report(
    policy: GatedPolicy, encoder: TextEncoder, phrasings: dict[str, Sequence[str]],
    tasks: Sequence[str], matrix: np.ndarray,
) -> RoutingReport:
    """Route every phrasing and score it against the expert-by-task success ``matrix``.

    :param phrasings: texts per task name.
    :param tasks: the matrix's row order.
    :param matrix: success ``[task, expert]`` with columns in the policy's expert order.
    """
    ok = solves(matrix)
    names = policy.expert_names
    rows, solver, own, succ, bad = 0, 0, 0, 0.0, []
    for task, texts in phrasings.items():
        t = list(tasks).index(task)
        pref = route_texts(policy, encoder, texts).argmax(1)
        for text, e in zip(texts, pref, strict=True):
            rows += 1
            solver += bool(ok[t, e])
            own += names[e] == task
            succ += float(matrix[t, e])
            if not ok[t, e]:
                bad.append((task, text, names[e]))
    return RoutingReport(rows, solver / rows, own / rows, succ / rows, tuple(bad))


def plot_gate_weights(weights: np.ndarray, tasks: Sequence[str], experts: Sequence[str],
                      path: str, title: str = "gate weights") -> None:
    """Heatmap of gate weights ``[task, expert]`` (rows: the tasks' texts)."""
    plot_task_heatmap(weights, tasks, experts, path, title)


def plot_task_heatmap(values: np.ndarray, tasks: Sequence[str], columns: Sequence[str],
                      path: str | Path, title: str) -> None:
    """Heatmap of ``values[task, column]`` in [0, 1]; values printed when the grid is small."""
    small = len(columns) <= 12
    cell_w, cell_h = (0.9, 0.38) if small else (0.22, 0.22)
    width = 2.0 + cell_w * len(columns)
    with saved_figure(path, figsize=(width, 1.4 + cell_h * len(tasks))) as (fig, ax):
        im = ax.imshow(values, cmap="viridis", vmin=0, vmax=1, aspect="auto")
        font = 8 if small else 6
        ax.set_xticks(range(len(columns)), [e.removesuffix("-v3") for e in columns],
                      rotation=45 if small else 90, ha="right" if small else "center",
                      fontsize=font)
        ax.set_yticks(range(len(tasks)), [t.removesuffix("-v3") for t in tasks], fontsize=font)
        if small:
            for (i, j), v in np.ndenumerate(values):
                ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7,
                        color="black" if v > 0.5 else "white")
        # A narrow figure (few columns) would clip a long title: wrap it to the figure's width.
        ax.set_title(textwrap.fill(title, width=max(20, int(width * 8))), fontsize=10)
        fig.colorbar(im, ax=ax, fraction=0.05)


def write_matrix(tasks: Sequence[str], experts: Sequence[str], matrix: np.ndarray,
                 csv_path: str | Path) -> Path:
    """The expert-by-task matrix as CSV (rows: task, columns: expert) and a heatmap beside it
    (same name, ``.png``); returns the PNG's path."""
    csv_path = Path(csv_path)
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["task", *experts])
        for t, row in zip(tasks, matrix, strict=True):
            w.writerow([t, *(f"{v:.2f}" for v in row)])
    png = csv_path.with_suffix(".png")
    plot_task_heatmap(matrix, tasks, experts, png,
                      "success of each scripted expert (column) on each task (row)")
    return png


def read_matrix(csv_path: str | Path, tasks: Sequence[str], experts: Sequence[str]
                ) -> np.ndarray:
    """The expert-by-task matrix a :func:`write_matrix` CSV holds, rows in the order of
    ``tasks`` and columns of ``experts``; raises ``ValueError`` naming the tasks or experts the
    file lacks."""
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0][:1] != ["task"]:
        raise ValueError(f"{csv_path}: not an expert-by-task matrix (first column 'task')")
    header, by_task = rows[0][1:], {r[0]: r[1:] for r in rows[1:] if r}
    if missing := [e for e in experts if e not in header]:
        raise ValueError(f"{csv_path}: no column for experts {missing}")
    if missing := [t for t in tasks if t not in by_task]:
        raise ValueError(f"{csv_path}: no row for tasks {missing}")
    cols = [header.index(e) for e in experts]
    return np.array([[float(by_task[t][c]) for c in cols] for t in tasks])

"""The run folder: where a training run keeps its checkpoint, curve and progress.

SAC and the gate trainer start their runs with :func:`start_run` and write their resumable
state with :func:`save_checkpoint`; SAC writes its progress with :class:`ProgressFile`, which
``lexpol experiment`` reads (:func:`read_progress`) instead of the console text. Trainers that
hand a policy on keep its best-evaluated weights with :class:`BestSnapshot`.
Long runs belong outside the checkout, so that a new clone on the same machine resumes them:
``LEXPOL_RUNS`` names the default parent folder of experiments (``runs`` when unset).
"""

from __future__ import annotations

import copy
import json
import os
import time
from pathlib import Path

import numpy as np
import torch

__all__ = ["PROGRESS_FILE", "RUN_FILES", "BestSnapshot", "ProgressFile",
           "default_runs_dir", "read_progress", "save_checkpoint", "set_determinism", "start_run"]

PROGRESS_FILE = "progress.json"
RUN_FILES = ("config.yaml", "curve.csv", "returns.csv", "summary.json")
"""A run's small files: what a results folder keeps of it (not checkpoints or logs)."""


def default_runs_dir() -> str:
    """The parent folder of experiments: ``$LEXPOL_RUNS``, else ``runs``."""
    return os.environ.get("LEXPOL_RUNS") or "runs"


def set_determinism(deterministic: bool) -> None:
    """Force torch's deterministic algorithms and one thread, so that a run can be replayed
    exactly on the same machine (other machines' kernels may still differ)."""
    if deterministic:
        torch.use_deterministic_algorithms(True)
        torch.set_num_threads(1)


def start_run(out_dir: str | Path, seed: int, deterministic: bool = False
              ) -> tuple[Path, np.random.Generator]:
    """Make ``out_dir``, seed torch (and force determinism when asked); returns the folder and
    the run's numpy RNG."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    set_determinism(deterministic)
    torch.manual_seed(seed)
    return out, np.random.default_rng(seed)


def save_checkpoint(state: dict, path: Path) -> None:
    """``torch.save`` through a temporary file, so a kill mid-write leaves the last checkpoint."""
    tmp = path.with_suffix(".tmp")
    torch.save(state, tmp)
    os.replace(tmp, path)


class ProgressFile:
    """``progress.json`` of a run: steps done, the budget and the recent rate, rewritten at most
    every ``every_s`` seconds (atomically, so a reader never sees half a file).

    :param folder: the run folder.
    :param total: the run's budget in steps.
    :param every_s: the least time between two writes.
    """

    def __init__(self, folder: Path, total: int, every_s: float = 10.0) -> None:
        self.path, self.total, self.every_s = Path(folder) / PROGRESS_FILE, total, every_s
        self._last_write = -float("inf")
        self._mark: tuple[float, int] | None = None

    def update(self, step: int, force: bool = False, **extra: float) -> None:
        """Record that ``step`` steps are done (``extra``: figures to show beside them)."""
        now = time.monotonic()
        if self._mark is None:
            self._mark = (now, step)
        if not force and now - self._last_write < self.every_s:
            return
        t0, s0 = self._mark
        rate = (step - s0) / (now - t0) if now > t0 and step > s0 else None
        self._mark, self._last_write = (now, step), now
        record = {"step": step, "total": self.total, "steps_per_s": rate,
                  "time": time.time(), **extra}
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps(record) + "\n")
        os.replace(tmp, self.path)


def read_progress(folder: Path) -> dict | None:
    """A run's last ``progress.json`` record, or ``None`` when it has written none."""
    path = Path(folder) / PROGRESS_FILE
    try:
        return json.loads(path.read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return None


class BestSnapshot:
    """A module's weights at its best evaluation so far (the latest of equals), so that a trainer
    hands on the policy that evaluated best rather than the last one.

    :param module: the module whose state is kept (an actor, its experts or its gate).
    """

    def __init__(self, module: torch.nn.Module) -> None:
        self.module = module
        self.score = -float("inf")
        self.step: int | None = None
        self._state: dict | None = None

    def offer(self, step: int, score: float) -> bool:
        """Keep the module's current weights if ``score`` is at least the best so far."""
        if score < self.score:
            return False
        self.score, self.step = score, step
        self._state = copy.deepcopy(self.module.state_dict())
        return True

    def restore(self) -> None:
        """Put the best weights back into the module (nothing to do before any evaluation)."""
        if self._state is not None:
            self.module.load_state_dict(self._state)


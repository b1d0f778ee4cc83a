"""Experiments: methods x seeds on one benchmark at one budget, one resumable folder per run.

``lexpol experiment CONFIG`` plans every run of an :class:`ExperimentConfig`, skips the finished
ones, resumes the interrupted ones from their checkpoints, and runs the rest several at a time on
this machine (a process each, the cores shared out as torch threads) or on Ray (a local Ray by
default, or the cluster at ``ray_address``; the run folders must then be on storage every node
sees). Folder layout::

    {out_dir}/{name}/{method}/seed{seed}/          one run (single_sac: one sub-folder per task)
        config.yaml    the run's complete SACConfig (a rerun with other options is refused)
        train.log      the run's console output; checkpoint.pt every checkpoint_every steps
        progress.json  steps done and the rate (what the progress lines show)
        curve.csv      periodic evaluations; returns.csv training-episode returns
        summary.json   written when the run completes

``out_dir`` defaults to ``$LEXPOL_RUNS`` (else ``runs``): put it outside the checkout and a new
clone resumes the runs where they stopped. With ``results_dir`` set, each run's small files
(config, curve, returns, summary) are copied there as soon as it completes (``lexpol
experiment`` then rewrites the table there), so the committed results never wait for the whole
experiment, and a run found complete there is not trained again.

``lexpol results`` (:mod:`lexpol.results`) turns these folders into the paper's tables.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import json
import os
import shutil
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lexpol.catalogue import load_catalogue
from lexpol.config import config_to_yaml, load_config
from lexpol.run_folder import RUN_FILES, default_runs_dir, read_progress
from lexpol.sac import METHODS, SPEED_ONLY_OPTIONS, SACConfig

__all__ = ["SINGLE_TASK", "ExperimentConfig", "Run", "plan_runs", "run_experiment"]

SINGLE_TASK = "single_sac"
"""The paper's upper bound: one SAC (the ``mtsac`` actor) per task, trained separately."""


@dataclass
class ExperimentConfig:
    """Options of ``lexpol experiment``: methods x seeds on one benchmark at one budget."""

    name: str = "mt10-100k"
    """Experiment name: its folder under ``out_dir``."""
    benchmark: str = "MT10"
    """``MT10``, ``MT50`` or one task name."""
    methods: tuple[str, ...] = ("lexpol", "care", "mtsac")
    """Methods to run: any of lexpol.sac.METHODS, or ``single_sac`` (one SAC per task)."""
    seeds: tuple[int, ...] = (0, 1)
    """Seeds of every method not listed in ``seeds_per_method``."""
    seeds_per_method: dict[str, list[int]] = field(default_factory=dict)
    """Seeds of particular methods, e.g. ``{lexpol: [0, 1, 2]}``."""
    total_steps: int = 100_000
    """Environment steps per task of every run."""
    sac: dict[str, Any] = field(default_factory=dict)
    """SACConfig options shared by every run (the paper: the same hyperparameters for all)."""
    method_options: dict[str, dict[str, Any]] = field(default_factory=dict)
    """SACConfig options of one method only, e.g. ``{care: {num_encoders: 6}}``."""
    parallel: int = 1
    """Runs at once on this machine; each gets ``threads`` torch threads."""
    threads: int | None = None
    """Torch threads per run here (``None``: ``cores // parallel``; set it when other jobs share
    the machine)."""
    ray: bool = False
    """Run through Ray instead: a local Ray, or the cluster at ``ray_address``."""
    ray_address: str | None = None
    """Address of an existing Ray cluster (``None``: start Ray on this machine)."""
    ray_cpus_per_run: int = 2
    """CPUs Ray reserves for each run (also its torch threads)."""
    out_dir: str | None = None
    """Parent folder of the experiment's folder (``None``: ``$LEXPOL_RUNS``, else ``runs``)."""
    results_dir: str | None = None
    """Where each completed run's small files are copied, in the same layout (e.g. the
    committed ``training/results/{name}``); ``None``: nowhere."""

    @property
    def folder(self) -> Path:
        """The experiment's folder, ``{out_dir}/{name}``."""
        return Path(self.out_dir or default_runs_dir()) / self.name


@dataclass(frozen=True)
class Run:
    """One training run of an experiment: a method, a seed and (single_sac) a task."""

    method: str
    seed: int
    config: SACConfig
    task: str | None = None
    published: Path | None = None
    """Where the run's small files go once it completes (under ``results_dir``)."""

    @property
    def folder(self) -> Path:
        return Path(self.config.out_dir)

    @property
    def label(self) -> str:
        return f"{self.method} seed {self.seed}" + (f" {self.task}" if self.task else "")

    def done(self) -> bool:
        """Whether the run completed its budget: its summary says so, in its folder or in its
        copy under the experiment's ``results_dir``."""
        return self.summary() is not None

    def summary(self) -> dict | None:
        """The complete run's ``summary.json`` (``None`` while the run is unfinished)."""
        for folder in (self.folder, self.published):
            path = folder / "summary.json" if folder else None
            if path and path.is_file():
                summary = json.loads(path.read_text())
                if summary["steps_per_task"] >= self.config.total_steps:
                    return summary
        return None


def plan_runs(exp: ExperimentConfig) -> list[Run]:
    """Every run of ``exp`` with its complete config, in a stable order."""
    unknown = [m for m in exp.methods if m not in (*METHODS, SINGLE_TASK)]
    if unknown:
        raise ValueError(f"unknown method(s) {unknown}; use {', '.join((*METHODS, SINGLE_TASK))}")
    stray = sorted((set(exp.seeds_per_method) | set(exp.method_options)) - set(exp.methods))
    if stray:
        raise ValueError(f"seeds_per_method/method_options name {stray}, not in methods")
    root = exp.folder
    results = Path(exp.results_dir) if exp.results_dir else None

    def published(folder: Path) -> Path | None:
        return results / folder.relative_to(root) if results else None

    runs = []
    for method in exp.methods:
        options: dict[str, Any] = {"num_encoders": 10 if exp.benchmark == "MT50" else 6}
        options.update(exp.sac)
        options.update(exp.method_options.get(method, {}))
        for seed in exp.seeds_per_method.get(method, exp.seeds):
            folder = root / method / f"seed{seed}"
            if method == SINGLE_TASK:
                for task in load_catalogue().benchmark(exp.benchmark):
                    cfg = load_config(SACConfig, None, **{
                        **options, "method": "mtsac", "benchmark": task, "seed": seed,
                        "total_steps": exp.total_steps, "out_dir": str(folder / task)})
                    runs.append(Run(method, seed, cfg, task, published(folder / task)))
            else:
                cfg = load_config(SACConfig, None, **{
                    **options, "method": method, "benchmark": exp.benchmark, "seed": seed,
                    "total_steps": exp.total_steps, "out_dir": str(folder)})
                runs.append(Run(method, seed, cfg, None, published(folder)))
    return runs


def prepare_folder(run: Run) -> None:
    """Create the run folder with its config, or check that an existing one has the same config.
    """
    path = run.folder / "config.yaml"
    if path.is_file():
        old = dataclasses.asdict(load_config(SACConfig, path))
        new = dataclasses.asdict(run.config)
        diff = {k: (old[k], new[k]) for k in new
                if old[k] != new[k] and k not in SPEED_ONLY_OPTIONS}
        if diff:
            raise ValueError(f"{run.folder} was started with other options {diff} (was, now); "
                             "give the experiment another name or remove the folder")
    run.folder.mkdir(parents=True, exist_ok=True)
    path.write_text(config_to_yaml(run.config))


def train_run(config: dict[str, Any], threads: int) -> dict:
    """Train (or resume) one run in this process, its output appended to its ``train.log``."""
    import torch

    from lexpol.sac import train_sac

    cfg = SACConfig(**config)
    torch.set_num_threads(max(1, threads))
    folder = Path(cfg.out_dir)
    with _exclusive(folder), _output_to(folder / "train.log"):
        print(f"{cfg.method} seed {cfg.seed}: {torch.get_num_threads()} torch threads", flush=True)
        return train_sac(cfg, progress=True)


@contextlib.contextmanager
def _exclusive(folder: Path) -> Iterator[None]:
    """Hold ``folder/.lock`` so that two processes never train the same run."""
    import fcntl

    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / ".lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise RuntimeError(f"{folder} is being trained by another process") from None
        yield


@contextlib.contextmanager
def _output_to(path: Path) -> Iterator[None]:
    """Send this process's stdout and stderr (C level too) to ``path``, then restore them."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(path, "a") as log:
        os.dup2(log.fileno(), 1)
        os.dup2(log.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)


def _is_training(folder: Path) -> bool:
    """Whether a process holds ``folder/.lock`` (see :func:`_exclusive`)."""
    import fcntl

    if not (folder / ".lock").is_file():
        return False
    with open(folder / ".lock") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(lock, fcntl.LOCK_UN)
        return False


def progress_of(run: Run) -> str:
    """The run's progress from its ``progress.json``, e.g. ``41200/100000, 8.1 step/s, 2:01:10
    left``.

    A run no process is training (queued, or interrupted earlier) is ``waiting to start``, with
    the steps it reached before, if any.
    """
    record = read_progress(run.folder)
    if not _is_training(run.folder):
        return f"waiting to start (was at {record['step']})" if record else "waiting to start"
    if record is None:
        return "starting"
    done, total, rate = record["step"], record["total"], record["steps_per_s"]
    if not rate:
        return f"{done}/{total}"
    minutes, seconds = divmod(round((total - done) / rate), 60)
    left = f"{minutes // 60:02d}:{minutes % 60:02d}:{seconds:02d}"
    return f"{done}/{total}, {rate:.1f} step/s, {left} left"


def run_experiment(exp: ExperimentConfig, poll_s: float = 60.0,
                   on_publish: Callable[[], object] | None = None) -> list[dict]:
    """Run every unfinished run of ``exp``; the summaries of all runs, in plan order.

    ``on_publish`` is called after a completed run's files reach ``exp.results_dir`` (the CLI
    rewrites the table there).

    Prints a line when a run starts or ends and, every ``poll_s`` seconds, each running run's
    progress. A failed run is reported with its log's path and the others go on; the function
    then raises once all have ended.
    """
    runs = plan_runs(exp)
    todo = [r for r in runs if not r.done()]
    print(f"experiment {exp.name}: {len(runs)} runs, {len(runs) - len(todo)} already complete; "
          f"folders under {exp.folder}", flush=True)
    for run in todo:
        prepare_folder(run)
    published = [publish_run(r) for r in runs if r.done()]  # done in an earlier session
    if on_publish and any(published):
        on_publish()
    report = functools.partial(_report, on_publish)
    failures = (_run_on_ray(exp, todo, poll_s, report) if exp.ray
                else _run_in_pool(exp, todo, poll_s, report))
    if failures:
        raise RuntimeError("failed runs: " + "; ".join(failures))
    return [r.summary() for r in runs]


def publish_run(run: Run) -> Path | None:
    """Copy a completed ``run``'s small files to ``run.published``; that folder, or ``None``
    when there is nothing to copy (no ``results_dir``, or no complete run in its folder)."""
    summary = run.folder / "summary.json"
    if run.published is None or not summary.is_file():
        return None
    if json.loads(summary.read_text())["steps_per_task"] < run.config.total_steps:
        return None
    target = run.published
    target.mkdir(parents=True, exist_ok=True)
    for name in RUN_FILES:
        if (run.folder / name).is_file():
            shutil.copy2(run.folder / name, target / name)
    return target


def _report(on_publish: Callable[[], object] | None, run: Run,
            summary: dict | None, error: BaseException | None, failures: list[str]) -> None:
    if error is None and summary is not None:
        minutes = "unknown" if summary["minutes"] is None else summary["minutes"]
        print(f"done: {run.label}: best mean success {summary['best_mean_success']:.3f} "
              f"({minutes} min of training)", flush=True)
        if (published := publish_run(run)) is not None:
            print(f"       its files copied to {published}", flush=True)
            if on_publish:
                on_publish()
    else:
        failures.append(f"{run.label}: {error!r} (log: {run.folder / 'train.log'})")
        print(f"FAILED: {failures[-1]}", flush=True)


def _run_in_pool(exp: ExperimentConfig, todo: list[Run], poll_s: float, report) -> list[str]:
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    failures: list[str] = []
    if not todo:
        return failures
    workers = max(1, min(exp.parallel, len(todo)))
    threads = exp.threads or max(1, (os.cpu_count() or 1) // workers)
    ctx = multiprocessing.get_context("spawn")  # torch and MuJoCo do not survive fork well
    with ProcessPoolExecutor(workers, mp_context=ctx) as pool:
        pending = {}
        for run in todo:
            pending[pool.submit(train_run, dataclasses.asdict(run.config), threads)] = run
        print(f"running {len(todo)} runs, {workers} at a time, {threads} torch threads each",
              flush=True)
        while pending:
            finished, _ = wait(pending, timeout=poll_s, return_when=FIRST_COMPLETED)
            for fut in finished:
                run = pending.pop(fut)
                report(run, None if fut.exception() else fut.result(), fut.exception(),
                        failures)
            if not finished:
                _print_progress([pending[f] for f in pending if f.running()])
    return failures


def _run_on_ray(exp: ExperimentConfig, todo: list[Run], poll_s: float, report) -> list[str]:
    import ray

    failures: list[str] = []
    if not todo:
        return failures
    ray.init(address=exp.ray_address, include_dashboard=False, log_to_driver=False,
             ignore_reinit_error=True)
    print(f"Ray: {ray.cluster_resources().get('CPU', 0):.0f} CPUs; {len(todo)} runs, "
          f"{exp.ray_cpus_per_run} CPUs each", flush=True)
    remote = ray.remote(num_cpus=exp.ray_cpus_per_run)(train_run)
    pending = {remote.remote(dataclasses.asdict(r.config), exp.ray_cpus_per_run): r
               for r in todo}
    try:
        while pending:
            finished, _ = ray.wait(list(pending), num_returns=1, timeout=poll_s)
            for ref in finished:
                run = pending.pop(ref)
                try:
                    report(run, ray.get(ref), None, failures)
                except Exception as e:  # a failed run must not stop the others
                    report(run, None, e, failures)
            if not finished:
                _print_progress(list(pending.values()))
    finally:
        if exp.ray_address is None:
            ray.shutdown()
    return failures


def _print_progress(running: list[Run]) -> None:
    stamp = time.strftime("%H:%M:%S")
    print(f"[{stamp}] " + "; ".join(f"{r.label} ({r.folder}): {progress_of(r)}" for r in running),
          flush=True)

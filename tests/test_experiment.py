"""The experiment runner and the results table: real (tiny) SAC runs on MetaWorld."""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from lexpol.config import load_config
from lexpol.evaluation import LearningCurve, mean_stderr
from lexpol.experiment import (
    ExperimentConfig,
    _exclusive,
    plan_runs,
    prepare_folder,
    progress_of,
    run_experiment,
)
from lexpol.results import collect_runs, write_results
from lexpol.run_folder import RUN_FILES, ProgressFile, read_progress

TINY = {"init_steps": 50, "batch_per_task": 16, "expert_hidden": [32, 32],
        "critic_hidden": [32, 32], "eval_every": 100, "eval_episodes": 1,
        "checkpoint_every": 100, "device": "cpu"}


def tiny(tmp_path: Path, **kw) -> ExperimentConfig:
    values = {"name": "tiny", "benchmark": "reach-v3", "methods": ("lexpol", "mtsac"),
              "seeds": (0, 1), "total_steps": 200, "sac": dict(TINY), "out_dir": str(tmp_path)}
    values.update(kw)
    return ExperimentConfig(**values)


def test_plan_expands_methods_seeds_and_single_task_runs(tmp_path):
    exp = tiny(tmp_path, benchmark="MT50", methods=("care", "single_sac"), seeds=(3,),
               seeds_per_method={"care": [0, 1]}, method_options={"care": {"eval_episodes": 7}})
    runs = plan_runs(exp)
    care = [r for r in runs if r.method == "care"]
    single = [r for r in runs if r.method == "single_sac"]
    assert [r.seed for r in care] == [0, 1]
    assert all(r.config.num_encoders == 10 and r.config.eval_episodes == 7 for r in care)
    assert len(single) == 50 and {r.config.method for r in single} == {"mtsac"}
    assert single[0].config.benchmark == single[0].task == single[0].folder.name
    assert single[0].folder.parent == tmp_path / "tiny" / "single_sac" / "seed3"
    assert plan_runs(tiny(tmp_path, benchmark="MT10", methods=("care",)))[0].config \
        .num_encoders == 6
    with pytest.raises(ValueError, match="unknown method"):
        plan_runs(tiny(tmp_path, methods=("lexpol", "dqn")))
    with pytest.raises(ValueError, match="not in methods"):
        plan_runs(tiny(tmp_path, seeds_per_method={"care": [0]}))


def test_a_run_folder_refuses_other_options(tmp_path):
    run = plan_runs(tiny(tmp_path))[0]
    prepare_folder(run)
    assert load_config(type(run.config), run.folder / "config.yaml") == run.config
    changed = plan_runs(tiny(tmp_path, sac={**TINY, "actor_lr": 1e-3}))[0]
    with pytest.raises(ValueError, match="actor_lr"):
        prepare_folder(changed)
    faster = plan_runs(tiny(tmp_path, sac={**TINY, "compile": True, "fused_adam": False}))[0]
    prepare_folder(faster)  # speed-only options may change on a resume
    assert load_config(type(run.config), run.folder / "config.yaml").compile


def test_parallel_runs_then_the_results_table(tmp_path):
    exp = tiny(tmp_path, parallel=2, threads=1, methods=("lexpol", "mtsac", "single_sac"))
    summaries = run_experiment(exp, poll_s=5)
    assert len(summaries) == 6 and all(s["steps_per_task"] == 200 for s in summaries)
    for run in plan_runs(exp):
        curve = LearningCurve.read_csv(run.folder / "curve.csv")
        assert curve.steps == [100, 200]
        assert ": 1 torch threads" in (run.folder / "train.log").read_text()

    logs = {r.folder: (r.folder / "train.log").stat().st_size for r in plan_runs(exp)}
    run_experiment(exp, poll_s=5)  # complete runs are skipped, not retrained
    assert logs == {r.folder: (r.folder / "train.log").stat().st_size for r in plan_runs(exp)}

    out = tmp_path / "committed"
    table = write_results(tmp_path / "tiny", out)
    runs = collect_runs(tmp_path / "tiny")
    for method, label, sub in (("lexpol", "LEXPOL", ""), ("mtsac", "Multi-task SAC", ""),
                               ("single_sac", "Single-task SAC (one per task)", "reach-v3")):
        best = [LearningCurve.read_csv(
            tmp_path / "tiny" / method / f"seed{s}" / sub / "curve.csv").best for s in (0, 1)]
        mean, se = mean_stderr(best)
        row = next(line for line in table.splitlines() if line.startswith(f"| {label} |"))
        assert f"{mean:.3f} +- {se:.3f} | 2 | 200 |" in row
        assert [r.seed for r in runs[method]] == [0, 1]
    report = json.loads((out / "results.json").read_text())
    assert report["methods"]["mtsac"]["scores"] == pytest.approx(
        [r.curve.best for r in runs["mtsac"]])
    assert (out / "curves.png").stat().st_size > 1000
    assert not list(out.rglob("checkpoint.pt"))  # the copy is small enough to commit
    assert collect_runs(out).keys() == runs.keys()  # and is itself a readable experiment

    # a planned one-task run without an evaluation yet is named, not silently averaged away
    push = plan_runs(tiny(tmp_path, benchmark="push-v3", methods=("single_sac",)))[0]
    prepare_folder(push)
    assert push.folder.parent == tmp_path / "tiny" / "single_sac" / "seed0"
    row = next(line for line in write_results(tmp_path / "tiny").splitlines()
               if line.startswith("| Single-task SAC"))
    assert row.endswith("by 200, 1 one-task runs not evaluated yet |")
    # ... and kept out of the score, which is now seed 1's alone
    best1 = LearningCurve.read_csv(tmp_path / "tiny" / "single_sac" / "seed1" / "reach-v3"
                                   / "curve.csv").best
    assert f"| {best1:.3f} (one run) | 1 | 200 |" in row  # no stderr from one run


def test_a_killed_experiment_resumes_from_its_checkpoint(tmp_path):
    exp = {"name": "resume", "benchmark": "reach-v3", "methods": ["lexpol"], "seeds": [0],
           "total_steps": 500, "sac": TINY, "out_dir": str(tmp_path)}
    cfg = tmp_path / "exp.yaml"
    cfg.write_text(yaml.safe_dump(exp))
    run_dir = tmp_path / "resume" / "lexpol" / "seed0"
    proc = subprocess.Popen([sys.executable, "-m", "lexpol.cli", "experiment", str(cfg)],
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 240
        while not (run_dir / "checkpoint.pt").is_file():
            assert proc.poll() is None and time.monotonic() < deadline, "no checkpoint written"
            time.sleep(0.2)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    with open(run_dir / "curve.csv") as f:
        before = list(csv.reader(f))
    assert not (run_dir / "summary.json").exists()

    run_experiment(load_config(ExperimentConfig, cfg), poll_s=5)
    log = (run_dir / "train.log").read_text()
    resumed_at = int(log.split("from step ")[1].split()[0])
    assert resumed_at in (100, 200, 300, 400)
    with open(run_dir / "curve.csv") as f:
        after = list(csv.reader(f))
    assert [int(r[0]) for r in after[1:]] == [100, 200, 300, 400, 500]
    kept = [r for r in before[1:] if int(r[0]) <= resumed_at]
    assert after[1:1 + len(kept)] == kept  # evaluations before the checkpoint are kept as they were
    assert json.loads((run_dir / "summary.json").read_text())["steps_per_task"] == 500


def test_runs_on_a_local_ray(tmp_path):
    exp = tiny(tmp_path, name="ray", methods=("care",), seeds=(0, 1), ray=True,
               ray_cpus_per_run=1, total_steps=100)
    summaries = run_experiment(exp, poll_s=5)
    assert [s["steps_per_task"] for s in summaries] == [100, 100]
    assert all(np.isfinite(s["best_mean_success"]) for s in summaries)
    for seed in (0, 1):
        assert "care" in (tmp_path / "ray" / "care" / f"seed{seed}" / "train.log").read_text()


def test_progress_lines_read_each_runs_progress_file(tmp_path, monkeypatch):
    run = plan_runs(tiny(tmp_path))[0]
    assert progress_of(run) == "waiting to start"
    prepare_folder(run)
    clock = iter([0.0, 20.0, 30.0])
    monkeypatch.setattr("lexpol.run_folder.time.monotonic", lambda: next(clock))
    progress = ProgressFile(run.folder, total=200, every_s=5)
    progress.update(0)  # the first call marks the start: no rate yet
    assert progress_of(run) == "waiting to start (was at 0)"  # no process is training it
    progress.update(100)
    with _exclusive(run.folder):
        assert progress_of(run) == "100/200, 5.0 step/s, 00:00:20 left"
        progress.update(180)  # the rate is the recent one: 80 steps in 10 s
        assert progress_of(run) == "180/200, 8.0 step/s, 00:00:02 left"
    assert read_progress(run.folder)["total"] == 200


def test_runs_dir_from_the_environment_and_completed_runs_reach_results_dir(tmp_path,
                                                                            monkeypatch):
    """Runs go under $LEXPOL_RUNS; each completed run's small files are copied to results_dir
    at once, and a second call (a new clone) finds the run complete there and trains nothing."""
    monkeypatch.setenv("LEXPOL_RUNS", str(tmp_path / "outside"))
    exp = tiny(tmp_path, out_dir=None, methods=("lexpol",), seeds=(0,), total_steps=100,
               results_dir=str(tmp_path / "results"))
    published = []
    run_experiment(exp, poll_s=5, on_publish=lambda: published.append(1))
    run = plan_runs(exp)[0]
    assert run.folder == tmp_path / "outside" / "tiny" / "lexpol" / "seed0"
    copied = tmp_path / "results" / "lexpol" / "seed0"
    assert sorted(p.name for p in copied.iterdir()) == sorted(RUN_FILES)
    assert (copied / "curve.csv").read_text() == (run.folder / "curve.csv").read_text()
    assert published == [1]
    mtime = (run.folder / "summary.json").stat().st_mtime
    run_experiment(exp, poll_s=5)
    assert (run.folder / "summary.json").stat().st_mtime == mtime  # not trained again
    shutil.rmtree(tmp_path / "outside")  # the run folder is gone: its published copy counts
    assert plan_runs(exp)[0].done()
    assert run_experiment(exp, poll_s=5)[0]["steps_per_task"] == 100
    assert not run.folder.exists()

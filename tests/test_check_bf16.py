"""scripts/check_bf16.py: an fp32 twin of an experiment's bf16 runs, compared at one budget."""

import shutil
import subprocess
import sys

import yaml
from conftest import ROOT
from test_experiment import TINY

from lexpol.config import load_config
from lexpol.evaluation import LearningCurve
from lexpol.experiment import ExperimentConfig, run_experiment
from lexpol.results import write_results
from lexpol.sac import SACConfig

SCRIPT = str(ROOT / "scripts" / "check_bf16.py")


def test_fp32_twin_runs_and_both_sides_are_compared_at_the_budget(tmp_path):
    exp = {"name": "tiny", "benchmark": "reach-v3", "methods": ["lexpol"], "seeds": [0, 1],
           "total_steps": 200, "sac": {**TINY, "bf16": True}, "parallel": 2,
           "out_dir": str(tmp_path)}
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(exp))
    run_experiment(load_config(ExperimentConfig, cfg), poll_s=5)

    out = subprocess.run([sys.executable, SCRIPT, str(cfg), "--steps", "100"], check=True,
                         capture_output=True, text=True, timeout=600).stdout
    twin = tmp_path / "tiny-fp32-100" / "lexpol"
    for seed in (0, 1):
        run = load_config(SACConfig, twin / f"seed{seed}" / "config.yaml")
        assert not run.bf16 and run.total_steps == 100 and run.seed == seed
    rows = {line.split()[0]: line for line in out.splitlines() if line.startswith(("bf16", "fp32"))}
    for label, folder in (("bf16", tmp_path / "tiny" / "lexpol"), ("fp32", twin)):
        # each side's score is its best evaluation up to step 100 (bf16 runs went on to 200)
        firsts = [LearningCurve.read_csv(folder / f"seed{s}" / "curve.csv").up_to(100).best
                  for s in (0, 1)]
        assert rows[label].split()[1] == "2"
        assert rows[label].endswith("per seed: " + ", ".join(f"{v:.2f}" for v in firsts))
    assert "Welch t-test bf16 vs fp32: t = " in out
    assert (tmp_path / "tiny-fp32-100" / "bf16_vs_fp32.png").is_file()

    # the bf16 side can be a results folder elsewhere (what `lexpol results --out` commits)
    write_results(tmp_path / "tiny", tmp_path / "committed")
    shutil.rmtree(tmp_path / "tiny")
    again = subprocess.run([sys.executable, SCRIPT, str(cfg), "--steps", "100", "--bf16-runs",
                            str(tmp_path / "committed")], check=True, capture_output=True,
                           text=True, timeout=600).stdout
    assert [line for line in again.splitlines() if line.startswith("bf16")] == [rows["bf16"]]


def test_refuses_an_experiment_that_is_not_bf16(tmp_path):
    cfg = tmp_path / "fp32.yaml"
    cfg.write_text(yaml.safe_dump({"name": "x", "methods": ["lexpol"], "out_dir": str(tmp_path)}))
    done = subprocess.run([sys.executable, SCRIPT, str(cfg)], capture_output=True, text=True)
    assert done.returncode != 0 and "not bf16" in done.stderr

import json
import subprocess
import sys

import pytest
import yaml
from conftest import COMMITTED_BUNDLE, ROOT

LEXPOL = [sys.executable, "-m", "lexpol.cli"]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*LEXPOL, *args], capture_output=True, text=True, cwd=ROOT, timeout=300)


def test_console_script_lists_every_command():
    out = subprocess.run([str(ROOT / ".venv" / "bin" / "lexpol"), "--help"], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    for command in ("train", "eval", "route", "up", "task", "topic", "demo", "experiment",
                    "results"):
        assert command in out.stdout


@pytest.mark.skipif(not COMMITTED_BUNDLE.is_dir(), reason="bundle not trained yet")
def test_route_json_gives_a_distribution_over_the_experts():
    out = run("route", str(COMMITTED_BUNDLE), "please open the drawer", "--json")
    assert out.returncode == 0, out.stderr
    routed = json.loads(out.stdout)
    assert len(routed["experts"]) == len(routed["weights"]) == 10
    assert sum(routed["weights"]) == pytest.approx(1.0, abs=1e-4)
    assert routed["read_as"] == "please open the drawer"  # its encoder has no +goal


def test_route_says_how_the_mt50_gate_read_and_classified_the_text():
    """The MT50 gate's encoder drops the start state: the text routes as what it was read as;
    its gate classifies texts into tasks, and route names the task (a gate over experts has
    none to name)."""
    out = run("route", "mt50-scripted-gate", "the door is shut: swing it open")
    assert out.returncode == 0, out.stderr
    first, *table = out.stdout.splitlines()
    assert first == "read as 'swing the door open'"
    assert table == run("route", "mt50-scripted-gate", "swing the door open").stdout.splitlines()
    # its gate classifies the text into a task, each task routed to its best controller
    assert table[0].startswith("classified as door-open-v3 (p = ")
    routed = json.loads(run("route", "mt50-scripted-gate", "unlock the door", "--json").stdout)
    assert routed["task"] == "door-unlock-v3" and routed["task_probability"] > 0.5
    assert "task" not in json.loads(run("route", str(COMMITTED_BUNDLE), "open the drawer",
                                         "--json").stdout)


@pytest.mark.skipif(not COMMITTED_BUNDLE.is_dir(), reason="bundle not trained yet")
def test_route_refuses_an_empty_text():
    out = run("route", str(COMMITTED_BUNDLE), "   ")
    assert out.returncode == 2
    assert "empty or whitespace" in out.stderr


def test_route_refuses_a_missing_bundle(tmp_path):
    out = run("route", str(tmp_path / "none"), "open the drawer")
    assert out.returncode == 2 and "is not a directory" in out.stderr


def test_defaults_round_trip_through_a_config_file(tmp_path):
    from lexpol.config import load_config
    from lexpol.gate_training import GateTrainConfig

    out = run("train", "--defaults", "gate")
    assert out.returncode == 0, out.stderr
    assert "# Adam learning rate of the gate." in out.stdout
    path = tmp_path / "gate.yaml"
    path.write_text(out.stdout)
    assert load_config(GateTrainConfig, path) == GateTrainConfig()
    assert yaml.safe_load(out.stdout)["algorithm"] == "gate"


def test_unknown_config_option_is_named(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("algorithm: gate\nlearning_rate: 0.1\n")
    out = run("train", str(path))
    assert out.returncode == 2 and "unknown option(s) ['learning_rate']" in out.stderr


def test_eval_plots_the_gate_weights_of_a_named_bundle(tmp_path):
    png, report = tmp_path / "gates.png", tmp_path / "report.json"
    out = run("eval", "mt10-lexpol-sac", "--benchmark", "reach-v3", "--episodes", "1",
              "--gate-plot", str(png), "--report", str(report))
    assert out.returncode == 0, out.stderr
    weights = json.loads(report.read_text())["gate_weights"]
    assert weights["tasks"] == ["reach-v3"] and len(weights["weights"][0]) == 4
    assert sum(weights["weights"][0]) == pytest.approx(1.0, abs=1e-4)
    assert png.stat().st_size > 1000


def test_an_unknown_bundle_name_lists_the_committed_ones():
    out = run("route", "no-such-bundle", "open the drawer")
    assert out.returncode == 2
    assert "no bundle 'no-such-bundle'" in out.stderr and "mt10-scripted-gate" in out.stderr


def test_train_with_seeds_reports_each_seed_and_copies_the_median_bundle(tmp_path):
    cfg = tmp_path / "gate.yaml"
    cfg.write_text(yaml.safe_dump({
        "algorithm": "gate", "benchmark": "reach-v3", "expert_tasks": ["reach-v3", "push-v3"],
        "episodes_per_task": 8, "batch_episodes": 4, "eval_every": 1000, "eval_episodes": 1}))
    out = run("train", str(cfg), "--out", str(tmp_path / "runs"), "--seeds", "0", "1",
              "--bundle", str(tmp_path / "bundle"))
    assert out.returncode == 0, out.stderr
    report = json.loads((tmp_path / "runs" / "seeds.json").read_text())
    assert sorted(report["seeds"]) == ["0", "1"] and report["median_seed"] in (0, 1)
    for seed in (0, 1):
        summary = json.loads((tmp_path / "runs" / f"seed{seed}" / "summary.json").read_text())
        assert report["seeds"][str(seed)] == summary["best_mean_success"]
    median = tmp_path / "runs" / f"seed{report['median_seed']}" / "bundle" / "manifest.json"
    assert (tmp_path / "bundle" / "manifest.json").read_text() == median.read_text()
    assert "per seed: seed 0" in out.stdout


@pytest.mark.parametrize("line, problem", [
    ("reach-v3 reach the goal", "found no tab"),
    ("reach-v3\t  ", "the text for 'reach-v3' is empty"),
    ("stack-v3\tstack the blocks", "task 'stack-v3' is not one of this policy's tasks"),
])
def test_eval_texts_refuses_a_malformed_line_by_its_number(tmp_path, line, problem):
    path = tmp_path / "texts.tsv"
    path.write_text(f"# task<TAB>text\nreach-v3\tgo to the goal\n{line}\n")
    out = run("eval", "mt10-scripted-gate", "--texts", str(path))
    assert out.returncode != 0
    assert f"{path}:3: " in out.stderr and problem in out.stderr
    assert "Traceback" not in out.stderr


def test_eval_texts_drives_each_task_with_each_line(tmp_path):
    """Every line gets its own success, in file order, and the printed mean is theirs."""
    path, report = tmp_path / "texts.tsv", tmp_path / "report.json"
    path.write_text("reach-v3\tReach the goal position.\n"
                    "drawer-close-v3\tPush the drawer shut.\n"
                    "drawer-close-v3\tPull the drawer open.\n")
    out = run("eval", "mt10-scripted-gate", "--texts", str(path), "--episodes", "2",
              "--report", str(report))
    assert out.returncode == 0, out.stderr
    lines = json.loads(report.read_text())["lines"]
    assert [(x["task"], x["text"]) for x in lines] == [
        ("reach-v3", "Reach the goal position."), ("drawer-close-v3", "Push the drawer shut."),
        ("drawer-close-v3", "Pull the drawer open.")]
    mean = sum(x["success"] for x in lines) / 3
    assert f"mean success {mean:.3f} over 3 texts" in out.stdout
    assert lines[1]["success"] == 1.0


def test_train_threads_must_be_positive(tmp_path):
    out = run("distill", "--threads", "0", str(tmp_path / "none.yaml"))
    assert out.returncode == 2 and "--threads: must be >= 1, not 0" in out.stderr


def test_copying_a_bundle_onto_itself_keeps_it_and_onto_another_folder_replaces_that(tmp_path):
    """--bundle may name the run's own bundle folder: removing the destination first used to
    delete the bundle there."""
    from lexpol.cli import copy_bundle

    source = tmp_path / "run" / "bundle"
    source.mkdir(parents=True)
    (source / "manifest.json").write_text("{}")
    copy_bundle(source, tmp_path / "run" / ".." / "run" / "bundle")
    assert (source / "manifest.json").read_text() == "{}"
    other = tmp_path / "other"
    other.mkdir()
    (other / "stale.json").write_text("old")
    copy_bundle(source, other)
    assert sorted(p.name for p in other.iterdir()) == ["manifest.json"]

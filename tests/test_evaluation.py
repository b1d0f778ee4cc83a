import numpy as np
import pytest

from lexpol.envs import make_vector_env
from lexpol.evaluation import (
    EvalResult,
    LearningCurve,
    compare_methods,
    evaluate,
    mean_curve,
    mean_stderr,
    plot_curves,
)
from lexpol.experts import ScriptedExperts


def test_evaluate_counts_episodes_per_task():
    """The scripted reach controller solves reach; zero actions solve neither task."""
    envs = make_vector_env("reach-v3,peg-insert-side-v3", seed=4, terminate_on_success=True)
    reach = ScriptedExperts(["reach-v3"])
    result = evaluate(lambda o: reach.actions(o)[0], envs, episodes=2, reset_seed=4)
    assert result.per_task["reach-v3"] == 1.0
    assert result.per_task["peg-insert-side-v3"] == 0.0
    idle = evaluate(lambda o: np.zeros((len(o), 4)), envs, episodes=1)
    assert idle.mean == 0.0
    envs.close()


def test_curve_protocol_score_csv_and_plot(tmp_path):
    curve = LearningCurve()
    for step, s in [(0, 0.1), (10, 0.7), (20, 0.5)]:
        curve.add(step, EvalResult({"a": s, "b": s / 2}))
    assert curve.best == pytest.approx(0.525)  # best mean over evaluations, not the last
    curve.write_csv(tmp_path / "c.csv")
    back = LearningCurve.read_csv(tmp_path / "c.csv")
    assert back.steps == [0, 10, 20] and back.best == pytest.approx(0.525)
    plot_curves({"x": [curve, back]}, tmp_path / "c.png")
    assert (tmp_path / "c.png").stat().st_size > 1000


def test_mean_curve_goes_past_an_unfinished_seed(tmp_path):
    done, running = LearningCurve(), LearningCurve()
    for step, s in [(0, 0.0), (10, 0.4), (20, 0.8)]:
        done.add(step, EvalResult({"a": s}))
    running.add(0, EvalResult({"a": 0.2}))
    steps, mu, n_all = mean_curve([done, running])
    assert list(steps) == [0, 10, 20] and n_all == 1
    assert mu == pytest.approx([0.1, 0.4, 0.8])  # later steps average only the seeds there
    plot_curves({"x": [done, running]}, tmp_path / "c.png")
    assert (tmp_path / "c.png").stat().st_size > 1000


def test_mean_stderr_and_welch_bonferroni():
    m, se = mean_stderr([0.2, 0.4, 0.6])
    assert m == pytest.approx(0.4) and se == pytest.approx(0.2 / np.sqrt(3))
    assert mean_stderr([0.5]) == (0.5, 0.0)
    rows = compare_methods({"lexpol": [0.9, 0.92, 0.88, 0.91], "mtsac": [0.1, 0.15, 0.12, 0.11],
                            "care": [0.89, 0.93, 0.87, 0.9]}, reference="lexpol")
    by = {r["method"]: r for r in rows}
    assert by["mtsac"]["significant"] and not by["care"]["significant"]
    assert by["care"]["p_bonferroni"] == pytest.approx(min(1.0, 2 * by["care"]["p"]))


def test_median_seed_is_the_lower_middle_one_by_score():
    from lexpol.evaluation import median_seed

    assert median_seed({0: 1.0, 1: 0.0, 2: 0.5}) == 2
    assert median_seed({0: 1.0, 1: 0.0, 2: 1.0, 3: 0.5}) == 3  # ranked 1, 3, 0, 2
    assert median_seed({4: 0.7}) == 4


def test_expert_by_task_matrix_is_written_as_csv_and_heatmap(tmp_path):
    import csv

    from lexpol.routing import write_matrix

    tasks = [f"task-{i}-v3" for i in range(50)]
    experts = [f"expert-{i}-v3" for i in range(50)]
    matrix = np.random.default_rng(0).uniform(size=(50, 50)).round(2)
    png = write_matrix(tasks, experts, matrix, tmp_path / "m.csv")
    rows = list(csv.reader(open(tmp_path / "m.csv")))
    assert rows[0] == ["task", *experts]
    assert [r[0] for r in rows[1:]] == tasks
    np.testing.assert_allclose(np.array([[float(v) for v in r[1:]] for r in rows[1:]]), matrix)
    assert png == tmp_path / "m.png" and png.stat().st_size > 10_000


def test_the_ceiling_drives_each_task_with_its_own_expert_and_needs_task_named_experts():
    """`lexpol eval --ceiling`: each task's own scripted controller alone, beside the gate; a
    bundle whose experts are not named by task is refused by name."""
    import pytest

    from lexpol.bundle import BundleError
    from lexpol.bundle_eval import evaluate_bundle

    report = evaluate_bundle("mt10-scripted-gate", benchmark="drawer-open-v3", episodes=2,
                             ceiling=True, log=lambda line: None)
    ceiling = report["ceiling"]
    assert list(ceiling["per_task"]) == ["drawer-open-v3"] and ceiling["mean"] == 1.0
    assert ceiling["gate_over_ceiling"] == report["success_canonical"]["mean"]
    assert report["success_canonical"]["per_task"] == {
        "drawer-open-v3": report["success_canonical"]["mean"]}  # one task: its mean is the mean
    with pytest.raises(BundleError, match="needs an expert named by each task"):
        evaluate_bundle("mt10-distilled", benchmark="drawer-open-v3", episodes=1, ceiling=True,
                        log=lambda line: None)

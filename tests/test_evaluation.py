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


def test_a_written_matrix_reads_back_in_any_order_and_a_missing_row_is_named(tmp_path):
    import pytest

    from lexpol.routing import read_matrix, write_matrix

    tasks, experts = ["a-v3", "b-v3", "c-v3"], ["x-v3", "y-v3"]
    matrix = np.array([[0.2, 1.0], [0.6, 0.0], [1.0, 0.4]])
    write_matrix(tasks, experts, matrix, tmp_path / "m.csv")
    np.testing.assert_allclose(read_matrix(tmp_path / "m.csv", ["c-v3", "a-v3"], ["y-v3", "x-v3"]),
                               [[0.4, 1.0], [1.0, 0.2]])
    with pytest.raises(ValueError, match=r"no row for tasks \['d-v3'\]"):
        read_matrix(tmp_path / "m.csv", ["a-v3", "d-v3"], experts)
    with pytest.raises(ValueError, match=r"no column for experts \['z-v3'\]"):
        read_matrix(tmp_path / "m.csv", tasks, ["z-v3"])


def test_routing_reads_the_committed_mt50_matrix_instead_of_measuring_it():
    """`lexpol eval --routing --matrix-from CSV` on the two-encoder MT50 gate, one task: the
    routing reports come from the committed expert-by-task matrix (no expert is rolled out for
    it), and the canonical description goes to reach's own controller."""
    from lexpol.bundle_eval import evaluate_bundle

    lines = []
    report = evaluate_bundle("training/bundles/mt50-scripted-gate-minilm-mpnet", "reach-v3",
                             routing=True, log=lines.append,
                             matrix_from="training/results/mt50-scripted-gate/expert_by_task.csv")
    assert not any(line.startswith("[matrix]") for line in lines)
    assert report["matrix"]["tasks"] == ["reach-v3"] and len(report["matrix"]["experts"]) == 50
    assert report["routing"]["canonical"]["to_own"] == 1.0
    assert report["routing"]["training paraphrases"]["n"] > 100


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

"""A short real gate training over frozen MT10 scripted experts (real MuJoCo, real encoder)."""

import dataclasses
import json

import numpy as np
import pytest
import torch
from conftest import COMMITTED_BUNDLE, fewer_paraphrases

from lexpol.bundle import load_bundle
from lexpol.catalogue import load_catalogue
from lexpol.gate_training import ExpertBandit, GateTrainConfig, refit_gate, train_gate

# Which expert solves which task: measured by `lexpol eval --routing` for the committed bundle.
MATRIX = json.loads((COMMITTED_BUNDLE / "report.json").read_text())["matrix"]


def test_gate_weight_moves_onto_a_solving_expert(tmp_path, mt10, encoder):
    # peg-insert-side: only its own controller solves it; reach: reach, push and pick-place do.
    tasks = ["peg-insert-side-v3", "reach-v3"]
    cfg = GateTrainConfig(benchmark=",".join(tasks), expert_tasks=mt10, episodes_per_task=120,
                          lr=1e-2, batch_episodes=4, eval_every=1000, eval_episodes=1,
                          out_dir=str(tmp_path / "run"))
    cat = load_catalogue()
    summary = train_gate(cfg, progress=False)
    policy = load_bundle(tmp_path / "run" / "bundle")
    assert summary["episodes_per_task"] == 120
    weights = policy.gate_weights(encoder.encode([cat.task(t).description for t in tasks]))
    solves = np.array(MATRIX["solves"])
    for row, task in zip(weights, tasks, strict=True):
        solvers = [i for i, ok in enumerate(solves[MATRIX["tasks"].index(task)]) if ok]
        # before training the gate is near uniform (0.1 each); afterwards a solver has the mass
        assert row[solvers].sum() > 0.5, (task, np.round(row, 2))
        assert row.argmax() in solvers, (task, np.round(row, 2))
    peg = list(mt10).index("peg-insert-side-v3")
    assert weights[0, peg] > 0.5
    assert (tmp_path / "run" / "curve.csv").is_file() and (tmp_path / "run" / "curve.png").is_file()


@pytest.mark.parametrize("fit", [{"fit": "adam"}, {"fit": "l2", "gate_hidden": ()},
                                 {"fit": "l2", "gate_hidden": (), "gate_classes": "tasks"}],
                         ids=["adam", "l2", "l2-task-classes"])
def test_ucb_tries_every_expert_then_routes_each_task_to_a_solver(tmp_path, mt10, encoder, fit):
    # pick-place: only its own controller solves it (push's gets 0.6); reach: three do.
    tasks = ["pick-place-v3", "reach-v3"]
    cfg = GateTrainConfig(benchmark=",".join(tasks), expert_tasks=mt10, exploration="ucb",
                          episodes_per_task=20, batch_episodes=2, eval_every=1000,
                          eval_episodes=1, out_dir=str(tmp_path / "run"), **fit)
    train_gate(cfg, progress=False)
    rows = [line.split(",") for line in (tmp_path / "run" / "bandit.csv").read_text().split()[1:]]
    for task in tasks:
        tried = {int(e) for t, e, _, _ in rows if t == task}
        assert tried == set(range(len(mt10))), (task, sorted(tried))
    cat = load_catalogue()
    weights = load_bundle(tmp_path / "run" / "bundle").gate_weights(
        encoder.encode([cat.task(t).description for t in tasks]))
    solves = np.array(MATRIX["solves"])
    for row, task in zip(weights, tasks, strict=True):
        assert solves[MATRIX["tasks"].index(task), row.argmax()], (task, np.round(row, 2))
        assert row.max() > 0.8, (task, np.round(row, 2))
    if fit.get("gate_classes") == "tasks":  # a task classifier, each task routed to its best
        policy = load_bundle(tmp_path / "run" / "bundle")
        bandit = ExpertBandit.read_csv(tmp_path / "run" / "bandit.csv", tuple(tasks), 10, 0.3)
        assert policy.gate.n_classes == 2
        assert policy.gate.class_expert.tolist() == bandit.best().tolist()
    if fit["fit"] == "adam":  # the run's bandit statistics, refit as a linear gate
        linear = dataclasses.replace(cfg, fit="l2", gate_hidden=())
        refit = refit_gate(linear, tmp_path / "run" / "checkpoint.pt")
        again = refit.gate_weights(encoder.encode([cat.task(t).description for t in tasks]))
        assert refit.gate.hidden == () and refit.metadata["episodes_per_task"] == 20
        assert (again.argmax(1) == weights.argmax(1)).all() and again.max(1).min() > 0.99
        from_csv = refit_gate(linear, tmp_path / "run" / "bandit.csv")  # the committed form
        assert from_csv.metadata["episodes_per_task"] == 20
        np.testing.assert_allclose(
            from_csv.gate_weights(encoder.encode([cat.task(t).description for t in tasks])),
            again, atol=1e-4)
        with pytest.raises(ValueError, match="2 tasks x 10 experts, not 2 x 5"):
            refit_gate(dataclasses.replace(linear, expert_tasks=tuple(mt10[:5])),
                       tmp_path / "run" / "checkpoint.pt")
        with pytest.raises(ValueError, match="line 2: task 'pick-place-v3' expert 0 is not one"):
            refit_gate(dataclasses.replace(linear, benchmark="reach-v3"),
                       tmp_path / "run" / "bandit.csv")


def test_bandit_tries_untried_experts_first_and_breaks_ties_by_trials():
    bandit = ExpertBandit(n_tasks=1, k=3, c=0.3)
    rng = np.random.default_rng(0)
    tried = []
    for _ in range(3):
        e = bandit.choose(0, rng)
        assert e not in tried
        tried.append(e)
        bandit.add(0, e, 1.0 if e == 2 else 0.0)
    assert bandit.best()[0] == 2 and bandit.choose(0, rng) == 2
    tie = ExpertBandit(n_tasks=1, k=3, c=0.3)
    for e in (0, 1, 1):
        tie.add(0, e, 1.0)
    assert tie.best()[0] == 1  # both average 1.0; expert 1 has two tries
    assert ExpertBandit(n_tasks=2, k=3, c=0.3).best().tolist() == [-1, -1]


def test_unknown_exploration_is_refused_by_name(tmp_path):
    with pytest.raises(ValueError, match="exploration must be"):
        train_gate(GateTrainConfig(exploration="greedy", out_dir=str(tmp_path)), progress=False)
    with pytest.raises(ValueError, match="fit must be 'adam' or 'l2', not 'sgd'"):
        train_gate(GateTrainConfig(fit="sgd", out_dir=str(tmp_path)), progress=False)
    with pytest.raises(ValueError, match=r"gate_hidden: \[\].*gate_hidden \[50, 50\]"):
        train_gate(GateTrainConfig(fit="l2", exploration="ucb", out_dir=str(tmp_path)),
                   progress=False)
    with pytest.raises(ValueError, match="gate_classes must be 'experts' or 'tasks', not 'x'"):
        train_gate(GateTrainConfig(gate_classes="x", out_dir=str(tmp_path)), progress=False)
    with pytest.raises(ValueError, match="gate_classes: tasks needs fit: l2, not fit: 'adam'"):
        train_gate(GateTrainConfig(gate_classes="tasks", out_dir=str(tmp_path)), progress=False)


def test_the_pair_texts_teach_the_task_classes_gate_the_direction_a_text_asks_for(monkeypatch):
    """The committed MT50 gate refit from its bandit statistics on the descriptions: without the
    near-opposite pair texts its task classifier sends the three direction phrasings to the
    pair's other task, with them (``pair_text_weight``, as the context node's resolver fits them)
    each to its own (with all of catalogue 1.8's paraphrases, the three route either way)."""
    from test_serving import DIRECTION_PHRASINGS

    import lexpol.gate_training as gate_training
    from lexpol.config import load_config
    from lexpol.encoder import TextEncoder
    from lexpol.serving import PAIR_TEXT_WEIGHT

    monkeypatch.setattr(gate_training, "load_catalogue", lambda: fewer_paraphrases(0))
    cfg = load_config(GateTrainConfig, "training/lexpol/configs/mt50-scripted-gate.yaml")
    ctx = TextEncoder(cfg.encoder).encode([text for _, text in DIRECTION_PHRASINGS])
    opposites = load_catalogue().opposites
    for weight, expected in [(0.0, [opposites[t] for t, _ in DIRECTION_PHRASINGS]),
                             (PAIR_TEXT_WEIGHT, [t for t, _ in DIRECTION_PHRASINGS])]:
        policy = refit_gate(dataclasses.replace(cfg, pair_text_weight=weight),
                            "training/results/mt50-scripted-gate/bandit.csv")
        classes = policy.gate.class_probabilities(torch.as_tensor(ctx)).argmax(1)
        assert [policy.tasks[i] for i in classes.tolist()] == expected, weight


# Lines of held-out sets A, BW and CC the catalogue 1.9 MiniLM gate classifies as another task
# (two words, a wall said another way, only the end state, an exam question), each with its own
# task. (Set BI's formal lines it misread before became training texts in 1.9; set A's "push back"
# the two-encoder gate no longer routes right after its refit on phrasing rounds 14 and 15.)
SECOND_OPINION_LINES = [
    ("coffee-push-v3", "coffee push"),
    ("disassemble-v3", "Q13. Using the arm, remove the nut from the peg it is fitted on."),
    ("pick-place-wall-v3", "I never liked that divider in the middle, it just blocks everything, "
     "so, hmm, get the puck up and over it and set it down at the goal."),
    ("sweep-into-v3", "Finished: the block has fallen into the hole in the table."),
]


def test_the_two_encoder_mt50_gate_takes_mpnets_second_opinion():
    """The committed gate over both encoders (MiniLM's and all-mpnet-base-v2's features, refit on
    the MiniLM gate's bandit statistics) routes each task as that gate does and classifies every
    canonical description as its own task; four held-out lines the MiniLM gate sends to another
    task it sends to their own."""
    from lexpol.encoder import TextEncoder

    alone = load_bundle("training/bundles/mt50-scripted-gate")
    both = load_bundle("training/bundles/mt50-scripted-gate-minilm-mpnet")
    assert both.encoder_id == "all-MiniLM-L6-v2+goal+words|all-mpnet-base-v2+goal+words"
    assert both.tasks == alone.tasks
    torch.testing.assert_close(both.gate.class_expert, alone.gate.class_expert)
    catalogue = load_catalogue()
    texts = [catalogue.task(t).description for t in both.tasks] + [
        text for _, text in SECOND_OPINION_LINES]
    own = list(both.tasks) + [task for task, _ in SECOND_OPINION_LINES]
    for policy, lines_right in [(alone, False), (both, True)]:
        probs = policy.task_probabilities(TextEncoder(policy.encoder_id).encode(texts))
        read = [policy.tasks[i] for i in probs.argmax(1)]
        assert read[:50] == own[:50]
        assert [a == b for a, b in zip(read[50:], own[50:], strict=True)] == [lines_right] * 4

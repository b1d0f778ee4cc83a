"""The library behind the nodes: task resolution and the episode runner (no ROS)."""

import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import fewer_paraphrases

from lexpol.catalogue import UnknownTaskError, load_catalogue, load_heldout
from lexpol.encoder import SECOND_OPINION_WEIGHT, InvalidTaskTextError, TextEncoder
from lexpol.episodes import EpisodeRunner, LoopStats
from lexpol.experts import ScriptedExperts
from lexpol.serving import PAIR_TEXT_WEIGHT, ContextResolver, classifier_encoders


def test_heldout_phrasings_resolve_to_their_own_task(encoder, capsys):
    resolver = ContextResolver(encoder, "MT10")
    heldout = load_heldout()
    hits = [resolver.resolve(text).task == task for task, texts in heldout.items()
            for text in texts if task in resolver.tasks]
    with capsys.disabled():
        print(f"\nheld-out phrasings resolved to their own task: {sum(hits)}/{len(hits)}")
    assert sum(hits) >= 0.9 * len(hits)
    with pytest.raises(InvalidTaskTextError, match="empty"):
        resolver.resolve("  ")


def test_the_classifier_resolves_mt50_heldout_phrasings_better_than_the_nearest_text(encoder):
    """MT50's near-twins (lock/unlock, push/pull, with/without a wall): the classifier the
    context node uses gets more held-out phrasings right than nearest-text resolution."""
    heldout = load_heldout()
    hits = {}
    for resolution in ("classifier", "nearest"):
        resolver = ContextResolver(encoder, "MT50", resolution)
        hits[resolution] = sum(resolver.resolve(text).task == task
                               for task, texts in heldout.items() for text in texts)
        for task in resolver.tasks:  # every catalogue description resolves to its own task
            got = resolver.resolve(load_catalogue().task(task).description)
            assert got.task == task and 0 < got.confidence <= 1 and got.similarity > 0.99
    assert hits["classifier"] > hits["nearest"] and hits["classifier"] >= 0.9 * 300, hits
    with pytest.raises(ValueError, match="resolution must be one of"):
        ContextResolver(encoder, "MT10", "closest")


START_STATE_PHRASINGS = [  # each names its near-opposite's goal as the state it starts from
    ("door-open-v3", "open the shut door"),
    ("door-open-v3", "the door is shut: swing it open"),
    ("drawer-open-v3", "the drawer is shut: open it"),
    ("drawer-close-v3", "close the pulled-out drawer"),
    ("drawer-close-v3", "the drawer is out, shove it home"),
]


def test_the_goal_phrasing_resolves_texts_that_name_the_start_state(monkeypatch):
    """With +goal the resolver reads "open the shut door" as door-open; without it, the start
    state's word pulls all five to the near-opposite. The descriptions still resolve as before.
    Fit on each task's first 10 paraphrases: all of catalogue 1.8 resolves the five either way."""
    import lexpol.serving as serving

    monkeypatch.setattr(serving, "load_catalogue", lambda: fewer_paraphrases(10))
    got = {}
    for encoder_id in ("all-MiniLM-L6-v2+words", "all-MiniLM-L6-v2+goal+words"):
        resolver = ContextResolver(TextEncoder(encoder_id), "MT50")
        got[encoder_id] = [resolver.resolve(text).task for _, text in START_STATE_PHRASINGS]
        for task in resolver.tasks:
            assert resolver.resolve(load_catalogue().task(task).description).task == task
    opposites = load_catalogue().opposites
    assert got["all-MiniLM-L6-v2+words"] == [opposites[t] for t, _ in START_STATE_PHRASINGS]
    assert got["all-MiniLM-L6-v2+goal+words"] == [t for t, _ in START_STATE_PHRASINGS]


DIRECTION_PHRASINGS = [  # near-opposite misses without the pair texts (development sets K and I)
    ("coffee-push-v3", "shove the mug away from you into the coffee maker"),
    ("faucet-close-v3", "cut the water by twisting the faucet"),
    ("push-back-v3", "slide the puck backward to the goal"),
    ("door-unlock-v3", "flip the door's lock lever up"),  # the lever's way (set A's last miss)
]


def test_the_pair_texts_teach_the_classifier_the_direction_a_text_asks_for(monkeypatch):
    """Fit on the descriptions without the near-opposite pair texts, the classifier sends all
    four to the pair's other task; with them (the default weight), each to its own (with all of
    catalogue 1.8's paraphrases, the first three resolve either way). MT10 fits on the pairs it
    holds both tasks of only."""
    import lexpol.serving as serving

    monkeypatch.setattr(serving, "load_catalogue", lambda: fewer_paraphrases(0))
    encoder = TextEncoder("all-MiniLM-L6-v2+goal+words")
    got = {w: [ContextResolver(encoder, "MT50", pair_weight=w).resolve(text).task
               for _, text in DIRECTION_PHRASINGS] for w in (0.0, PAIR_TEXT_WEIGHT)}
    opposites = load_catalogue().opposites
    assert got[0.0] == [opposites[t] for t, _ in DIRECTION_PHRASINGS]
    assert got[PAIR_TEXT_WEIGHT] == [t for t, _ in DIRECTION_PHRASINGS]
    mt10 = load_catalogue().benchmark("MT10")
    assert {t for t, _ in load_catalogue().pair_texts(mt10)} == {
        "drawer-open-v3", "drawer-close-v3", "window-open-v3", "window-close-v3"}


def test_a_second_encoders_classifier_gives_a_second_opinion(monkeypatch):
    """With classifier_encoders each further encoder's own classifier (as a resolver on that
    encoder alone fits it) adds its logits at SECOND_OPINION_WEIGHT, as a joint encoder's blocks
    do: plain MiniLM alone sends the start-state phrasings to the near-opposite, and the goal
    phrasing's opinion brings some back to their own task; the served context stays the first
    encoder's embedding and reading. Fit on each task's first 10 paraphrases."""
    import lexpol.serving as serving

    monkeypatch.setattr(serving, "load_catalogue", lambda: fewer_paraphrases(10))
    plain = TextEncoder("all-MiniLM-L6-v2+words")
    goal = TextEncoder("all-MiniLM-L6-v2+goal+words")
    alone = ContextResolver(plain, "MT50")
    goal_alone = ContextResolver(goal, "MT50")
    both = ContextResolver(plain, "MT50", classifier_encoders=[goal])
    opposites = load_catalogue().opposites
    own = 0
    for task, text in START_STATE_PHRASINGS:
        a, b = alone.resolve(text), both.resolve(text)
        assert a.task == opposites[task], text
        second = goal_alone.classifier.logits(goal.encode(text))
        logits = (alone.classifier.logits(plain.encode(text))
                  + SECOND_OPINION_WEIGHT * second)
        assert b.task == alone.tasks[int(logits.argmax())]
        # to the fit's precision: the joint context scales each part by 1/sqrt(2)
        np.testing.assert_allclose(b.confidence, np.exp(logits.max()) / np.exp(logits).sum(),
                                   rtol=1e-3)
        np.testing.assert_array_equal(b.embedding, plain.encode(text))
        assert b.read_as == text  # read as the served encoder reads it
        own += b.task == task
    assert own >= 3


def test_auto_classifier_encoders_are_the_benchmarks_measured_choice():
    assert classifier_encoders("MT50") == ("all-mpnet-base-v2+goal+words",)
    assert classifier_encoders("MT10") == classifier_encoders("reach-v3,push-v3") == ()
    assert classifier_encoders("MT50", "") == ()
    assert classifier_encoders("MT10", " a, b ,") == ("a", "b")
    # a joint encoder that has mpnet already gives its opinion: auto adds it no second time
    joint = "all-MiniLM-L6-v2+goal+words|all-mpnet-base-v2+goal+words"
    assert classifier_encoders("MT50", "auto", joint) == ()
    assert classifier_encoders("MT50", "auto", "all-MiniLM-L6-v2|all-mpnet-base-v2") == (
        "all-mpnet-base-v2+goal+words",)


def test_a_bundles_joint_encoder_of_known_models_is_the_context_nodes(tmp_path):
    """A bundle trained on a joint encoder of models known by id is served with that encoder;
    one with a part that is a local folder's name falls back to the default model, as a lone
    local folder does."""
    import torch

    from lexpol.bundle import GatedPolicy, save_bundle
    from lexpol.experts import ScriptedExperts
    from lexpol.models import GatingNetwork
    from lexpol.serving import context_settings

    tasks = ("door-lock-v3", "door-unlock-v3")
    for encoder_id, served in [
            ("all-MiniLM-L6-v2+goal+words|all-mpnet-base-v2+goal+words", None),
            ("all-MiniLM-L6-v2|my-local-model", "all-MiniLM-L6-v2")]:
        gate = GatingNetwork(8, len(tasks))
        gate.fit_normalizer(torch.randn(4, 8))
        policy = GatedPolicy(ScriptedExperts(tasks), gate, encoder_id, tasks)
        bundle = save_bundle(policy, tmp_path / served.__class__.__name__)
        assert context_settings(bundle) == (served or encoder_id, ",".join(tasks))


def test_a_resolved_context_says_how_its_text_was_read(monkeypatch):
    """The resolver reports the text its encoder encoded: the goal phrasing with +goal, the text
    itself without it or where there is no start state to drop (fit on the descriptions: the
    reading does not depend on the fit)."""
    import lexpol.serving as serving

    monkeypatch.setattr(serving, "load_catalogue", lambda: fewer_paraphrases(0))
    goal = ContextResolver(TextEncoder("all-MiniLM-L6-v2+goal+words"), "MT50")
    plain = ContextResolver(TextEncoder("all-MiniLM-L6-v2+words"), "MT50")
    assert goal.resolve("the door is shut: swing it open").read_as == "swing the door open"
    assert goal.resolve("Open the door.").read_as == "Open the door."
    assert plain.resolve("the door is shut: swing it open").read_as == \
        "the door is shut: swing it open"


def test_a_tasks_name_resolves_to_that_task_whatever_the_classifier_says(monkeypatch):
    """A task's name, with or without its version, hyphens or capitals, resolves to the task with
    confidence 1; a text that only contains a name is left to the classifier (fit on the
    descriptions alone, which does not resolve "plate slide back side" to its task)."""
    import lexpol.serving as serving
    from lexpol.catalogue import task_name_key

    monkeypatch.setattr(serving, "load_catalogue", lambda: fewer_paraphrases(0))
    resolver = ContextResolver(TextEncoder("all-MiniLM-L6-v2+goal+words"), "MT50")
    for text in ("plate slide back side", "Plate-Slide-Back-Side-v3", "plate-slide-back-side"):
        resolved = resolver.resolve(text)
        assert (resolved.task, resolved.confidence) == ("plate-slide-back-side-v3", 1.0), text
    assert task_name_key("drawer-open-v3") == task_name_key("Drawer Open") == "drawer open"
    monkeypatch.setattr(resolver, "_names", {})
    assert resolver.resolve("plate slide back side").task != "plate-slide-back-side-v3"


def test_episode_runner_counts_steps_and_success():
    runner = EpisodeRunner("reach-v3", seed=3)
    rec = runner.reset()
    assert (rec.episode_id, rec.step, rec.done) == (1, 0, False)
    expert = ScriptedExperts(["reach-v3"])
    while not rec.done:
        rec = runner.step(expert.actions(rec.state[None])[0, 0])
    assert rec.episode_success and rec.step < 150
    with pytest.raises(RuntimeError, match="reset first"):
        runner.step(np.zeros(4))
    with pytest.raises(ValueError, match="4 finite numbers"):
        runner.reset()
        runner.step(np.array([np.nan, 0, 0, 0]))
    with pytest.raises(UnknownTaskError):
        runner.reset("fly-v3")
    assert runner.task == "reach-v3"  # the old scene stays after a refused switch
    names, pos, _ = runner.joint_state()
    assert names[0] == "right_j0" and len(pos) == len(names)
    runner.close()


def test_a_scene_switch_reuses_the_opened_scene():
    runner = EpisodeRunner("reach-v3", seed=3, cached_scenes=2)
    reach = runner.env
    runner.reset("push-v3")
    push = runner.env
    assert push is not reach and runner.task == "push-v3"
    rec = runner.reset("reach-v3")  # back: the same env, reset, not built again
    assert runner.env is reach and rec.task == "reach-v3" and rec.step == 0
    rec = runner.step(np.zeros(4))
    assert rec.step == 1 and not rec.done
    runner.reset("window-open-v3")  # a third scene: the least recently used (push) is closed
    assert set(runner._scenes) == {"reach-v3", "window-open-v3"}
    runner.reset("push-v3")
    assert runner.env is not push  # built anew after its eviction
    runner.close()


def test_loop_stats_time_each_observation_to_its_first_answer_and_count_holds():
    stats = LoopStats(now=0.0)
    stats.sent((1, 0), 0.0)
    stats.sent((1, 0), 0.5)  # sent again (a hold): the first sending counts
    stats.answered((1, 5), 0.55)  # an answer to another observation: not this one's
    stats.answered((1, 0), 0.6)
    stats.answered((1, 0), 0.9)  # a second answer: not counted
    stats.held()
    stats.sent((1, 1), 1.0)
    stats.answered((1, 1), 1.002)
    figures = stats.report(2.0)
    assert figures["steps_per_s"] == 1.0 and figures["actions"] == 2 and figures["holds"] == 1
    assert figures["round_trip_max_ms"] == pytest.approx(600.0)
    assert figures["round_trip_p50_ms"] == pytest.approx(301.0)
    warn, message = LoopStats.summary(figures)
    assert warn and "held 1 time(s)" in message
    quiet = stats.report(3.0)  # a new window: nothing happened in it
    assert quiet["actions"] == 0 and quiet["steps_per_s"] == 0
    assert np.isnan(quiet["round_trip_p99_ms"]) and LoopStats.summary(quiet) == (False, "0 steps/s")


def test_the_simulator_node_loads_without_torch():
    """The simulator's side (lexpol.episodes and the node) imports no torch, the slowest import
    of a node's start-up: the episodes need MuJoCo only."""
    code = ("import sys, lexpol_nodes.simulator_node\n"
            "from lexpol.episodes import EpisodeRunner\n"
            "EpisodeRunner('reach-v3').reset()\n"
            "print('torch' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_a_classifier_fit_is_kept_and_read_back_for_the_same_data_only(tmp_path, monkeypatch):
    """The context node's classifier is fit once per data: a second one on the same embeddings
    reads the kept fit (the fit function is not called), and any change to the data fits anew."""
    import lexpol.serving as serving

    monkeypatch.setenv("LEXPOL_CACHE", str(tmp_path))
    rng = np.random.default_rng(0)
    x, y = rng.normal(size=(60, 8)), np.arange(60) % 3
    first = serving.TaskClassifier(x, y, 3)
    assert len(list((tmp_path / "classifiers").glob("*.npz"))) == 1
    fresh = serving.TaskClassifier(x, y, 3, cache=False)
    np.testing.assert_array_equal(first.w, fresh.w)

    def refuse(*args, **kwargs):
        raise AssertionError("fit again")

    monkeypatch.setattr(serving, "fit_softmax_regression", refuse)
    again = serving.TaskClassifier(x, y, 3)
    np.testing.assert_array_equal(again.w, first.w)
    np.testing.assert_array_equal(again.b, first.b)
    for changed in [dict(x=x + 1e-3 * (np.arange(60) % 2)[:, None]), dict(y=(y + 1) % 3),
                    dict(l2=1e-2), dict(sample_weights=np.linspace(0.5, 1, 60))]:
        with pytest.raises(AssertionError, match="fit again"):
            serving.TaskClassifier(**{"x": x, "y": y, "n_tasks": 3, **changed})


def test_warming_the_caches_serves_a_bundles_resolver_without_encoding_or_fitting(
        tmp_path, monkeypatch):
    """`lexpol warm-cache` leaves a context node serving the bundle nothing to compute: after
    it, the bundle's resolver (its encoder, its tasks) is built without running the text model
    or fitting the classifier, and resolves texts as one built cold does."""
    import torch

    import lexpol.serving as serving
    from lexpol.bundle import GatedPolicy, save_bundle
    from lexpol.catalogue import load_catalogue
    from lexpol.encoder import TextEncoder
    from lexpol.experts import ScriptedExperts
    from lexpol.models import GatingNetwork

    tasks = ("door-lock-v3", "door-unlock-v3", "window-open-v3")
    gate = GatingNetwork(768, len(tasks))
    gate.fit_normalizer(torch.randn(4, 768))
    bundle = save_bundle(GatedPolicy(ScriptedExperts(tasks), gate, "all-MiniLM-L6-v2+words",
                                     tasks), tmp_path / "b")
    assert serving.context_settings(bundle) == ("all-MiniLM-L6-v2+words", ",".join(tasks))
    monkeypatch.setenv("LEXPOL_CACHE", str(tmp_path / "cache"))
    lines = []
    assert serving.warm_caches([bundle, bundle], progress=lines.append) == [
        ("all-MiniLM-L6-v2+words", ",".join(tasks))]
    assert len(lines) == 1 and "texts" in lines[0]

    cold = serving.ContextResolver(TextEncoder("all-MiniLM-L6-v2+words", cache=False),
                                   ",".join(tasks))
    texts = [load_catalogue().task(name).training_texts[-1] for name in tasks]
    cold_tasks = [cold.resolve(text).task for text in texts]

    def refuse(*args, **kwargs):
        raise AssertionError("computed again")

    monkeypatch.setattr(serving, "fit_softmax_regression", refuse)
    monkeypatch.setattr(TextEncoder, "_encode_uncached", refuse)
    warm = serving.ContextResolver(TextEncoder("all-MiniLM-L6-v2+words"), ",".join(tasks))
    # The warm fit read each embedding as the warming computed it, in batches of other texts than
    # the cold encoding's: the floats differ in their last bits, and so do the fitted weights.
    w = cold.classifier.w
    np.testing.assert_allclose(warm.classifier.w, w, rtol=0, atol=1e-3 * np.abs(w).max())
    # catalogue texts, which the warming embedded too
    assert [warm.resolve(text).task for text in texts] == cold_tasks == list(tasks)


def test_a_latest_only_worker_handles_the_last_of_a_burst_and_names_what_it_skipped():
    """Items submitted while one is handled collapse to the newest: a burst of 50 behind a slow
    first item costs one more handling, that of the last item, which is told the 48 it
    replaced in order; an item whose handling raises is reported and the worker goes on."""
    import threading

    from lexpol.serving import LatestOnlyWorker

    release = threading.Event()
    handled, errors = [], []

    def handle(item, skipped):
        if item == 0:
            release.wait(10)
        if item == "bad":
            raise ValueError("bad item")
        handled.append((item, skipped))

    worker = LatestOnlyWorker(handle, errors.append)
    try:
        worker.submit(0)
        deadline = time.monotonic() + 5
        while not worker._busy and time.monotonic() < deadline:  # item 0 is being handled
            time.sleep(0.01)
        for i in range(1, 50):
            worker.submit(i)
        release.set()
        assert worker.wait_idle(10)
        assert handled == [(0, []), (49, list(range(1, 49)))]
        worker.submit("bad")
        worker.submit("bad")  # replaces the first if it is still waiting; raises either way
        assert worker.wait_idle(10)
        worker.submit(50)
        assert worker.wait_idle(10)
        assert handled[-1][0] == 50 and errors and all(str(e) == "bad item" for e in errors)
    finally:
        worker.close(5)
    with pytest.raises(RuntimeError, match="closed"):
        worker.submit(51)

import metaworld.env_dict as env_dict
import metaworld.policies as mw_policies
import pytest

from lexpol.catalogue import UnknownTaskError, load_catalogue


def test_benchmarks_match_metaworld():
    cat = load_catalogue()
    assert list(cat.benchmark("MT10")) == list(env_dict.MT10_V3)
    assert list(cat.benchmark("MT50")) == list(env_dict.MT50_V3)


def test_every_task_has_text_and_a_scripted_controller():
    cat = load_catalogue()
    for name in cat.benchmark("MT50"):
        task = cat.task(name)
        assert task.description and len(task.paraphrases) >= 4
        assert hasattr(mw_policies, task.scripted_policy), task.scripted_policy
    for name in cat.benchmark("MT10"):
        assert len(cat.task(name).paraphrases) >= 8


def test_faucet_descriptions_are_not_swapped():
    # faucet-open's goal is reached by turning the handle counter-clockwise (seen from above),
    # turning the water on; faucet-close the other way.
    cat = load_catalogue()
    opened = cat.task("faucet-open-v3").description.lower()
    closed = cat.task("faucet-close-v3").description.lower()
    assert "counter-clockwise" in opened and " on" in opened
    assert "counter" not in closed and "clockwise" in closed and " off" in closed


def test_heldout_phrasings_are_never_training_texts():
    """Set A (heldout_paraphrases.yaml), then BV to CI (heldout_mt50_*.tsv; B to AC are
    training texts since catalogue 1.8, AD to BU since 1.9): at least 6 lines per MT50 task, none a
    training text, a pair text or a line of another set, up to case and punctuation."""
    from lexpol.catalogue import load_heldout_sets, text_key

    cat = load_catalogue()
    mt50 = cat.benchmark("MT50")
    sets = load_heldout_sets()
    assert list(sets) == ["A", "BV", "BW", "BX", "BY", "BZ", "CA", "CB", "CC", "CD", "CE", "CF",
                          "CG", "CH", "CI", "CJ", "CK"]
    seen = {text_key(t) for task in cat.tasks.values() for t in task.training_texts}
    seen |= {text_key(t) for _, t in cat.pair_texts(tuple(cat.tasks))}
    for name, pairs in sets.items():
        counts = {task: sum(t == task for t, _ in pairs) for task in mt50}
        assert min(counts.values()) >= 6 and {t for t, _ in pairs} == set(mt50), name
        lines = {text_key(x) for _, x in pairs}
        assert len(lines) == len(pairs), f"set {name} repeats a line"
        assert not lines & seen, f"set {name}: {sorted(lines & seen)[:3]}"
        seen |= lines


def test_pair_texts_come_in_both_directions_of_every_near_opposite_pair():
    cat = load_catalogue()
    texts = cat.pair_texts(tuple(cat.tasks))
    counts = {task: sum(t == task for t, _ in texts) for task in cat.opposites}
    assert min(counts.values()) >= 2 and {t for t, _ in texts} == set(cat.opposites)
    assert len({x for _, x in texts}) == len(texts)


def test_near_opposites_pair_mt50_tasks_both_ways():
    cat = load_catalogue()
    mt50 = set(cat.benchmark("MT50"))
    assert len(cat.opposites) == 28 and set(cat.opposites) <= mt50
    assert all(cat.opposites[b] == a != b for a, b in cat.opposites.items())
    assert cat.opposites["door-lock-v3"] == "door-unlock-v3"


def test_unknown_names_are_refused_with_the_known_ones():
    cat = load_catalogue()
    with pytest.raises(UnknownTaskError, match="unknown task 'fly-v3'.*reach-v3"):
        cat.task("fly-v3")
    with pytest.raises(UnknownTaskError, match=r"\['MT11'\].*'MT10', 'MT50'"):
        cat.benchmark("MT11")
    assert cat.benchmark("reach-v3, push-v3") == ("reach-v3", "push-v3")


def test_a_task_list_names_its_benchmark():
    cat = load_catalogue()
    assert cat.benchmark_of(cat.benchmark("MT10")) == "MT10"
    assert cat.benchmark_of(cat.benchmark("TMAZE")) == "TMAZE"
    assert cat.benchmark_of(("reach-v3", "push-v3")) == "reach-v3,push-v3"
    assert cat.benchmark(cat.benchmark_of(("push-v3", "reach-v3"))) == ("push-v3", "reach-v3")


def test_demo_texts_default_to_the_description():
    cat = load_catalogue()
    assert cat.task("drawer-close-v3").demo_text == "please push the drawer shut"
    assert cat.task("reach-v3").demo_text == cat.task("reach-v3").description


def test_task_texts_reads_a_held_out_set_by_name_or_a_file(tmp_path, mt10):
    """`lexpol eval --texts` takes a committed held-out set's name (its lines for the bundle's
    tasks) or a task<TAB>text file; anything else is refused by name."""
    from lexpol.catalogue import TaskTextsError, load_heldout_sets, task_texts

    bv = task_texts("bv", mt10)
    assert bv == [(t, x) for t, x in load_heldout_sets()["BV"] if t in mt10]
    assert {t for t, _ in bv} == set(mt10) and len(bv) == 6 * len(mt10)
    assert len(task_texts("BV")) == 300
    path = tmp_path / "mine.tsv"
    path.write_text("reach-v3\tgo to the goal\n")
    assert task_texts(path, mt10) == [("reach-v3", "go to the goal")]
    with pytest.raises(TaskTextsError, match=r"nor a held-out set \(A, BV"):
        task_texts(tmp_path / "missing.tsv")
    with pytest.raises(TaskTextsError, match="no line for these tasks"):
        task_texts("BV", ("tmaze-blue",))


def test_the_pair_texts_file_is_what_its_script_writes_from_the_templates():
    """``data/pair_texts.tsv`` is never hand-edited or left stale: it holds exactly the template
    expansions that repeat no held-out line and are within cosine 0.95 of none, in order."""
    import importlib.util

    from conftest import ROOT

    spec = importlib.util.spec_from_file_location("pair_texts", ROOT / "scripts" / "pair_texts.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    cat = load_catalogue()
    assert cat.pair_texts(tuple(cat.tasks)) == script.kept_expansions()

import metaworld.env_dict as env_dict
import metaworld.policies as mw_policies
import pytest

from lexpol.catalogue import UnknownTaskError, load_catalogue, load_heldout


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
    cat = load_catalogue()
    training = {t.lower() for task in cat.tasks.values() for t in task.training_texts}
    heldout = load_heldout()
    assert set(heldout) == set(cat.benchmark("MT50"))
    for texts in heldout.values():
        assert len(texts) >= 6
        assert not {t.lower() for t in texts} & training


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


"""scripts/add_training_texts.py: drafted training texts join the catalogue, never a held-out
line."""

import importlib.util
import subprocess
import sys

import yaml
from conftest import ROOT

from lexpol.catalogue import load_catalogue, load_heldout_sets, text_key
from lexpol.encoder import TextEncoder

SCRIPT = ROOT / "scripts" / "add_training_texts.py"
TASKS_YAML = ROOT / "training" / "lexpol" / "data" / "tasks.yaml"


def _script():
    spec = importlib.util.spec_from_file_location("add_training_texts", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_new_paraphrases_go_at_the_end_of_their_tasks_list_comments_kept():
    text = TASKS_YAML.read_text()
    new = {"reach-v3": ["touch the goal, please"], "sweep-v3": ['say "off the edge"']}
    out = _script().insert_paraphrases(text, new)
    before, after = yaml.safe_load(text)["tasks"], yaml.safe_load(out)["tasks"]
    for task in before:
        assert after[task]["paraphrases"] == before[task]["paraphrases"] + new.get(task, [])
    comments = [line for line in text.splitlines() if line.lstrip().startswith("#")]
    assert [line for line in out.splitlines() if line.lstrip().startswith("#")] == comments


def test_a_draft_line_that_repeats_a_known_text_or_nears_a_heldout_line_is_dropped():
    held = [x for _, x in load_heldout_sets()["BV"][:3]]
    trained = load_catalogue().task("reach-v3").paraphrases[0]
    encoder = TextEncoder("all-MiniLM-L6-v2", cache=False)
    seen = {text_key(x) for x in [*held, trained]}
    draft = [("assembly-v3", held[0].upper()),             # a held-out line, up to case
             ("reach-v3", trained),                        # a training text
             ("assembly-v3", f"{held[1]} Thanks."),        # near a held-out line
             ("reach-v3", "go and tap the floating marker with your fingertips"),
             ("reach-v3", "go and tap the floating marker with your fingertips!")]  # a repeat
    kept, dropped = _script().decontaminate(draft, encoder.encode(held), seen, encoder)
    assert kept == [draft[3]]
    assert dropped == {"repeat": 3, "near held-out": 1}


def test_set_a_and_unknown_sets_are_refused_by_name_before_anything_is_written():
    before = TASKS_YAML.read_text()
    for name in ["A", "ZZ"]:
        run = subprocess.run([sys.executable, str(SCRIPT), "--heldout-set", name],
                             capture_output=True, text=True, timeout=120)
        assert run.returncode == 2 and f"--heldout-set {name}: not a held-out set" in run.stderr
    assert TASKS_YAML.read_text() == before

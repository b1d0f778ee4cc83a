"""scripts/add_training_texts.py: drafted training texts join the catalogue, never a held-out
line."""

import importlib.util
import subprocess
import sys

import yaml
from conftest import ROOT

from lexpol.catalogue import load_catalogue, load_heldout_sets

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


def test_a_draft_line_that_repeats_a_known_text_or_nears_a_heldout_line_is_dropped(tmp_path):
    task, held = load_heldout_sets()["T"][0]
    trained = load_catalogue().task("reach-v3").paraphrases[0]
    draft = tmp_path / "draft.tsv"
    draft.write_text(f"{task}\t{held.upper()}\n"             # a held-out line, up to case
                     f"reach-v3\t{trained}\n"                 # a training text
                     f"{task}\t{held} Thanks.\n"             # near a held-out line
                     "reach-v3\tgo and tap the floating marker with your fingertips\n")
    out = subprocess.run([sys.executable, str(SCRIPT), str(draft), "--dry-run"], check=True,
                         capture_output=True, text=True, timeout=300).stdout
    assert "4 lines, kept 1, dropped {'repeat': 2, 'near held-out': 1}" in out
    assert "1 paraphrases for 1 tasks" in out

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("LEXPOL_CACHE", str(ROOT / ".cache" / "lexpol"))
# bf16 tests run bf16 on every CPU (emulated where it has no bf16 in hardware: slow, but tiny)
os.environ.setdefault("LEXPOL_BF16", "emulated")
COMMITTED_BUNDLE = ROOT / "training" / "bundles" / "mt10-scripted-gate"


@pytest.fixture(scope="session")
def encoder():
    from lexpol.encoder import TextEncoder

    return TextEncoder()


@pytest.fixture(scope="session")
def mt10():
    from lexpol.catalogue import load_catalogue

    return load_catalogue().benchmark("MT10")


def fewer_paraphrases(keep: int):
    """The packaged catalogue with each task's first ``keep`` training paraphrases only. Catalogue
    1.8's ~200 texts per MT50 task resolve on their own the phrasings that show what the goal
    phrasing and the pair texts do, so the tests of those mechanisms fit on fewer."""
    import dataclasses

    from lexpol.catalogue import load_catalogue

    cat = load_catalogue()
    return dataclasses.replace(cat, tasks={
        name: dataclasses.replace(task, paraphrases=task.paraphrases[:keep])
        for name, task in cat.tasks.items()})

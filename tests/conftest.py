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

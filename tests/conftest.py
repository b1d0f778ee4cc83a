import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("LEXPOL_CACHE", str(ROOT / ".cache" / "lexpol"))
# bf16 tests run bf16 on every CPU (emulated where it has no bf16 in hardware: slow, but tiny)
os.environ.setdefault("LEXPOL_BF16", "emulated")
# Under pytest-xdist (`-n 2`, what `make test` runs) each worker gets one compute thread, it and the
# processes its tests start, so two workers share the two cores instead of four threads fighting
# over them.
if os.environ.get("PYTEST_XDIST_WORKER"):
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def _private_domain_id() -> str:
    """A DDS domain for this test process alone: from its pid and, under xdist, its worker
    number, so two workers of one run never share a domain."""
    count = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    worker = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw"))
    return str(1 + os.getpid() % (100 // count) * count + worker)


# Set before any rclpy use; graph_helpers' use_private_domain() keeps it and adds localhost-only
# discovery.
os.environ["ROS_DOMAIN_ID"] = _private_domain_id()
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
    1.8's ~200 texts per MT50 task (1.9 has ~460) resolve on their own the phrasings that show
    what the goal phrasing and the pair texts do, so the tests of those mechanisms fit on fewer."""
    import dataclasses

    from lexpol.catalogue import load_catalogue

    cat = load_catalogue()
    return dataclasses.replace(cat, tasks={
        name: dataclasses.replace(task, paraphrases=task.paraphrases[:keep])
        for name, task in cat.tasks.items()})

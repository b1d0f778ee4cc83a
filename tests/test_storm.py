"""A task-switch storm through the real graph (scripts/bench_storm.py on a short budget): every
node survives, the last valid string is the context in force, and the loop serves again after it."""

from __future__ import annotations

import re
import subprocess
import sys

import graph_helpers  # noqa: F401  (the isolated DDS domain)
from conftest import ROOT


def test_a_storm_of_good_and_bad_task_strings_keeps_the_graph_serving():
    # --settle 60: the context node runs at nice 10 (so that it never starves the loop); beside
    # another test worker's load, resolving every queued string in order once took it 49 s to
    # reach the last one (it now skips superseded strings, but a starved node is still slow)
    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "bench_storm.py"), "--seconds",
                          "6", "--before", "3", "--settle", "60"], cwd=ROOT, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "nodes alive: True" in out.stdout and "in force: True" in out.stdout
    after = float(re.search(r"after the storm\s+([\d.]+)", out.stdout).group(1))
    sent = int(re.search(r"(\d+) strings sent", out.stdout).group(1))
    # 6 s at 20 Hz, then the loop serves again; how much it serves during the storm is
    # bench_storm's ratio (on a slow 2-core box ten scene switches a second can starve it)
    assert sent >= 100 and after > 10

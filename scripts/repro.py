"""``make repro``: re-run the cheap headline results from scratch and compare each with the
committed number, within the tolerance stated beside it.

One line per result: ``reproduced`` or ``differs``, the committed and the new number. Results:
the T-maze's settings 1 and 2 at seed 0 (committed in ``training/results/tmaze/seed0``) and the
MT10 gate over the scripted experts (``training/bundles/mt10-scripted-gate/summary.json``) and
the first rounds of the MT10 distillation run with ``deterministic: true``
(``training/results/repro/mt10-distill-2-rounds.json``, made by the same settings). Runs
go to a temporary folder (``--work`` keeps them). ``--out`` also writes the lines to a file.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Result:
    name: str
    committed_file: Path
    pick: Callable[[dict], float]
    """The committed number, from the committed file's JSON."""
    tolerance: float
    """Largest absolute difference that still counts as reproduced."""


SHORT_ROUNDS = 2
"""The short distillation: the committed MT10 distillation's config, stopped after this round."""

RESULTS = {
    "tmaze-1": Result("T-maze setting 1, seed 0: composite success (100 episodes)",
                      ROOT / "training/results/tmaze/seed0/summary.json",
                      lambda s: s["composite_success_100"], 0.10),
    "tmaze-2": Result("T-maze setting 2, seed 0: composite success (100 episodes)",
                      ROOT / "training/results/tmaze/seed0/e2e_summary.json",
                      lambda s: s["composite_success_100"], 0.10),
    "mt10-gate": Result("MT10 gate over the scripted experts: protocol score",
                        ROOT / "training/bundles/mt10-scripted-gate/summary.json",
                        lambda s: s["best_mean_success"], 0.05),
    "mt10-distill": Result(f"MT10 distillation, first {SHORT_ROUNDS} DAgger rounds "
                           f"(deterministic: true): success after round {SHORT_ROUNDS}",
                           ROOT / "training/results/repro/mt10-distill-2-rounds.json",
                           lambda s: dict(s["curve"])[SHORT_ROUNDS], 0.08),
}


def rerun(key: str, work: Path) -> float:
    """Train the result ``key`` from scratch under ``work``; the new number."""
    if key.startswith("tmaze"):
        from lexpol.tmaze import TMazeConfig, run_end_to_end, run_experiment

        cfg = TMazeConfig(seed=0, out_dir=str(work / "tmaze"))
        if key == "tmaze-1" or not (work / "tmaze" / "experts.pt").is_file():
            s1 = run_experiment(cfg)
            if key == "tmaze-1":
                return s1["composite_success_100"]
        return run_end_to_end(cfg)["composite_success_100"]
    from lexpol.config import load_config

    if key == "mt10-distill":
        from lexpol.distill import DistillConfig, train_distill

        # deterministic: two runs of the default (bf16, two threads) differed by 0.14 after two
        # rounds on this machine (0.92, 0.78); one thread and torch's deterministic kernels
        # replay bit for bit on one machine (another machine's kernels may still differ)
        cfg = load_config(DistillConfig, ROOT / "training/lexpol/configs/mt10-distilled.yaml",
                          out_dir=str(work / "mt10-distill"), rounds=SHORT_ROUNDS,
                          deterministic=True, time_limit_min=60.0)
        return dict(train_distill(cfg)["curve"])[SHORT_ROUNDS]
    from lexpol.gate_training import GateTrainConfig, train_gate

    cfg = load_config(GateTrainConfig, ROOT / "training/lexpol/configs/mt10-scripted-gate.yaml",
                      out_dir=str(work / "mt10-gate"))
    return train_gate(cfg)["best_mean_success"]


def compare(key: str, new: float) -> str:
    r = RESULTS[key]
    committed = r.pick(json.loads(r.committed_file.read_text()))
    verdict = "reproduced" if abs(new - committed) <= r.tolerance else "differs"
    return (f"{verdict:10s} {r.name}: committed {committed:.3f}, now {new:.3f} "
            f"(tolerance +- {r.tolerance})")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--only", nargs="+", choices=list(RESULTS), help="these results only")
    p.add_argument("--work", type=Path, help="keep the runs here (default: a temporary folder)")
    p.add_argument("--out", type=Path, help="also write the lines to this file")
    args = p.parse_args(argv)
    lines = []
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or Path(tmp)
        for key in args.only or list(RESULTS):
            lines.append(compare(key, rerun(key, work)))
            print(lines[-1], flush=True)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")
    return 0 if all(line.startswith("reproduced") for line in lines) else 1


if __name__ == "__main__":
    raise SystemExit(main())

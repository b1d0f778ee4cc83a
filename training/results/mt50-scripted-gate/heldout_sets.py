"""Every independent held-out set's figures in one table and one plot, from the committed reports
(``python training/results/mt50-scripted-gate/heldout_sets.py``, ROS env sourced): each set's
clean measure (the MiniLM gate's first measure on it, with the rules and gate committed then,
before anything was changed on it), its latest measure where it was evaluated again after rules
written on it or on other sets, the two-encoder gate where it was evaluated, and the context
node's resolver on every set from one ``sets-bf-bk/resolve_sets.py`` output. Success is over the
gate's canonical success on the same episodes (5 per task, env seed 100). Writes
``heldout-sets.png`` beside it."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
BUNDLES = HERE.parents[1] / "bundles"
GOAL = 0.98

CLEAN = {
    "AD": "catalogue-1.8/heldout-ad.json", "AE": "catalogue-1.8/heldout-ae.json",
    "AF": "sets-af-ah/heldout-af-f48b7df.json", "AG": "sets-af-ah/heldout-ag.json",
    "AH": "sets-af-ah/heldout-ah.json", "AI": "sets-af-ah/heldout-ai.json",
    "AJ": "sets-aj-ak/heldout-aj-7a34c46.json", "AK": "sets-aj-ak/heldout-ak.json",
    "AL": "sets-aj-ak/heldout-al.json", "AM": "sets-aj-ak/heldout-am.json",
    "AN": "sets-an-aw/heldout-an-53fd6ca.json", "AO": "sets-an-aw/heldout-ao-53fd6ca.json",
    "AP": "sets-an-aw/heldout-ap-4846891.json", "AQ": "sets-an-aw/heldout-aq-4846891.json",
    "AR": "sets-an-aw/heldout-ar-503224e.json", "AS": "sets-an-aw/heldout-as-503224e.json",
    "AT": "sets-an-aw/heldout-at-b4984b1.json", "AU": "sets-an-aw/heldout-au-b4984b1.json",
    "AV": "sets-an-aw/heldout-av-6d0bd12.json", "AW": "sets-an-aw/heldout-aw-6d0bd12.json",
    "AX": "sets-ax-be/heldout-ax-3f4d19f.json", "AY": "sets-ax-be/heldout-ay-3f4d19f.json",
    "AZ": "sets-ax-be/heldout-az-753fd1a.json", "BA": "sets-ax-be/heldout-ba-753fd1a.json",
    "BB": "sets-ax-be/heldout-bb-979c3f7.json", "BC": "sets-ax-be/heldout-bc-979c3f7.json",
    "BD": "sets-ax-be/heldout-bd-356c2b3.json", "BE": "sets-ax-be/heldout-be-356c2b3.json",
    "BF": "sets-bf-bk/heldout-bf-48aafa3.json", "BG": "sets-bf-bk/heldout-bg-48aafa3.json",
    "BH": "sets-bf-bk/heldout-bh-8b6b8f0.json", "BI": "sets-bf-bk/heldout-bi-8b6b8f0.json",
    "BJ": "sets-bf-bk/heldout-bj-6a9560f.json", "BK": "sets-bf-bk/heldout-bk-6a9560f.json",
    "BL": "sets-bl-bm/heldout-bl-f0466cd.json", "BM": "sets-bl-bm/heldout-bm-f0466cd.json",
    "BN": "sets-bn-bq/heldout-bn-ba895be.json", "BO": "sets-bn-bq/heldout-bo-ba895be.json",
    "BP": "sets-bn-bq/heldout-bp-058848a.json", "BQ": None,  # BQ: measured only after round eleven
    "BR": "sets-bn-bq/heldout-br-058848a.json", "BS": "sets-bn-bq/heldout-bs-058848a.json",
    "BT": "sets-bn-bq/heldout-bt-a785ba3.json", "BU": "sets-bn-bq/heldout-bu-a785ba3.json",
    "BV": "catalogue-1.9/heldout-bv-1.8.json", "BW": "catalogue-1.9/heldout-bw-1.8.json",
    "BX": "catalogue-1.9/heldout-bx-1.9.json", "BY": "catalogue-1.9/heldout-by-1.9.json",
    "BZ": "catalogue-1.9/heldout-bz-1.9.json", "CA": "catalogue-1.9/heldout-ca-1.9.json",
    "CB": "catalogue-1.9/heldout-cb-1.9.json", "CC": "catalogue-1.9/heldout-cc-1.9.json",
    "CD": "round-16/heldout-cd-before.json", "CE": "round-16/heldout-ce-before.json",
    "CF": "round-17/heldout-cf-before.json", "CG": "round-18/heldout-cg-before.json",
    "CH": "round-18/heldout-ch.json", "CI": "round-19/heldout-ci-before.json",
    "CJ": "round-20/heldout-cj-before.json", "CK": "round-20/heldout-ck.json",
}
LATER = {
    "AE": "sets-af-ah/heldout-ae.json", "AF": "sets-af-ah/heldout-af.json",
    "AJ": "sets-aj-ak/heldout-aj.json", "AV": "sets-bl-bm/heldout-av-f9d219c.json",
    "BQ": "sets-bn-bq/heldout-bq-058848a.json",
    "BV": "round-16/heldout-bv.json", "BW": "round-16/heldout-bw.json",
    "BX": "rounds-14-15/heldout-bx.json", "BY": "rounds-14-15/heldout-by.json",
    "BZ": "rounds-14-15/heldout-bz.json", "CA": "rounds-14-15/heldout-ca.json",
    "CB": "rounds-14-15/heldout-cb.json", "CC": "rounds-14-15/heldout-cc.json",
    "CD": "round-17/heldout-cd.json", "CE": "round-17/heldout-ce.json",
    "CF": "round-17/heldout-cf.json", "CG": "round-20/heldout-cg.json",
    "CI": "round-19/heldout-ci.json", "CJ": "round-20/heldout-cj.json",
}
TWO_ENCODER = {
    "AV": "sets-bl-bm/heldout-av-joint-f9d219c.json",
    "BI": "sets-bl-bm/heldout-bi-joint-ea4bd9e.json",
    "BL": "sets-bl-bm/heldout-bl-joint-f0466cd.json",
    "BM": "sets-bl-bm/heldout-bm-joint-f0466cd.json",
    "BN": "sets-bn-bq/heldout-bn-joint-ba895be.json",
    "BO": "sets-bn-bq/heldout-bo-joint-ba895be.json",
    "BP": "sets-bn-bq/heldout-bp-joint-058848a.json",
    "BR": "sets-bn-bq/heldout-br-joint-058848a.json",
    "BS": "sets-bn-bq/heldout-bs-joint-058848a.json",
    "BT": "sets-bn-bq/heldout-bt-joint-a785ba3.json",
    "BU": "sets-bn-bq/heldout-bu-joint-a785ba3.json",
    "BV": "round-16/heldout-bv-joint.json", "BW": "round-16/heldout-bw-joint.json",
    "BX": "round-16/heldout-bx-joint.json", "BY": "round-16/heldout-by-joint.json",
    "BZ": "round-16/heldout-bz-joint.json", "CA": "round-16/heldout-ca-joint.json",
    "CB": "rounds-14-15/heldout-cb-joint.json", "CC": "rounds-14-15/heldout-cc-joint.json",
    "CD": "round-16/heldout-cd-joint.json", "CE": "round-16/heldout-ce-joint.json",
    "CF": "round-17/heldout-cf-joint.json", "CG": "round-19/heldout-cg-joint.json",
    "CH": "round-18/heldout-ch-joint.json", "CI": "round-19/heldout-ci-joint.json",
    "CJ": "round-20/heldout-cj-joint.json", "CK": "round-20/heldout-ck-joint.json",
}
RESOLVERS = ("sets-bn-bq/resolver-all-07c48cf.txt", "round-20/resolver-all-round-21.txt")
"""The sets held out at catalogue 1.8 (A-BU) as round thirteen resolved them, then those held out
at 1.9 (A, BV-CK) as the committed rounds fourteen to twenty-one do (each set's clean measure with
catalogue 1.9 is in ``catalogue-1.9/``, CD's and CE's before round sixteen in ``round-16/``, CF's
before round seventeen in ``round-17/``, CG's before round eighteen and CH's in ``round-18/``,
CI's before round nineteen in ``round-19/``, CJ's before round twenty and CK's before both in
``round-20/``): a later file's sets replace an earlier's."""


def canonical(bundle: str) -> float:
    report = json.loads((BUNDLES / bundle / "report.json").read_text())
    return report["success_canonical"]["mean"]


def share(path: str | None, base: float) -> float | None:
    file = HERE / path if path else None
    if file is not None and not file.exists():
        print(f"no report at {path}", file=sys.stderr)
        return None
    return json.loads(file.read_text())["mean_success"] / base if file else None


def resolver_counts() -> dict[str, tuple[int, int]]:
    """``set -> (own task, near-opposite misses)`` from the ``resolve_sets.py`` outputs."""
    counts = {}
    for file in (HERE / name for name in RESOLVERS):
        if not file.exists():
            print(f"no resolver output at {file}", file=sys.stderr)
            continue
        found = re.findall(r"^== (\w+): (\d+)/\d+ near-opp (\d+)", file.read_text(), re.M)
        counts |= {s: (int(own), int(near)) for s, own, near in found}
    return counts


def main() -> None:
    minilm, joint = canonical("mt50-scripted-gate"), canonical("mt50-scripted-gate-minilm-mpnet")
    resolved = resolver_counts()
    rows = []
    for name, path in CLEAN.items():
        clean = share(path, minilm)
        later = share(LATER[name], minilm) if name in LATER else None
        two = share(TWO_ENCODER[name], joint) if name in TWO_ENCODER else None
        rows.append((name, clean, later, two, resolved.get(name)))

    def cell(x: float | None) -> str:
        return "" if x is None else f"{x:.3f}"

    print("| set | MiniLM gate, clean | later | two-encoder gate | resolver: own task of 300 "
          "(near-opposite misses) |")
    print("| --- | --- | --- | --- | --- |")
    for name, clean, later, two, res in rows:
        mark = cell(clean) if clean is None or clean >= GOAL else f"**{clean:.3f}**"
        print(f"| {name} | {mark} | {cell(later)} | {cell(two)} | "
              f"{'' if res is None else f'{res[0]} ({res[1]})'} |")
    cleans = [r[1] for r in rows if r[1] is not None]
    met = sum(c >= GOAL for c in cleans)
    print(f"\n{len(cleans)} sets evaluated: clean mean {sum(cleans) / len(cleans):.3f}, "
          f"range {min(cleans):.3f}-{max(cleans):.3f}, goal {GOAL} met on {met}")
    if resolved:
        near = sum(n for _, n in resolved.values())
        own = sum(o for o, _ in resolved.values())
        none = sum(n == 0 for _, n in resolved.values())
        print(f"resolver on {len(resolved)} sets ({', '.join(RESOLVERS)}): own task {own} of "
              f"{300 * len(resolved)}, {near} near-opposite misses, none on {none} sets")

    fig, ax = plt.subplots(figsize=(12, 3.8))
    xs = range(len(rows))
    heights = [r[1] or 0.0 for r in rows]
    ax.bar(xs, heights, color=["tab:blue" if c >= GOAL else "tab:orange" for c in heights],
           label="MiniLM gate, clean measure")
    labels = {"k_": "MiniLM gate, later", "g^": "two-encoder gate"}
    for i, (_, _, later, two, _) in enumerate(rows):
        for style, y in (("k_", later), ("g^", two)):
            if y is not None:
                ax.plot(i, y, style, markersize=10, mew=2, label=labels.pop(style, None))
    ax.axhline(GOAL, color="red", lw=1, ls="--", label=f"goal {GOAL}")
    ax.set_xticks(list(xs), [r[0] for r in rows])
    ax.set_ylim(0.9, 1.01)
    ax.set_ylabel("success / canonical")
    ax.set_title("MT50 gate on each independent held-out set (5 episodes per task, env seed 100)")
    ax.legend(loc="lower right", fontsize=8, ncol=4)
    fig.tight_layout()
    fig.savefig(HERE / "heldout-sets.png", dpi=110)
    print(f"wrote {HERE / 'heldout-sets.png'}")


if __name__ == "__main__":
    main()

"""What ``lexpol eval`` measures of a policy bundle, with the bundle's own encoder and tasks.

Success under the canonical texts (and, optionally, every held-out phrasing) on unseen env
seeds, the gate's weights per task, and the expert-by-task matrix with the routing reports.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from lexpol.bundle import BundleError, GatedPolicy, load_bundle
from lexpol.catalogue import load_catalogue, load_heldout, task_texts
from lexpol.encoder import TextEncoder
from lexpol.envs import make_vector_env, rewind, rewind_point, vector_task_names
from lexpol.evaluation import evaluate, mean_stderr
from lexpol.routing import (
    expert_task_matrix,
    plot_gate_weights,
    read_matrix,
    route_texts,
    routing_report,
    solves,
    write_matrix,
)

__all__ = ["evaluate_bundle", "evaluate_texts", "load_served"]


def load_served(path: str | Path) -> tuple[GatedPolicy, TextEncoder]:
    """The bundle at ``path`` and the text encoder it was trained on."""
    policy = load_bundle(path)
    try:
        text_encoder = TextEncoder(policy.encoder_id)
    except FileNotFoundError as e:
        raise BundleError(f"bundle {path} was trained on encoder {policy.encoder_id!r}, which is "
                          f"not here ({e})") from None
    if (text_encoder.encoder_id, text_encoder.dim) != (policy.encoder_id, policy.gate.ctx_dim):
        raise BundleError(f"bundle {path} was trained on encoder {policy.encoder_id!r} "
                          f"({policy.gate.ctx_dim}-d), but {text_encoder.encoder_id!r} "
                          f"({text_encoder.dim}-d) is in use")
    return policy, text_encoder


def evaluate_bundle(path: str | Path, benchmark: str | None = None, seeds: Sequence[int] = (100,),
                    episodes: int = 5, heldout: bool = False, routing: bool = False,
                    gate_plot: str | None = None, texts: str | Path | None = None,
                    matrix_csv: str | Path | None = None, ceiling: bool = False,
                    matrix_from: str | Path | None = None,
                    log: Callable[[str], object] = print) -> dict:
    """Everything ``lexpol eval`` reports, as a dict; progress lines go to ``log``.

    :param benchmark: tasks to evaluate on (default: the bundle's own tasks).
    :param matrix_csv: with ``routing``, also write the expert-by-task matrix here (CSV, and a
        heatmap PNG beside it).
    :param matrix_from: with ``routing``, read the matrix from this CSV (as ``matrix_csv``
        writes it) instead of measuring it: 50 x 50 task-expert pairs take hours on two cores,
        and a gate refit over the same experts has the same matrix.
    :param texts: a ``task<TAB>text`` file: each of its lines drives its task with that text
        (see :func:`evaluate_texts`); then only those are evaluated.
    :param ceiling: also drive each task with its own expert alone (experts named by task, as
        the scripted ones are), on the same seeds: what a perfect gate would get.
    """
    if texts is not None:
        return evaluate_texts(path, texts, seeds, episodes, log)
    policy, encoder = load_served(path)
    catalogue = load_catalogue()
    bench = benchmark or catalogue.benchmark_of(policy.tasks)
    tasks = catalogue.benchmark(bench)
    report: dict = {"bundle": str(path), "benchmark": bench, "seeds": list(seeds)}
    phrasing_sets = {"canonical": {t: [catalogue.task(t).description] for t in tasks}}
    if heldout:
        phrasing_sets["heldout"] = {t: list(v) for t, v in load_heldout().items() if t in tasks}
    for label, phrasings in phrasing_sets.items():
        scores, by_task = [], {t: [] for t in tasks}
        n_phr = min(len(v) for v in phrasings.values())
        for seed in seeds:
            envs = make_vector_env(bench, seed=seed, terminate_on_success=True)
            start = rewind_point(envs)
            for j in range(n_phr):
                rewind(envs, start)  # every phrasing on the canonical texts' episodes
                ctx = encoder.encode([phrasings[t][j] for t in tasks])
                result = evaluate(lambda o, c=ctx: policy.act(o, c).action, envs, episodes)
                scores.append(result.mean)
                for t, v in result.per_task.items():
                    by_task[t].append(v)
                log(f"[{label}] seed {seed} phrasing {j}: mean success {result.mean:.3f}  "
                    + " ".join(f"{t.removesuffix('-v3')}={s:.1f}"
                               for t, s in result.per_task.items()))
            envs.close()
        m, se = mean_stderr(scores)
        report[f"success_{label}"] = {"mean": m, "stderr": se, "runs": scores,
                                      "per_task": {t: float(np.mean(v))
                                                   for t, v in by_task.items()}}
        log(f"[{label}] mean success {m:.3f} +- {se:.3f} over {len(scores)} evaluations "
            f"({episodes} episodes per task each)")
    if ceiling:
        missing = [t for t in tasks if t not in policy.expert_names]
        if missing:
            raise BundleError(f"{path}: --ceiling needs an expert named by each task; "
                              f"{missing} have none")
        per_task: dict[str, list[float]] = {t: [] for t in tasks}
        for seed in seeds:
            envs = make_vector_env(bench, seed=seed, terminate_on_success=True)
            which = np.array([policy.expert_names.index(t) for t in vector_task_names(envs)])
            result = evaluate(lambda o, w=which: policy.experts.actions(o, which=w), envs,
                              episodes)
            envs.close()
            for t, v in result.per_task.items():
                per_task[t].append(v)
        mean = float(np.mean([np.mean(v) for v in per_task.values()]))
        gate = report["success_canonical"]["mean"]
        report["ceiling"] = {"mean": mean, "per_task": {t: float(np.mean(v))
                                                        for t, v in per_task.items()},
                             "gate_over_ceiling": gate / mean if mean else None}
        log(f"[ceiling] each task's own expert: mean success {mean:.3f}; the gate (canonical "
            f"texts) gets {gate:.3f} = {gate / mean:.3f} of it")
    if gate_plot:
        weights = route_texts(policy, encoder, [catalogue.task(t).description for t in tasks])
        plot_gate_weights(weights, tasks, policy.expert_names, gate_plot,
                          f"gate weights, canonical texts ({Path(path).name})")
        report["gate_weights"] = {"tasks": list(tasks), "weights": weights.tolist()}
        log(f"gate weights per task written to {gate_plot}")
    if routing:
        if matrix_from:
            names = tuple(tasks)
            matrix = read_matrix(matrix_from, names, policy.expert_names)
            log(f"expert-by-task matrix read from {matrix_from}")
        else:
            names, matrix = expert_task_matrix(policy.experts, bench, episodes=episodes, log=log)
        report["matrix"] = {"tasks": list(names), "experts": list(policy.expert_names),
                            "success": matrix.tolist(), "solves": solves(matrix).tolist()}
        if matrix_csv:
            png = write_matrix(names, policy.expert_names, matrix, matrix_csv)
            log(f"expert-by-task matrix written to {matrix_csv} and {png}")
        log("\nexpert-by-task success (rows: task, columns: expert)")
        short = [e.removesuffix("-v3")[:8] for e in policy.expert_names]
        log(f"{'':24s}" + " ".join(f"{s:>8s}" for s in short))
        for t, row in zip(names, matrix, strict=True):
            log(f"{t:24s}" + " ".join(f"{v:8.1f}" for v in row))
        sets = {"canonical": {t: [catalogue.task(t).description] for t in names},
                "training paraphrases": {t: list(catalogue.task(t).paraphrases) for t in names}}
        heldout = {t: list(v) for t, v in load_heldout().items() if t in names}
        if heldout:
            sets["held-out paraphrases"] = heldout
        report["routing"] = {}
        for label, phrasings in sets.items():
            r = routing_report(policy, encoder, phrasings, names, matrix)
            report["routing"][label] = {"n": r.n, "to_solver": r.to_solver, "to_own": r.to_own,
                                        "routed_success": r.routed_success,
                                        "misrouted": [list(x) for x in r.misrouted]}
            log(f"routing [{label}] n={r.n}: to a solving expert {r.to_solver:.1%}, "
                f"to the task's own expert {r.to_own:.1%}, "
                f"mean success of the preferred expert {r.routed_success:.2f}")
            for task, text, e in r.misrouted:
                log(f"    misrouted: {task}: {text!r} -> {e}")
    return report


def evaluate_texts(path: str | Path, texts: str | Path, seeds: Sequence[int] = (100,),
                   episodes: int = 5, log: Callable[[str], object] = print) -> dict:
    """Success of every ``task<TAB>text`` line of ``texts``: its task driven by that text, on
    the bundle's task set (one vector env per seed). Lines are evaluated in rounds: round ``j``
    gives every task its ``j``-th line (tasks without one run their canonical text, not counted).
    Every round runs the episodes a fresh env of that seed starts with, those the canonical
    evaluation (``lexpol eval`` without ``--texts``) runs: a line's success differs from its
    task's canonical success only by the text.
    """
    policy, encoder = load_served(path)
    catalogue = load_catalogue()
    tasks = policy.tasks
    pairs = task_texts(texts, tasks)
    by_task: dict[str, list[int]] = {t: [] for t in tasks}
    for i, (task, _) in enumerate(pairs):
        by_task[task].append(i)
    rounds = max(len(v) for v in by_task.values())
    success = [[] for _ in pairs]
    for seed in seeds:
        envs = make_vector_env(catalogue.benchmark_of(tasks), seed=seed, terminate_on_success=True)
        start = rewind_point(envs)
        for j in range(rounds):
            rewind(envs, start)
            lines = [by_task[t][j] if j < len(by_task[t]) else None for t in tasks]
            ctx = encoder.encode([pairs[i][1] if i is not None else catalogue.task(t).description
                                  for t, i in zip(tasks, lines, strict=True)])
            result = evaluate(lambda o, c=ctx: policy.act(o, c).action, envs, episodes)
            for t, i in zip(tasks, lines, strict=True):
                if i is not None:
                    success[i].append(result.per_task[t])
            log(f"seed {seed}, round {j + 1}/{rounds}: mean success {result.mean:.3f}")
        envs.close()
    per_line = [float(sum(s) / len(s)) for s in success]
    for (task, text), s in zip(pairs, per_line, strict=True):
        log(f"{s:.2f}  {task:28s} {text}")
    mean = float(sum(per_line) / len(per_line))
    log(f"mean success {mean:.3f} over {len(pairs)} texts ({len(seeds)} seeds x {episodes} "
        f"episodes each)")
    return {"bundle": str(path), "texts": str(texts), "seeds": list(seeds),
            "lines": [{"task": t, "text": x, "success": s}
                      for (t, x), s in zip(pairs, per_line, strict=True)],
            "mean_success": mean}

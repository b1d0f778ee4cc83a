"""The T-maze composition experiment: frozen single-task SAC experts composed by a language gate.

The scene is :mod:`lexpol.tmaze_env`. Setting 1 (`run_experiment`): one SAC expert per simple
task, trained and frozen; then the LEXPOL gate (context plus state) is trained by SAC on the
composite over them, experts fixed. Setting 2 (`run_end_to_end`): LEXPOL (k=2) trained end to end
on both simple tasks at once, its experts then frozen and a new gate trained on the composite;
its experts' actions are compared with setting 1's.
"""

from __future__ import annotations

import copy
import json
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from lexpol.encoder import DEFAULT_ENCODER, TextEncoder
from lexpol.evaluation import mean_stderr, median_seed
from lexpol.models import GatingNetwork, GaussianExperts, LexpolActor
from lexpol.plotting import grid_and_legend, saved_figure
from lexpol.run_folder import BestSnapshot, set_determinism
from lexpol.sac import SAC, MultiTaskReplay, SACConfig
from lexpol.tmaze_env import (
    ACT_DIM,
    BLUE,
    GOAL_RADIUS,
    OBS_DIM,
    RED,
    TASK_TEXTS,
    TMazeEnv,
    inside,
)

__all__ = ["TMazeConfig", "export_bundle", "gate_map", "load_actor", "plot_gate_maps",
           "run_end_to_end", "run_experiment", "run_seeds"]


@dataclass
class TMazeConfig:
    """Options of the T-maze experiment (`lexpol tmaze`)."""

    expert_steps: int = 8000
    """SAC steps per simple-task expert."""
    gate_steps: int = 12000
    """SAC steps of the gate on the composite task (experts frozen)."""
    hidden: tuple[int, ...] = (64, 64)
    """Hidden sizes of experts and critics."""
    batch: int = 256
    """SAC batch size."""
    init_steps: int = 1000
    """Uniform-random steps before learning."""
    init_temperature: float = 0.05
    """Initial SAC temperature: rewards here are ~0.6 per step, and SAC's usual 1.0 drowned them
    (measured: experts reached success 1.0, then fell to 0 as the entropy term took over)."""
    alpha_lr: float = 3.0e-5
    """Learning rate of every T-maze SAC's temperature: 10x below SAC's usual 3e-4, with which
    the red expert fell after it had learned in 3 of 5 seeds (measured, docs/results/tmaze.md)."""
    eval_every: int = 2000
    """Evaluate (20 episodes) every this many steps."""
    reward_scale: float = 1.0
    """Factor on every reward SAC learns from (the evaluation counts successes)."""
    sac: dict = field(default_factory=dict)
    """Further SACConfig options of every T-maze SAC, e.g. ``{alpha_lr: 1.0e-4}``."""
    encoder: str = DEFAULT_ENCODER
    """Text encoder for the task texts."""
    seed: int = 0
    """Seed of torch, numpy and the environment."""
    deterministic: bool = False
    """Use only torch's deterministic algorithms (and one thread), so that a run can be replayed
    exactly on the same machine; other machines may still differ (their kernels)."""
    out_dir: str = "runs/tmaze"
    """Where experts, gate, curves and figures go."""


def evaluate_tmaze(act, task: str, episodes: int = 20, seed: int = 10_000) -> float:
    """Success rate of ``act(obs (B, 3)) -> actions (B, 2)`` on ``task``. The episodes (env
    seeds ``seed + i``) run side by side, one batched call per step for those still running."""
    envs = [TMazeEnv(task) for _ in range(episodes)]
    obs = np.stack([env.reset(seed=seed + i)[0] for i, env in enumerate(envs)])
    running, wins = list(range(episodes)), 0
    while running:
        still = []
        for i, action in zip(running, act(obs[running]), strict=True):
            obs[i], _, term, trunc, info = envs[i].step(action)
            if term or trunc:
                wins += info["success"]
            else:
                still.append(i)
        running = still
    return wins / episodes


def greedy(agent: SAC, task_id: int = 0):
    """``agent``'s deterministic policy for the task with id ``task_id``, on batches of states."""
    return lambda obs: agent.act(obs, np.full(len(obs), task_id), deterministic=True)


def _train(agent: SAC, task: str, steps: int, cfg: TMazeConfig, label: str,
           rng: np.random.Generator, keep: torch.nn.Module) -> tuple[list[tuple[int, float]], int]:
    """SAC on one T-maze task; ``keep`` (the part handed on) ends at its best evaluation.
    Returns the curve and the step the kept weights come from."""
    best = BestSnapshot(keep)
    env = TMazeEnv(task)
    replay = MultiTaskReplay(1, steps, OBS_DIM, ACT_DIM)
    obs, _ = env.reset(seed=int(rng.integers(1 << 30)))
    curve = []
    zero = np.zeros(1, dtype=int)
    for step in tqdm(range(1, steps + 1), desc=label, unit="step", mininterval=2.0):
        if step <= cfg.init_steps:
            action = rng.uniform(-1, 1, ACT_DIM).astype(np.float32)
        else:
            action = agent.act(obs[None], zero)[0]
        nxt, rew, term, trunc, _ = env.step(action)
        replay.add(obs[None], action[None], np.array([rew * cfg.reward_scale]), nxt[None],
                   np.array([float(term)]))
        obs = nxt
        if term or trunc:
            obs, _ = env.reset(seed=int(rng.integers(1 << 30)))
        if step > cfg.init_steps:
            agent.update(replay.sample(cfg.batch, rng))
        if step % cfg.eval_every == 0:
            curve.append((step, evaluate_tmaze(greedy(agent), task)))
            best.offer(step, curve[-1][1])
    best.restore()
    return curve, best.step or steps


def _sac_config(cfg: TMazeConfig, **kw) -> SACConfig:
    options = dict(expert_hidden=cfg.hidden, critic_hidden=cfg.hidden, batch_per_task=cfg.batch,
                   init_steps=cfg.init_steps, init_temperature=cfg.init_temperature,
                   alpha_lr=cfg.alpha_lr, device="cpu", per_task_alpha=False)
    return SACConfig(**{**options, **cfg.sac, **kw})


def _composite_gate_agent(cfg: TMazeConfig, ctx: dict[str, torch.Tensor],
                          experts: GaussianExperts) -> SAC:
    """SAC that learns only a state-aware gate over the frozen ``experts`` on the composite task."""
    gate = GatingNetwork(ctx["red-then-blue"].shape[1], 2, state_dim=OBS_DIM)
    gate.fit_normalizer(torch.cat(list(ctx.values())))
    return SAC(_sac_config(cfg, freeze_experts=True, gate_uses_state=True), ctx["red-then-blue"],
               actor=LexpolActor(experts, gate), obs_dim=OBS_DIM, act_dim=ACT_DIM)


def stack_experts(experts: list[GaussianExperts]) -> GaussianExperts:
    """One stacked module from several single-expert modules (weights copied)."""
    out = GaussianExperts(len(experts), experts[0].obs_dim, experts[0].act_dim, experts[0].hidden)
    with torch.no_grad():
        for i, e in enumerate(experts):
            for w_out, w_in in zip(out.net.weights, e.net.weights, strict=True):
                w_out[i].copy_(w_in[0])
            for b_out, b_in in zip(out.net.biases, e.net.biases, strict=True):
                b_out[i].copy_(b_in[0])
    return out


def gate_map(actor: LexpolActor, ctx: torch.Tensor, red_reached: bool,
             resolution: float = 0.04) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gate weights over a grid of the T: ``(xs, ys, weights[y, x, k])``, NaN outside the T."""
    xs = np.arange(-1.0 + resolution / 2, 1.0, resolution)
    ys = np.arange(-1.0 + resolution / 2, 1.0, resolution)
    weights = np.full((len(ys), len(xs), actor.gate.k), np.nan)
    pts = [(j, i, x, y) for j, y in enumerate(ys) for i, x in enumerate(xs) if inside(x, y)]
    obs = torch.tensor([[x, y, float(red_reached)] for _, _, x, y in pts], dtype=torch.float32)
    with torch.no_grad():
        w = actor.gate(ctx.expand(len(obs), -1), obs).numpy()
    for (j, i, _, _), wk in zip(pts, w, strict=True):
        weights[j, i] = wk
    return xs, ys, weights


def plot_gate_maps(actor: LexpolActor, ctx: torch.Tensor, names: list[str], path: Path,
                   title: str) -> None:
    """Two panels (before and after red is reached): colour = dominant expert, intensity = its
    gate weight."""
    from matplotlib.patches import Circle

    colours = {"blue": np.array([0.15, 0.35, 0.95]), "red": np.array([0.9, 0.15, 0.15])}
    with saved_figure(path, 1, 2, figsize=(9, 4.5)) as (fig, axes):
        for ax, flag in zip(axes, (False, True), strict=True):
            xs, ys, w = gate_map(actor, ctx, flag)
            img = np.ones((*w.shape[:2], 3))
            valid = ~np.isnan(w[..., 0])
            dom = np.nanargmax(np.where(valid[..., None], w, -1), axis=-1)
            for k, name in enumerate(names):
                sel = valid & (dom == k)
                strength = w[..., k][sel][:, None]
                img[sel] = 1 - strength * (1 - colours[name])
            img[~valid] = 0.2
            ax.imshow(img, origin="lower", extent=(-1, 1, -1, 1))
            ax.add_patch(Circle(BLUE, GOAL_RADIUS, fill=False, color="navy", lw=2))
            ax.add_patch(Circle(RED, GOAL_RADIUS, fill=False, color="darkred", lw=2))
            ax.set_title("before red is reached" if not flag else "after red (way back to blue)")
            ax.set_xticks([])
            ax.set_yticks([])
        fig.suptitle(f"{title}\ncolour: dominant expert (blue / red), intensity: its gate weight")


def run_experiment(cfg: TMazeConfig) -> dict:
    """Setting 1: train the two experts, freeze them, train the gate on the composite; write
    ``experts.pt``, ``gate.pt``, ``summary.json``, ``gate_map.png`` and ``curves.png``."""
    out = Path(cfg.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    set_determinism(cfg.deterministic)
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    encoder = TextEncoder(cfg.encoder)
    ctx = {t: torch.as_tensor(encoder.encode(text))[None] for t, text in TASK_TEXTS.items()}
    t0 = time.monotonic()
    curves: dict[str, list] = {}
    experts = []
    kept_steps = {}
    for task in ("blue", "red"):
        agent = SAC(_sac_config(cfg, num_experts=1), ctx[task], obs_dim=OBS_DIM, act_dim=ACT_DIM)
        curves[task], kept_steps[task] = _train(agent, task, cfg.expert_steps, cfg,
                                                f"expert {task}", rng, agent.actor.experts)
        experts.append(copy.deepcopy(agent.actor.experts))
    expert_minutes = (time.monotonic() - t0) / 60
    stacked = stack_experts(experts)
    torch.save(stacked.state_dict(), out / "experts.pt")
    agent = _composite_gate_agent(cfg, ctx, stacked)
    t1 = time.monotonic()
    curves["red-then-blue"], kept_steps["red-then-blue"] = _train(
        agent, "red-then-blue", cfg.gate_steps, cfg, "gate", rng, agent.actor.gate)
    gate_minutes = (time.monotonic() - t1) / 60
    torch.save(agent.actor.gate.state_dict(), out / "gate.pt")
    plot_gate_maps(agent.actor, ctx["red-then-blue"], ["blue", "red"], out / "gate_map.png",
                   "LEXPOL gate over frozen SAC experts, task: " + TASK_TEXTS["red-then-blue"])
    _plot_success(curves, out / "curves.png")
    summary = {
        "config": asdict(cfg),
        "expert_success": {t: dict(curves[t])[kept_steps[t]] for t in ("blue", "red")},
        "expert_success_final": {t: curves[t][-1][1] for t in ("blue", "red")},
        "composite_success_final": curves["red-then-blue"][-1][1],
        "composite_success_best": max(s for _, s in curves["red-then-blue"]),
        "kept_step": kept_steps,
        "composite_success_100": evaluate_tmaze(greedy(agent), "red-then-blue", 100),
        "expert_minutes": round(expert_minutes, 2),
        "gate_minutes": round(gate_minutes, 2),
        "curves": curves,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    export_bundle(out)
    return summary


def _train_two_tasks(agent: SAC, steps: int, cfg: TMazeConfig, rng: np.random.Generator
                     ) -> tuple[list[tuple[int, float, float]], int]:
    """End-to-end LEXPOL on "blue" and "red" together: one env per task, one replay per task.
    The actor ends at its best evaluation (mean over the two tasks); returns the curve and that
    evaluation's step."""
    best = BestSnapshot(agent.actor)
    tasks = ("blue", "red")
    envs = [TMazeEnv(t) for t in tasks]
    replay = MultiTaskReplay(2, steps, OBS_DIM, ACT_DIM)
    obs = np.stack([e.reset(seed=int(rng.integers(1 << 30)))[0] for e in envs])
    ids = np.arange(2)
    curve = []
    for step in tqdm(range(1, steps + 1), desc="end-to-end", unit="step", mininterval=2.0):
        if step <= cfg.init_steps:
            actions = rng.uniform(-1, 1, (2, ACT_DIM)).astype(np.float32)
        else:
            actions = agent.act(obs, ids)
        results = [e.step(a) for e, a in zip(envs, actions, strict=True)]
        nxt = np.stack([r[0] for r in results])
        replay.add(obs, actions, np.array([r[1] * cfg.reward_scale for r in results]), nxt,
                   np.array([float(r[2]) for r in results]))
        obs = nxt.copy()
        for i, (e, r) in enumerate(zip(envs, results, strict=True)):
            if r[2] or r[3]:
                obs[i] = e.reset(seed=int(rng.integers(1 << 30)))[0]
        if step > cfg.init_steps:
            agent.update(replay.sample(cfg.batch // 2, rng))
        if step % cfg.eval_every == 0:
            curve.append((step, *(evaluate_tmaze(greedy(agent, i), t)
                                  for i, t in enumerate(tasks))))
            best.offer(step, float(np.mean(curve[-1][1:])))
    best.restore()
    return curve, best.step or steps


def expert_similarity(a: GaussianExperts, b: GaussianExperts, n: int = 2000,
                      seed: int = 0) -> np.ndarray:
    """Mean cosine similarity of deterministic actions, ``[i, j]`` for a's expert i and b's j,
    over states drawn uniformly in the T (both flag values)."""
    rng = np.random.default_rng(seed)
    pts = []
    while len(pts) < n:
        x, y = rng.uniform(-1, 1, 2)
        if inside(x, y):
            pts.append([x, y, float(rng.integers(2))])
    obs = torch.tensor(pts, dtype=torch.float32)
    with torch.no_grad():
        act_a, act_b = torch.tanh(a(obs)[0]), torch.tanh(b(obs)[0])
    cos = torch.nn.functional.cosine_similarity(act_a[:, None], act_b[None], dim=-1)
    return cos.mean(-1).numpy()


def skill_names(similarity: np.ndarray) -> list[str]:
    """Name each end-to-end expert after the separately trained skill it is most like
    (``similarity[i, j]``: e2e expert i vs. the blue (j=0) and red (j=1) experts)."""
    return ["blue" if row[0] >= row[1] else "red" for row in similarity]


def run_end_to_end(cfg: TMazeConfig, separate_experts: str | Path | None = None) -> dict:
    """Setting 2; writes ``e2e_*`` files into ``out_dir``. Compares with the experts saved by
    :func:`run_experiment` (``separate_experts``, default ``out_dir/experts.pt``)."""
    out = Path(cfg.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    set_determinism(cfg.deterministic)
    torch.manual_seed(cfg.seed + 1)
    rng = np.random.default_rng(cfg.seed + 1)
    encoder = TextEncoder(cfg.encoder)
    ctx = {t: torch.as_tensor(encoder.encode(text))[None] for t, text in TASK_TEXTS.items()}
    simple = torch.cat([ctx["blue"], ctx["red"]])
    t0 = time.monotonic()
    e2e = SAC(_sac_config(cfg, num_experts=2), simple, obs_dim=OBS_DIM, act_dim=ACT_DIM)
    curve, e2e_step = _train_two_tasks(e2e, 2 * cfg.expert_steps, cfg, rng)
    e2e_minutes = (time.monotonic() - t0) / 60
    experts = copy.deepcopy(e2e.actor.experts)
    torch.save(experts.state_dict(), out / "e2e_experts.pt")
    with torch.no_grad():
        simple_weights = e2e.actor.gate(simple).numpy()
    agent = _composite_gate_agent(cfg, ctx, experts)
    t1 = time.monotonic()
    gate_curve, gate_step = _train(agent, "red-then-blue", cfg.gate_steps, cfg, "e2e gate", rng,
                                   agent.actor.gate)
    gate_minutes = (time.monotonic() - t1) / 60
    torch.save(agent.actor.gate.state_dict(), out / "e2e_gate.pt")
    separate = GaussianExperts(2, OBS_DIM, ACT_DIM, cfg.hidden)
    separate.load_state_dict(torch.load(Path(separate_experts or out / "experts.pt"),
                                        weights_only=True))
    sim = expert_similarity(experts, separate)
    plot_gate_maps(agent.actor, ctx["red-then-blue"], skill_names(sim), out / "e2e_gate_map.png",
                   "LEXPOL trained end to end, experts frozen, new gate: "
                   + TASK_TEXTS["red-then-blue"])
    summary = {
        "config": asdict(cfg),
        "simple_task_success_final": {"blue": curve[-1][1], "red": curve[-1][2]},
        "simple_task_success": dict(zip(("blue", "red"), dict((c[0], c[1:]) for c in curve)[
            e2e_step], strict=True)),
        "kept_step": {"end_to_end": e2e_step, "gate": gate_step},
        "simple_task_gate_weights": {"blue": simple_weights[0].tolist(),
                                     "red": simple_weights[1].tolist()},
        "composite_success_100": evaluate_tmaze(greedy(agent), "red-then-blue", 100),
        "action_cosine_e2e_vs_separate": {
            f"e2e expert {i}": {"blue expert": float(sim[i, 0]), "red expert": float(sim[i, 1])}
            for i in range(2)},
        "e2e_minutes": round(e2e_minutes, 2), "gate_minutes": round(gate_minutes, 2),
        "curve_simple": curve, "curve_composite": gate_curve,
    }
    (out / "e2e_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot_end_to_end_curves(summary, out / "e2e_curves.png")
    return summary


def run_seeds(cfg: TMazeConfig, seeds: list[int], end_to_end: bool = False) -> dict:
    """Setting 1 (or 2) once per seed, each in ``out_dir/seed{N}`` (a seed already finished there
    with the same config is not run again, so an interrupted run resumes); writes ``seeds.md`` and
    ``seeds.json`` (``e2e_seeds.*`` for setting 2) in ``out_dir`` with the per-seed figures and
    the composite's mean +- stderr. The seed whose figures stand for the experiment is the median
    one by composite success (the lower of the two middle seeds for an even count)."""
    out = Path(cfg.out_dir)
    rows = []
    run, simple = ((run_end_to_end, "simple_task_success") if end_to_end
                   else (run_experiment, "expert_success"))
    for seed in seeds:
        seed_cfg = replace(cfg, seed=seed, out_dir=str(out / f"seed{seed}"))
        done = Path(seed_cfg.out_dir) / ("e2e_summary.json" if end_to_end else "summary.json")
        s = json.loads(done.read_text()) if done.is_file() else {}
        if s.get("config") == json.loads(json.dumps(asdict(seed_cfg))):
            print(f"seed {seed}: done before with this config ({done})", flush=True)
        else:  # a seed that has not finished with this config runs (again) from its start
            s = run(seed_cfg)
        rows.append({"seed": seed, "simple": s[simple], "composite": s["composite_success_100"],
                     "kept_step": s["kept_step"]})
    composite = [r["composite"] for r in rows]
    mean, se = mean_stderr(composite)
    shown = median_seed({r["seed"]: r["composite"] for r in rows})
    prefix = "e2e_" if end_to_end else ""
    summary = {"setting": 2 if end_to_end else 1, "seeds": rows, "composite_mean": mean,
               "composite_stderr": se, "seeds_at_least_0.9": sum(c >= 0.9 for c in composite),
               "shown_seed": shown}
    title = ("Setting 2: LEXPOL end to end, experts frozen, new gate" if end_to_end
             else "Setting 1: separately trained experts, frozen, gate learned")
    lines = [f"# T-maze {title}", "",
             f"`lexpol tmaze --seeds {' '.join(map(str, seeds))}"
             f"{' --end-to-end' if end_to_end else ''}`; simple-task success of the handed-on "
             "(best-evaluated) experts, composite success over 100 episodes of the best gate.",
             "", "| seed | blue | red | composite (100 episodes) | kept from step |",
             "| --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r['seed']} | {r['simple']['blue']:.2f} | {r['simple']['red']:.2f} | "
                     f"{r['composite']:.2f} | {json.dumps(r['kept_step'])} |")
    lines += ["", f"Composite: **{mean:.2f} +- {se:.2f}** (mean +- stderr over {len(rows)} seeds); "
              f"{summary['seeds_at_least_0.9']} of {len(rows)} seeds at >= 0.9. Figures: seed "
              f"{shown} (the median seed), `seed{shown}/{prefix}gate_map.png`.", ""]
    (out / f"{prefix}seeds.md").write_text("\n".join(lines))
    (out / f"{prefix}seeds.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def plot_end_to_end_curves(summary: dict, path: Path) -> None:
    """Setting 2's success curves (simple tasks end to end, then the composite's new gate)."""
    simple = summary["curve_simple"]
    _plot_success({"blue": [(s, b) for s, b, _ in simple], "red": [(s, r) for s, _, r in simple],
                   "red-then-blue": summary["curve_composite"]}, path)


def load_actor(out_dir: str | Path, encoder: TextEncoder | None = None
               ) -> tuple[LexpolActor, torch.Tensor]:
    """The trained T-maze actor (frozen experts + gate) and the composite task's context."""
    out = Path(out_dir)
    summary = json.loads((out / "summary.json").read_text())
    hidden = tuple(summary["config"]["hidden"])
    encoder = encoder or TextEncoder(summary["config"]["encoder"])
    experts = GaussianExperts(2, OBS_DIM, ACT_DIM, hidden)
    experts.load_state_dict(torch.load(out / "experts.pt", weights_only=True))
    gate = GatingNetwork(encoder.dim, 2, state_dim=OBS_DIM)
    gate.load_state_dict(torch.load(out / "gate.pt", weights_only=True))
    ctx = torch.as_tensor(encoder.encode(TASK_TEXTS["red-then-blue"]))[None]
    return LexpolActor(experts, gate).eval(), ctx


def export_bundle(out_dir: str | Path) -> Path:
    """Write ``out_dir/bundle``: the trained T-maze actor as a policy bundle, which the
    gating-policy node serves in the simulator's ``tmaze-*`` scenes."""
    from lexpol.bundle import GatedPolicy, save_bundle
    from lexpol.experts import NetworkExperts

    summary = json.loads((Path(out_dir) / "summary.json").read_text())
    encoder = TextEncoder(summary["config"]["encoder"])
    actor, _ = load_actor(out_dir, encoder)
    served = GatedPolicy(NetworkExperts(actor.experts, ["go-blue", "go-red"]), actor.gate,
                         encoder.encoder_id, ("tmaze-red-then-blue",),
                         {"trainer": "lexpol tmaze"})
    return save_bundle(served, Path(out_dir) / "bundle")


def _plot_success(curves: dict[str, list], path: Path) -> None:
    with saved_figure(path) as (_, ax):
        for label, pts in curves.items():
            if pts:
                ax.plot(*zip(*pts, strict=True), marker="o", label=TASK_TEXTS[label])
        grid_and_legend(ax, xlabel="SAC steps", ylabel="success (20 episodes)",
                        ylim=(-0.02, 1.02))

"""Distilling MetaWorld's scripted controllers into a LEXPOL actor, by DAgger.

The student is the actor SAC trains and the bundle serves: ``k`` stacked Gaussian experts and
a language gate on the frozen text embedding; its action is ``tanh(sum_i w_i(text) mu_i(s))``.
The teacher of every task is that task's scripted controller.

Each round:

1. **Roll out** one episode per sub-env at a time on the benchmark's vector env. Every episode
   draws one training text of its task (paraphrase augmentation). At every step the teacher acts
   with probability ``beta`` (with Gaussian noise ``teacher_noise``, so the data covers the
   teacher's own near-misses), the student otherwise; ``beta`` is 1 in round 0 (behaviour
   cloning) and ``beta_decay ** round`` after it.
2. **Label** every visited state with the teacher's action and add it to the data set
   (aggregated over all rounds).
3. **Fit** the student: ``updates_per_round`` Adam steps of the mean squared (or absolute,
   ``loss``) error between the student's action and the teacher's (clipped to ``target_clip``,
   which tanh can reach), on batches with the same number of states from every task.
4. **Evaluate** on separate env seeds (the protocol's 5 episodes per task, canonical texts); the
   bundle kept is the best-evaluated round's.
"""

from __future__ import annotations

import copy
import json
import time
from contextlib import nullcontext
from dataclasses import asdict, dataclass, replace

import numpy as np
import torch
import torch.nn.functional as F
from tqdm import tqdm

from lexpol.bundle import GatedPolicy, save_bundle
from lexpol.catalogue import load_catalogue
from lexpol.cpu import use_bf16
from lexpol.encoder import DEFAULT_ENCODER, TextEncoder
from lexpol.envs import EPISODE_STEPS, make_vector_env
from lexpol.evaluation import LearningCurve, evaluate, plot_curves
from lexpol.experts import NetworkExperts, ScriptedExperts
from lexpol.models import GatingNetwork, GaussianExperts, LexpolActor
from lexpol.run_folder import save_checkpoint, start_run
from lexpol.spaces import ACT_DIM, OBS_DIM

__all__ = ["DaggerData", "DistillConfig", "collect_round", "fit_student", "train_distill"]


@dataclass
class DistillConfig:
    """Options of ``lexpol distill`` (``algorithm: distill``)."""

    algorithm: str = "distill"
    """Which trainer reads this config: ``distill`` (this one), ``gate`` or ``sac``."""
    benchmark: str = "MT10"
    """Tasks to distil: ``MT10``, ``MT50`` or one task name."""
    num_experts: int | None = None
    """Experts in the student (``None``: one per task)."""
    expert_hidden: tuple[int, ...] = (256, 256)
    """Hidden layer sizes of each expert."""
    gate_hidden: tuple[int, ...] = (50, 50)
    """Hidden layer sizes of the gating MLP."""
    encoder: str = DEFAULT_ENCODER
    """Text encoder id or local Hugging Face model folder."""
    paraphrases: bool = True
    """Each episode draws one of its task's training texts (``False``: the canonical one)."""
    rounds: int = 8
    """DAgger rounds (round 0 is behaviour cloning)."""
    episodes_per_round: int = 10
    """Episodes per task collected in each round."""
    beta_decay: float = 0.5
    """The teacher acts with probability ``beta_decay ** round`` from round 1 on."""
    teacher_noise: float = 0.1
    """Std of the Gaussian noise added to the teacher's executed actions (not to its labels)."""
    loss: str = "mse"
    """Action loss: ``mse`` or ``l1``. Where the teacher switches phase (its action flips within
    a small move), MSE fits the average of both sides, an action neither side takes; L1 fits
    the median, one side or the other."""
    target_clip: float = 0.99
    """Teacher actions are clipped to +-this before the loss (tanh never reaches 1)."""
    updates_per_round: int = 1500
    """Adam steps on the aggregated data after each round's rollouts."""
    batch: int = 1024
    """States per Adam step (the same number from every task)."""
    lr: float = 1e-3
    """Adam learning rate."""
    bf16: bool = True
    """bf16 autocast for the fit (a CPU with AMX or AVX512-BF16; fp32 on others)."""
    episode_steps: int = EPISODE_STEPS
    """Episode length."""
    eval_episodes: int = 5
    """Episodes per task in each evaluation (the protocol's 5)."""
    seed: int = 0
    """Seed of torch, the rollouts and (offset by 1000) the evaluation env."""
    deterministic: bool = False
    """Use only torch's deterministic algorithms (and one thread), so that a run can be replayed
    exactly on the same machine; other machines may still differ (their kernels)."""
    time_limit_min: float = 60.0
    """Stop after the round that crosses this many minutes."""
    out_dir: str = "runs/distill"
    """Where the curve, checkpoint and bundle are written."""


LOSSES = {"mse": F.mse_loss, "l1": F.l1_loss}


class DaggerData:
    """The aggregated data set: visited states, their task and text, the teacher's action."""

    def __init__(self, n_tasks: int) -> None:
        self.n_tasks = n_tasks
        self.obs = np.zeros((0, OBS_DIM), np.float32)
        self.task = np.zeros(0, np.int64)
        self.text = np.zeros(0, np.int64)
        self.target = np.zeros((0, ACT_DIM), np.float32)

    def __len__(self) -> int:
        return len(self.obs)

    def add(self, obs: np.ndarray, task: np.ndarray, text: np.ndarray,
            target: np.ndarray) -> None:
        self.obs = np.concatenate([self.obs, np.asarray(obs, np.float32)])
        self.task = np.concatenate([self.task, task])
        self.text = np.concatenate([self.text, text])
        self.target = np.concatenate([self.target, np.asarray(target, np.float32)])

    def balanced_batches(self, batch: int, count: int, rng: np.random.Generator
                         ) -> np.ndarray:
        """``count`` batches of row indices, ``batch // n_tasks`` rows from each task."""
        per_task = max(1, batch // self.n_tasks)
        by_task = [np.flatnonzero(self.task == t) for t in range(self.n_tasks)]
        by_task = [rows for rows in by_task if len(rows)]
        return np.concatenate(
            [rows[rng.integers(len(rows), size=(count, per_task))] for rows in by_task], axis=1)


def fit_student(actor: LexpolActor, opt: torch.optim.Optimizer, data: DaggerData,
                embeddings: list[torch.Tensor], cfg: DistillConfig, rng: np.random.Generator
                ) -> float:
    """``cfg.updates_per_round`` Adam steps of the action loss; the mean loss of the last 10%."""
    if cfg.loss not in LOSSES:
        raise ValueError(f"loss must be one of {tuple(LOSSES)}, not {cfg.loss!r}")
    action_loss = LOSSES[cfg.loss]
    autocast = (torch.autocast("cpu", dtype=torch.bfloat16) if use_bf16(cfg.bf16)
                else nullcontext())
    obs = torch.from_numpy(data.obs)
    target = torch.from_numpy(data.target).clamp(-cfg.target_clip, cfg.target_clip)
    ctx_table = torch.cat(embeddings)
    offsets = np.cumsum([0] + [len(e) for e in embeddings])[:-1]
    ctx_row = torch.from_numpy(offsets[data.task] + data.text)
    losses = []
    for rows in rng.permutation(data.balanced_batches(cfg.batch, cfg.updates_per_round, rng)):
        rows = torch.from_numpy(rows)
        with autocast:
            action = actor.deterministic(obs[rows], ctx_table[ctx_row[rows]])  # the served action
        loss = action_loss(action.float(), target[rows])
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        losses.append(loss.item())
    tail = losses[-max(1, len(losses) // 10):]
    return float(np.mean(tail))


@torch.no_grad()
def collect_round(actor: LexpolActor, teacher: ScriptedExperts, envs,
                  embeddings: list[torch.Tensor], beta: float, cfg: DistillConfig,
                  rng: np.random.Generator, data: DaggerData) -> int:
    """Roll out ``cfg.episodes_per_round`` episodes per task; every state labelled by the
    teacher goes into ``data``. Returns the number of states added."""
    n = len(embeddings)
    tasks = np.arange(n)
    texts = np.zeros(n, np.int64)
    episodes = np.zeros(n, np.int64)

    def draw_texts(rows: np.ndarray) -> None:
        for i in rows:
            texts[i] = rng.integers(len(embeddings[i])) if cfg.paraphrases else 0

    draw_texts(tasks)
    obs, _ = envs.reset()
    added = 0
    while (episodes < cfg.episodes_per_round).any():
        label = teacher.actions(obs, which=tasks)
        collecting = episodes < cfg.episodes_per_round
        data.add(obs[collecting], tasks[collecting], texts[collecting], label[collecting])
        added += int(collecting.sum())
        ctx = torch.stack([embeddings[i][texts[i]] for i in tasks])
        action = actor.deterministic(torch.as_tensor(obs, dtype=torch.float32), ctx).numpy()
        use_teacher = rng.random(n) < beta
        noisy = label + cfg.teacher_noise * rng.standard_normal(label.shape)
        action = np.where(use_teacher[:, None], noisy, action).clip(-1.0, 1.0)
        obs, _, term, trunc, _ = envs.step(action)
        done = np.flatnonzero(term | trunc)
        episodes[done] += 1
        draw_texts(done)
    return added


def train_distill(cfg: DistillConfig, progress: bool = True) -> dict:
    """Distil; write ``curve.csv``, ``curve.png``, ``checkpoint.pt``, ``summary.json`` and the
    best round's ``bundle/``. Resumes after the last completed round when a checkpoint is there.
    """
    cfg = replace(cfg, bf16=use_bf16(cfg.bf16))  # decided once per run; the bundle records it
    out, rng = start_run(cfg.out_dir, cfg.seed, cfg.deterministic)
    catalogue = load_catalogue()
    tasks = catalogue.benchmark(cfg.benchmark)
    teacher = ScriptedExperts(tasks)
    encoder = TextEncoder(cfg.encoder)
    texts = [catalogue.task(t).training_texts if cfg.paraphrases
             else (catalogue.task(t).description,) for t in tasks]
    embeddings = [torch.as_tensor(encoder.encode(list(ts))) for ts in texts]
    canonical = torch.stack([e[0] for e in embeddings])

    k = cfg.num_experts or len(tasks)
    actor = LexpolActor(GaussianExperts(k, OBS_DIM, ACT_DIM, cfg.expert_hidden),
                        GatingNetwork(encoder.dim, k, cfg.gate_hidden))
    actor.gate.fit_normalizer(torch.cat(embeddings))
    opt = torch.optim.Adam(actor.parameters(), lr=cfg.lr)
    data = DaggerData(len(tasks))
    curve = LearningCurve()
    state = {"round": 0, "best": -1.0, "best_round": None, "minutes": 0.0, "loss": [],
             "round_minutes": []}
    ckpt = out / "checkpoint.pt"
    if ckpt.is_file():
        saved = torch.load(ckpt, weights_only=False)
        actor.load_state_dict(saved["actor"])
        opt.load_state_dict(saved["opt"])
        data, curve, state, rng = saved["data"], saved["curve"], saved["state"], saved["rng"]

    def policy() -> GatedPolicy:
        served = copy.deepcopy(actor)
        # the gate chooses which expert serves which task: expert i is not task i's
        names = tuple(f"expert-{i}" for i in range(k))
        return GatedPolicy(NetworkExperts(served.experts, names), served.gate,
                           encoder.encoder_id, tasks,
                           {"config": asdict(cfg), "trainer": "distill-dagger",
                            "round": state["round"]})

    envs = make_vector_env(cfg.benchmark, seed=cfg.seed + 7919 * state["round"],
                           episode_steps=cfg.episode_steps, terminate_on_success=True)
    eval_envs = make_vector_env(cfg.benchmark, seed=cfg.seed + 1000,
                                episode_steps=cfg.episode_steps, terminate_on_success=True)
    t0 = time.monotonic() - 60 * state["minutes"]
    bar = tqdm(total=cfg.rounds, initial=state["round"], desc="distill", unit="round",
               disable=not progress)
    while state["round"] < cfg.rounds and time.monotonic() - t0 < 60 * cfg.time_limit_min:
        r = state["round"]
        beta = 1.0 if r == 0 else cfg.beta_decay ** r
        collect_round(actor, teacher, envs, embeddings, beta, cfg, rng, data)
        state["loss"].append(fit_student(actor, opt, data, embeddings, cfg, rng))
        state["round"] = r + 1
        served = policy()
        result = evaluate(lambda o, p=served: p.act(o, canonical).action, eval_envs,
                          cfg.eval_episodes)
        state["minutes"] = (time.monotonic() - t0) / 60
        state.setdefault("round_minutes", []).append(round(state["minutes"], 2))
        curve.add(state["round"], result)
        if result.mean > state["best"]:
            state["best"], state["best_round"] = result.mean, state["round"]
            save_bundle(served, out / "bundle")
        curve.write_csv(out / "curve.csv")
        plot_curves({"distilled LEXPOL": [curve]}, out / "curve.png", xlabel="DAgger round")
        save_checkpoint({"actor": actor.state_dict(), "opt": opt.state_dict(), "data": data,
                         "curve": curve, "state": state, "rng": rng}, ckpt)
        bar.set_postfix(success=f"{result.mean:.2f}", best=f"{state['best']:.2f}",
                        beta=f"{beta:.2f}", states=len(data), loss=f"{state['loss'][-1]:.4f}",
                        min=f"{state['minutes']:.1f}", refresh=False)
        bar.update(1)
    bar.close()
    envs.close()
    eval_envs.close()
    best = max(curve.results, key=lambda res: res.mean)
    summary = {"best_mean_success": state["best"], "best_round": state["best_round"],
               "final_mean_success": curve.results[-1].mean, "rounds": state["round"],
               "states": len(data), "minutes": round(state["minutes"], 2),
               "fit_loss": state["loss"], "per_task_at_best": best.per_task,
               "curve": [[r, res.mean] for r, res in zip(curve.steps, curve.results, strict=True)],
               # minutes since the start at the end of each round, its evaluation included
               "round_minutes": state.get("round_minutes", [])}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary

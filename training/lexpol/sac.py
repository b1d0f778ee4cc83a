"""Soft Actor-Critic for the LEXPOL actor, read top to bottom (CleanRL style).

Twin Q networks with Polyak-averaged targets, automatic entropy tuning (one temperature, or one
per task as in CARE), a replay buffer per task and batches of ``batch_per_task x n_tasks``.
The actor is :class:`~lexpol.models.LexpolActor`; with ``freeze_experts`` only the gate (and the
critics) learn. Optional bf16 autocast on CPU (AMX) or CUDA.
"""

from __future__ import annotations

import contextlib
import copy
import json
import math
import sys
import time
from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch.nn import functional as F
from tqdm import tqdm

from lexpol.bundle import (
    GatedPolicy,
    check_residual_scale,
    load_bundle,
    residual_action,
    save_bundle,
)
from lexpol.catalogue import load_catalogue
from lexpol.cpu import retain_freed_memory, use_bf16
from lexpol.encoder import DEFAULT_ENCODER, TextEncoder
from lexpol.envs import EPISODE_STEPS, make_vector_env
from lexpol.evaluation import LearningCurve, evaluate, plot_curves
from lexpol.experts import NetworkExperts
from lexpol.models import GatingNetwork, GaussianExperts, LexpolActor, TwinCritic
from lexpol.run_folder import ProgressFile, save_checkpoint, start_run
from lexpol.spaces import ACT_DIM, OBS_DIM

__all__ = ["METHODS", "ONE_HOT_METHODS", "SAC", "SPEED_ONLY_OPTIONS", "MultiTaskReplay",
           "SACConfig", "build_actor", "train_sac"]

METHODS = ("lexpol", "care", "lexpol_care", "film", "mtsac", "soft_modularization", "amesac")
"""Actors SAC trains (``method:``); the paper's one SAC per task is ``mtsac`` on one task."""
ONE_HOT_METHODS = ("mtsac", "soft_modularization", "amesac")
"""Methods conditioned on a one-hot task id instead of the language embedding."""


@dataclass
class SACConfig:
    """Options of ``lexpol train`` with ``algorithm: sac`` (LEXPOL end-to-end, or gate only)."""

    algorithm: str = "sac"
    """Which trainer reads this config: ``sac`` (this one) or ``gate``."""
    method: str = "lexpol"
    """Actor: ``lexpol`` (gated experts), ``care``, ``lexpol_care`` (both mixtures, each with
    its own gate), ``film``, or the one-hot ``mtsac``, ``soft_modularization``, ``amesac``."""
    num_encoders: int = 6
    """CARE's number of state encoders (paper: 6 for MT10, 10 for MT50)."""
    benchmark: str = "MT10"
    """Tasks to train on: ``MT10``, ``MT50`` or one task name."""
    encoder: str = DEFAULT_ENCODER
    """Text encoder id or local Hugging Face model folder."""
    num_experts: int = 4
    """k, the number of sub-policies (LEXPOL) or of attended experts (AMESAC)."""
    expert_hidden: tuple[int, ...] = (400, 400, 400)
    """Hidden sizes of each expert (paper: three layers of 400)."""
    critic_hidden: tuple[int, ...] = (400, 400, 400)
    """Hidden sizes of each Q network."""
    gate_hidden: tuple[int, ...] = (50, 50)
    """Hidden sizes of the gating MLP (paper: two layers of 50)."""
    head: tuple[int, ...] | None = None
    """Hidden sizes of the trainable context head (``None``: no head)."""
    gate_uses_state: bool = False
    """Feed the state to the gate besides the context."""
    experts_from: str | None = None
    """Bundle whose network experts initialise the actor's experts."""
    freeze_experts: bool = False
    """Keep the experts fixed and learn only the gate (needs ``experts_from``)."""
    init_from: str | None = None
    """Bundle whose whole actor (network experts and gate, with its sizes) starts this one: RL
    fine-tuning, e.g. of a distilled bundle. Its actor then also explores in the first
    ``init_steps`` (instead of uniform noise)."""
    residual_over: str | None = None
    """Bundle whose policy the actor learns a correction of (residual RL): the env is given
    ``clip(base(obs) + residual_scale * actor's action, -1, 1)``, the actor (a fresh ``lexpol``
    one, sized by this config) starts with zero means, so the first rollouts are the base's own
    plus exploration noise, and the saved bundle is a residual one with the base inside."""
    residual_scale: float = 0.5
    """With ``residual_over``: the weight of the actor's action in the sum (in (0, 2])."""
    actor_delay: int = 0
    """Steps per task after ``init_steps`` in which only the critics learn and the actor is held
    (with ``init_from``: a critic that knows nothing would first pull a good actor off its
    policy)."""
    init_log_std: float | None = None
    """With ``init_from`` or ``residual_over``: start every expert's log-std at this constant
    instead of the bundle's or the fresh actor's (distillation fits only the means, so a
    distilled bundle's log-std is untrained and may explore nothing); ``None``: keep it."""
    anchor_weight: float = 0.0
    """With ``init_from`` or ``residual_over``: the actor's loss adds this x mean |Q| x the
    squared distance between its deterministic action and the starting actor's on the batch's
    states (for a residual: the correction's size), so fine-tuning stays near the policy it
    starts from (TD3+BC's form, whose alpha 2.5 is 0.4 here); 0: none."""
    total_steps: int = 100_000
    """Environment steps per task."""
    init_steps: int = 1500
    """Uniform-random exploration steps per task before learning."""
    batch_per_task: int = 128
    """Transitions sampled from each task's replay per update."""
    buffer_per_task: int = 100_000
    """Replay capacity per task."""
    actor_lr: float = 3e-4
    """Adam learning rate of the actor."""
    critic_lr: float = 3e-4
    """Adam learning rate of the critics."""
    alpha_lr: float = 3e-4
    """Adam learning rate of the temperature."""
    betas: tuple[float, float] = (0.9, 0.999)
    """Adam betas of all optimisers."""
    fused_adam: bool = True
    """Adam as one fused kernel (the same update; torch's CPU default loops over tensors)."""
    compile: bool = False
    """``torch.compile`` the update: ~1.2x faster at batch 1280 on this CPU, ~10-20 s to compile."""
    discount: float = 0.99
    """Discount factor."""
    tau: float = 0.005
    """Polyak factor of the target critics."""
    init_temperature: float = 1.0
    """Initial entropy temperature."""
    per_task_alpha: bool = True
    """One learned temperature per task (CARE) instead of one for all."""
    target_entropy: float | None = None
    """Entropy the temperature steers the policy to (``None``: minus the action size)."""
    episode_steps: int = EPISODE_STEPS
    """Episode length."""
    eval_every: int = 10_000
    """Evaluate every this many steps per task."""
    eval_episodes: int = 5
    """Episodes per task per evaluation."""
    checkpoint_every: int = 5_000
    """Write a resumable checkpoint every this many steps per task."""
    bf16: bool = False
    """bf16 autocast for forward passes (CUDA, or a CPU with AMX or AVX512-BF16; fp32 elsewhere)."""
    device: str = "auto"
    """``auto`` (CUDA when present), ``cpu`` or ``cuda``."""
    seed: int = 0
    """Seed of torch, numpy and the envs."""
    deterministic: bool = False
    """Use only torch's deterministic algorithms (and one thread), so that a run can be replayed
    exactly on the same machine; other machines may still differ (their kernels)."""
    out_dir: str = "runs/sac"
    """Where curve, checkpoint and bundle are written."""


SPEED_ONLY_OPTIONS = frozenset({"fused_adam", "compile"})
"""SACConfig fields that change how fast a run goes, not what it learns: a run may resume with
other values of these."""


def build_actor(cfg: SACConfig, contexts: torch.Tensor, obs_dim: int = OBS_DIM,
                act_dim: int = ACT_DIM) -> torch.nn.Module:
    """The actor ``cfg.method`` names, sized by ``cfg``; context normalisers fitted to ``contexts``.
    """
    from lexpol import baselines

    ctx_dim = contexts.shape[1]
    hidden = cfg.expert_hidden
    builders = {
        "lexpol": lambda: _lexpol_actor(cfg, ctx_dim, obs_dim, act_dim),
        "care": lambda: baselines.CAREActor(obs_dim, ctx_dim, act_dim, cfg.num_encoders,
                                            hidden=hidden),
        "lexpol_care": lambda: baselines.LexpolCareActor(obs_dim, ctx_dim, act_dim,
                                                         cfg.num_encoders, cfg.num_experts,
                                                         hidden=hidden),
        "film": lambda: baselines.FiLMActor(obs_dim, ctx_dim, act_dim, hidden),
        "mtsac": lambda: baselines.MTSACActor(obs_dim, ctx_dim, act_dim, hidden),
        "soft_modularization": lambda: baselines.SoftModularizationActor(
            obs_dim, ctx_dim, act_dim, module_dim=hidden[0], embed_dim=hidden[0]),
        "amesac": lambda: baselines.AMESACActor(obs_dim, ctx_dim, act_dim, cfg.num_experts,
                                                backbone_dim=hidden[0], value_dim=hidden[0],
                                                hidden=hidden[1:] or hidden),
    }
    if cfg.method not in builders:
        raise ValueError(f"unknown method {cfg.method!r}; use one of {', '.join(METHODS)}")
    actor = builders[cfg.method]()
    if cfg.method == "lexpol":
        actor.gate.fit_normalizer(contexts)
    elif hasattr(actor, "fit_normalizer"):
        actor.fit_normalizer(contexts)
    return actor


def _lexpol_actor(cfg: SACConfig, ctx_dim: int, obs_dim: int, act_dim: int) -> LexpolActor:
    gate = GatingNetwork(ctx_dim, cfg.num_experts, cfg.gate_hidden,
                         obs_dim if cfg.gate_uses_state else 0, cfg.head)
    return LexpolActor(GaussianExperts(cfg.num_experts, obs_dim, act_dim, cfg.expert_hidden), gate)


class MultiTaskReplay:
    """One ring buffer per task, sampled evenly across tasks.

    :param n_tasks: number of tasks.
    :param capacity: transitions per task.
    :param obs_dim: observation size.
    :param act_dim: action size.
    """

    def __init__(self, n_tasks: int, capacity: int, obs_dim: int, act_dim: int) -> None:
        self.obs = np.zeros((n_tasks, capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((n_tasks, capacity, obs_dim), np.float32)
        self.act = np.zeros((n_tasks, capacity, act_dim), np.float32)
        self.rew = np.zeros((n_tasks, capacity), np.float32)
        self.not_done = np.zeros((n_tasks, capacity), np.float32)
        self.capacity, self.pos, self.size = capacity, 0, 0

    def add(self, obs, act, rew, next_obs, terminated) -> None:
        """Add one transition per task (arrays with a leading task axis)."""
        i = self.pos
        self.obs[:, i], self.act[:, i], self.rew[:, i] = obs, act, rew
        self.next_obs[:, i], self.not_done[:, i] = next_obs, 1.0 - terminated
        self.pos = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, per_task: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
        """``per_task`` transitions of every task, flattened task-major, with ``task`` ids."""
        n = self.obs.shape[0]
        idx = rng.integers(0, self.size, size=(n, per_task))
        rows = np.arange(n)[:, None]
        return {
            "obs": self.obs[rows, idx].reshape(n * per_task, -1),
            "act": self.act[rows, idx].reshape(n * per_task, -1),
            "rew": self.rew[rows, idx].reshape(-1),
            "next_obs": self.next_obs[rows, idx].reshape(n * per_task, -1),
            "not_done": self.not_done[rows, idx].reshape(-1),
            "task": np.repeat(np.arange(n), per_task),
        }


class SAC:
    """SAC over a LEXPOL actor for ``n_tasks`` tasks with fixed context embeddings.

    :param cfg: hyperparameters.
    :param contexts: frozen context embedding per task, ``(n_tasks, ctx_dim)``.
    :param actor: the actor to train (built from ``cfg`` when ``None``).
    :param obs_dim: observation size (MetaWorld's 39 by default).
    :param act_dim: action size (MetaWorld's 4 by default).
    """

    def __init__(self, cfg: SACConfig, contexts: torch.Tensor,
                 actor: LexpolActor | None = None, obs_dim: int = OBS_DIM,
                 act_dim: int = ACT_DIM) -> None:
        self.cfg = cfg
        self.device = torch.device(
            ("cuda" if torch.cuda.is_available() else "cpu") if cfg.device == "auto"
            else cfg.device)
        if self.device.type == "cpu":
            retain_freed_memory()
        self.bf16 = use_bf16(cfg.bf16, self.device.type)
        """Whether the forward passes run under bf16 autocast (see :func:`lexpol.cpu.use_bf16`)."""
        n_tasks, ctx_dim = contexts.shape
        if actor is None:
            actor = build_actor(cfg, contexts, obs_dim, act_dim)
        self.actor = actor.to(self.device)
        self.contexts = contexts.to(self.device)
        self.critic = TwinCritic(obs_dim, ctx_dim, act_dim, cfg.critic_hidden).to(self.device)
        self.critic_target = TwinCritic(obs_dim, ctx_dim, act_dim, cfg.critic_hidden).to(
            self.device)
        self.critic_target.load_state_dict(self.critic.state_dict())
        self.critic_target.requires_grad_(False)
        if cfg.freeze_experts:
            self.actor.experts.requires_grad_(False)
        # The starting actor, frozen, for the anchor loss (taken before any update or resume).
        self.anchor = (copy.deepcopy(self.actor).requires_grad_(False) if cfg.anchor_weight
                       else None)
        actor_params = [p for p in self.actor.parameters() if p.requires_grad]
        self.actor_opt = self._adam(actor_params, cfg.actor_lr)
        self.critic_opt = self._adam(self.critic.parameters(), cfg.critic_lr)
        n_alpha = n_tasks if cfg.per_task_alpha else 1
        self.log_alpha = torch.full((n_alpha,), float(np.log(cfg.init_temperature)),
                                    device=self.device, requires_grad=True)
        self.alpha_opt = self._adam([self.log_alpha], cfg.alpha_lr)
        self.target_entropy = (-float(act_dim) if cfg.target_entropy is None
                               else float(cfg.target_entropy))
        self._update_step = torch.compile(self._step) if cfg.compile else self._step

    def _adam(self, params, lr: float) -> torch.optim.Adam:
        # torch's CPU default loops over tensors; fused: 1.14x on the update (bench_core section 5).
        return torch.optim.Adam(params, lr=lr, betas=self.cfg.betas, fused=self._fused)

    @property
    def _fused(self) -> bool | None:
        return self.cfg.fused_adam or None  # None, not False: torch's own choice of loop

    def _load_optimizer(self, opt: torch.optim.Adam, state: dict) -> None:
        opt.load_state_dict(state)
        for group in opt.param_groups:  # a loaded state brings its own flag: keep this run's
            group["fused"] = self._fused

    def _autocast(self):
        if not self.bf16:
            return contextlib.nullcontext()
        return torch.autocast(self.device.type, dtype=torch.bfloat16)

    def _critic_ctx(self, task: torch.Tensor) -> torch.Tensor:
        return self.actor.normalize_context(self.contexts[task])

    def alpha(self, task: torch.Tensor) -> torch.Tensor:
        idx = task if self.cfg.per_task_alpha else torch.zeros_like(task)
        return self.log_alpha[idx].exp()

    @torch.no_grad()
    def act(self, obs: np.ndarray, task: np.ndarray, deterministic: bool = False) -> np.ndarray:
        """Actions for ``obs (B, obs_dim)`` of tasks ``task (B,)``."""
        o = torch.as_tensor(obs, dtype=torch.float32, device=self.device)
        ctx = self.contexts[torch.as_tensor(task, device=self.device)]
        with self._autocast():
            a = self.actor.deterministic(o, ctx) if deterministic else self.actor.sample(o, ctx)[0]
        return a.float().cpu().numpy()

    def update(self, batch: dict[str, np.ndarray], learn_actor: bool = True) -> dict[str, float]:
        """One gradient step of critics, actor and temperature on ``batch`` (``learn_actor``
        false: of the critics only); the losses."""
        b = {k: torch.as_tensor(v, device=self.device) for k, v in batch.items()}
        step = self._update_step if learn_actor else self._critic_step
        return {k: v.item() for k, v in step(b).items()}

    def _critic_step(self, b: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        task = b["task"].long()
        alpha = self.alpha(task).detach()
        critic_loss = self._critic_update(b, self.contexts[task], self._critic_ctx(task), alpha)
        self._track_critics()
        return {"critic_loss": critic_loss.detach(), "alpha": alpha.mean()}

    def _critic_update(self, b: dict[str, torch.Tensor], ctx: torch.Tensor, cctx: torch.Tensor,
                       alpha: torch.Tensor) -> torch.Tensor:
        critic_loss = self._critic_loss(b, ctx, cctx, alpha)
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()
        return critic_loss

    def _track_critics(self) -> None:
        """Polyak step of the target critics towards the critics."""
        with torch.no_grad():
            torch._foreach_lerp_(list(self.critic_target.parameters()),
                                 list(self.critic.parameters()), self.cfg.tau)

    def _step(self, b: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        task, obs = b["task"].long(), b["obs"]
        ctx, cctx = self.contexts[task], self._critic_ctx(task)
        alpha = self.alpha(task).detach()

        critic_loss = self._critic_update(b, ctx, cctx, alpha)

        # Actor: maximise min-Q minus alpha * log-prob. The critics' weights are constants here,
        # so the backward pass skips their weight gradients (the critic step above is done).
        with self._autocast():
            new_a, logp, weights = self.actor.sample(obs, ctx)
            q_pi = self.critic(obs, cctx, new_a, frozen=True).float().min(0).values
        logp = logp.float()
        actor_loss = (alpha * logp - q_pi).mean()
        if self.anchor is not None:
            with self._autocast():
                with torch.no_grad():
                    start = self.anchor.deterministic(obs, ctx).float()
                drift = F.mse_loss(self.actor.deterministic(obs, ctx).float(), start)
            actor_loss = actor_loss + self.cfg.anchor_weight * q_pi.abs().mean().detach() * drift
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()

        # Temperature: match the target entropy (per task with per_task_alpha).
        alpha_loss = (self.alpha(task) * (-logp.detach() - self.target_entropy)).mean()
        self.alpha_opt.zero_grad(set_to_none=True)
        alpha_loss.backward()
        self.alpha_opt.step()

        self._track_critics()
        return {"critic_loss": critic_loss.detach(), "actor_loss": actor_loss.detach(),
                "alpha_loss": alpha_loss.detach(), "alpha": self.alpha(task).mean().detach(),
                "entropy": -logp.mean().detach()}

    def _critic_loss(self, b: dict[str, torch.Tensor], ctx: torch.Tensor, cctx: torch.Tensor,
                     alpha: torch.Tensor) -> torch.Tensor:
        """Both critics' TD loss against the soft Bellman target of the target critics."""
        with torch.no_grad(), self._autocast():
            next_a, next_logp, _ = self.actor.sample(b["next_obs"], ctx)
            target_q = self.critic_target(b["next_obs"], cctx, next_a).float().min(0).values
            target = b["rew"] + b["not_done"] * self.cfg.discount * (
                target_q - alpha * next_logp.float())
        with self._autocast():
            q = self.critic(b["obs"], cctx, b["act"]).float()
        return F.mse_loss(q[0], target) + F.mse_loss(q[1], target)

    def critic_loss(self, batch: dict[str, np.ndarray]) -> float:
        """The critic's TD loss on ``batch`` without updating anything."""
        b = {k: torch.as_tensor(v, device=self.device) for k, v in batch.items()}
        task = b["task"].long()
        with torch.no_grad(), torch.random.fork_rng(devices=[]):  # leave the caller's RNG be
            torch.manual_seed(0)
            return float(self._critic_loss(b, self.contexts[task], self._critic_ctx(task),
                                           self.alpha(task)))

    def state_dict(self) -> dict:
        return {"actor": self.actor.state_dict(), "critic": self.critic.state_dict(),
                "critic_target": self.critic_target.state_dict(),
                "actor_opt": self.actor_opt.state_dict(),
                "critic_opt": self.critic_opt.state_dict(), "log_alpha": self.log_alpha.detach(),
                "alpha_opt": self.alpha_opt.state_dict()}

    def load_state_dict(self, state: dict) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.critic_target.load_state_dict(state["critic_target"])
        self._load_optimizer(self.actor_opt, state["actor_opt"])
        self._load_optimizer(self.critic_opt, state["critic_opt"])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
        self._load_optimizer(self.alpha_opt, state["alpha_opt"])


def train_sac(cfg: SACConfig, progress: bool = True) -> dict:
    """Train LEXPOL with SAC on ``cfg.benchmark``; resumable from ``out_dir/checkpoint.pt``."""
    out, rng = start_run(cfg.out_dir, cfg.seed, cfg.deterministic)
    catalogue = load_catalogue()
    tasks = catalogue.benchmark(cfg.benchmark)
    encoder = TextEncoder(cfg.encoder)
    contexts = torch.as_tensor(encoder.encode([catalogue.task(t).description for t in tasks]))
    if cfg.method in ONE_HOT_METHODS:  # these condition on a one-hot task id, not language
        contexts = torch.eye(len(tasks))

    actor, base = None, None
    starts_from_a_policy = bool(cfg.init_from or cfg.residual_over)
    if cfg.init_log_std is not None and not starts_from_a_policy:
        raise ValueError("init_log_std sets the log-std of the policy the actor starts from: it "
                         "needs init_from or residual_over")
    if cfg.anchor_weight and not starts_from_a_policy:
        raise ValueError("anchor_weight keeps the actor near the policy it starts from: it needs "
                         "init_from or residual_over")
    if cfg.residual_over:
        if cfg.init_from or cfg.experts_from or cfg.method != "lexpol":
            raise ValueError("residual_over trains a fresh lexpol actor as a correction of a "
                             "bundle; it does not go with init_from, experts_from or another "
                             "method")
        check_residual_scale(cfg.residual_scale)  # before any training, not at the first save
        base = load_bundle(cfg.residual_over, encoder_id=encoder.encoder_id)
        actor = build_actor(cfg, contexts)
        actor.experts.zero_means()
        if cfg.init_log_std is not None:
            actor.experts.set_log_std(cfg.init_log_std)
    elif cfg.init_from:
        if cfg.experts_from or cfg.method != "lexpol":
            raise ValueError("init_from starts a lexpol actor from a bundle; it does not go with "
                             "experts_from or another method")
        source = load_bundle(cfg.init_from, encoder_id=encoder.encoder_id)
        if not isinstance(source.experts, NetworkExperts):
            raise ValueError(f"{cfg.init_from} has scripted experts; SAC needs network ones")
        actor = LexpolActor(source.experts.net.requires_grad_(True),
                            source.gate.requires_grad_(True))
        if cfg.init_log_std is not None:
            actor.experts.set_log_std(cfg.init_log_std)
    elif cfg.experts_from:
        source = load_bundle(cfg.experts_from, encoder_id=encoder.encoder_id)
        if not isinstance(source.experts, NetworkExperts):
            raise ValueError(f"{cfg.experts_from} has scripted experts; SAC needs network ones "
                             "(use algorithm: gate for scripted experts)")
        gate = GatingNetwork(contexts.shape[1], source.experts.k, cfg.gate_hidden,
                             OBS_DIM if cfg.gate_uses_state else 0, cfg.head)
        gate.fit_normalizer(contexts)
        actor = LexpolActor(source.experts.net.requires_grad_(True), gate)
    elif cfg.freeze_experts:
        raise ValueError("freeze_experts needs experts_from: a bundle with trained experts")
    agent = SAC(cfg, contexts, actor)
    n = len(tasks)
    replay = MultiTaskReplay(n, min(cfg.buffer_per_task, cfg.total_steps), OBS_DIM, ACT_DIM)
    curve, step, best, minutes_before = LearningCurve(), 0, -1.0, 0.0
    ckpt = out / "checkpoint.pt"
    if ckpt.is_file():
        try:
            state = torch.load(ckpt, weights_only=False)
        except Exception as e:  # any unreadable checkpoint gets the same advice
            raise ValueError(f"checkpoint {ckpt} cannot be read ({e}); delete it to start the "
                             "run over") from e
        agent.load_state_dict(state["agent"])
        replay, curve, step, best, rng = (state["replay"], state["curve"], state["step"],
                                          state["best"], state["rng"])
        minutes_before = state.get("minutes", float("nan"))  # older checkpoints lack it
        print(f"resuming {out} from step {step} per task", flush=True)

    envs = make_vector_env(cfg.benchmark, seed=cfg.seed + step, episode_steps=cfg.episode_steps)
    eval_envs = make_vector_env(cfg.benchmark, seed=cfg.seed + 1000,
                                episode_steps=cfg.episode_steps, terminate_on_success=True)
    task_ids = np.arange(n)
    base_contexts = contexts.numpy()

    def env_action(obs: np.ndarray, action: np.ndarray) -> np.ndarray:
        """What the envs are given for the actor's ``action``: itself, or the base's corrected."""
        if base is None:
            return action
        return residual_action(base, cfg.residual_scale, obs, base_contexts, action)

    def served(mean_success: float) -> GatedPolicy:
        names = tuple(f"expert-{i}" for i in range(agent.actor.experts.k))
        return GatedPolicy(NetworkExperts(_cpu_copy(agent.actor.experts), names),
                           _cpu_copy(agent.actor.gate), encoder.encoder_id, tasks,
                           {"config": asdict(cfg), "trainer": "sac", "steps_per_task": step,
                            "eval_mean_success": mean_success},
                           base=base, residual_scale=cfg.residual_scale)

    ep_return = np.zeros(n)
    finished_returns: list[float] = []

    def run_eval() -> None:
        nonlocal best
        result = evaluate(lambda o: env_action(o, agent.act(o, task_ids, deterministic=True)),
                          eval_envs, cfg.eval_episodes)
        curve.add(step, result)
        mean_return = float(np.mean(finished_returns)) if finished_returns else float("nan")
        with open(out / "returns.csv", "a") as f:  # training episodes since the last evaluation
            f.write(f"{step},{mean_return:.3f}\n")
        finished_returns.clear()
        curve.write_csv(out / "curve.csv")
        plot_curves({cfg.method: [curve]}, out / "curve.png", xlabel="steps per task")
        # The protocol reports the best evaluation, so the bundle is that policy (the latest of
        # equals); the checkpoint holds the latest one.
        if result.mean >= best:
            best = result.mean
            if cfg.method == "lexpol":  # the bundle format holds gated policies
                save_bundle(served(result.mean), out / "bundle")

    obs, _ = envs.reset()
    logs: dict[str, float] = {}
    t0 = time.monotonic()

    def minutes() -> float:  # over every session of this run (NaN: an older checkpoint's unknown)
        return minutes_before + (time.monotonic() - t0) / 60

    bar = tqdm(total=cfg.total_steps, initial=step, desc=f"{cfg.method} {out}", unit="step/task",
               disable=not progress, mininterval=0.1 if sys.stderr.isatty() else 30.0)
    progress_file = ProgressFile(out, cfg.total_steps)
    while step < cfg.total_steps:
        if step < cfg.init_steps and not starts_from_a_policy:
            action = rng.uniform(-1, 1, size=(n, ACT_DIM)).astype(np.float32)
        else:
            action = agent.act(obs, task_ids)
        next_obs, rew, term, trunc, infos = envs.step(env_action(obs, action))
        done = term | trunc
        real_next = next_obs.copy()
        if done.any():  # SAME_STEP autoreset: the true last observation is in final_obs
            real_next[done] = np.stack(infos["final_obs"][done])
        replay.add(obs, action, rew, real_next, term.astype(np.float32))
        ep_return += rew
        finished_returns.extend(ep_return[done].tolist())
        ep_return[done] = 0.0
        obs = next_obs
        step += 1
        if step >= cfg.init_steps:
            logs = agent.update(replay.sample(cfg.batch_per_task, rng),
                                learn_actor=step > cfg.init_steps + cfg.actor_delay)
        bar.update(1)
        progress_file.update(step, best=best)
        if step % 100 == 0 and logs:
            bar.set_postfix(critic=f"{logs['critic_loss']:.3g}", alpha=f"{logs['alpha']:.3g}",
                            best=f"{best:.2f}")
        if step % cfg.eval_every == 0 or step == cfg.total_steps:
            run_eval()
        if step % cfg.checkpoint_every == 0 or step == cfg.total_steps:
            save_checkpoint({"agent": agent.state_dict(), "replay": replay, "curve": curve,
                             "step": step, "best": best, "rng": rng,
                             "minutes": minutes()}, ckpt)
    bar.close()
    progress_file.update(step, force=True, best=best)
    total = minutes()
    summary = {"best_mean_success": best, "steps_per_task": step,
               "minutes": None if math.isnan(total) else round(total, 2),  # None: unknown
               "final": curve.results[-1].per_task if curve.results else {}}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _cpu_copy(module: torch.nn.Module) -> torch.nn.Module:
    return copy.deepcopy(module).float().cpu()

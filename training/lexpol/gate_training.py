"""Learning a language gate over frozen experts (the paper's frozen-experts setting).

Two ways to choose which expert runs an episode (``exploration``):

``reinforce``: REINFORCE over the gate's softmax, with the choice of expert as the action. At the
start of every episode the sub-env draws one training text of its task (paraphrase
augmentation), the gate gives ``pi(expert | text)``, one expert is sampled and runs the whole
episode; the return is the episode's success, discounted by how long it took
(``success * (1 - speed_bonus * steps / episode_steps)``): several experts often solve one task
on some goals, and the faster solver is usually the reliable one on all goals. The gate follows
``(success - baseline_task) * grad log pi(expert | text)`` plus an entropy bonus, with a running
per-task baseline. Served, the gate's weights blend the experts (they end near one-hot).

``ucb``: a bandit per task. Each task's sub-env picks the expert with the highest upper
confidence bound ``mean_return + ucb_c * sqrt(ln n_task / n_task_expert)`` (every expert once
first, in random order); the gate is fit by cross-entropy, on every training text of each task,
to that task's best expert so far (highest mean return, ties to the most tried). REINFORCE
settles early on a few experts that solve many tasks and rarely tries the one that solves a
task none of them does (MT50: 0.78 of the own-controller ceiling after 300 episodes per task);
UCB tries each expert on each task, at a cost of ``k`` episodes per task up front. The gate
does not choose experts in training here, so it is fit only for each evaluation, afresh from its
initial weights to convergence on the current targets (on MT50, a gate fit a few steps per
batch as the targets moved sent 0.92 of the held-out phrasings to an expert that had solved
their task; the same final targets fit afresh, 0.98). The per-task return statistics are
written as ``bandit.csv`` (an estimate of the expert-by-task matrix).

How the gate is fit to those targets (``fit``): ``adam`` trains the gating MLP by cross-entropy
for a fixed number of steps; ``l2`` makes the gate linear, fits it as a penalised logistic
regression (the resolver's classifier, with experts for classes) and multiplies its logits by
``sharpen``. Held-out phrasings are off the training texts, and there an unpenalised MLP's
weights are often a blend of two controllers or a confident wrong pick; the penalty gives the
smoother boundaries the resolver's classifier has, and the sharpening puts the weight back on
one controller (a blend of two scripted controllers is rarely either's behaviour). On MT50's four
held-out sets, with the same bandit targets, the share of lines with >= 0.95 of the weight on
experts that solve their task was 0.937-0.960 for the MLP (mean of three initialisations) and
0.977-0.990 for the linear fit (deterministic: convex, from zeros).

What the linear gate classifies into (``gate_classes``): with ``experts`` each task's texts are
labelled with its best expert, so the tasks one controller serves share a class (on MT50
coffee-pull's controller serves six) and one linear boundary has to enclose all their texts at
once. With ``tasks`` the gate is a task classifier (the context node's resolver, on the same
features) and each task routes to its best expert: an expert's weight is the summed probability
of its tasks (:class:`~lexpol.models.GatingNetwork`'s ``classes``). On MT50's held-out set J
(the test of this and of catalogue 1.4) the gate got 0.957 with both against 0.945 before, and
0.953 with task classes alone; ``docs/results/mt50-scripted-gate.md`` has the figures.

Why not SAC for this: scripted experts have no action likelihood, so a SAC gate has to invent
one (a global log-std around the blended action) and its gradient into the gate then goes
through a critic that must first learn ten tasks; probes of that (and of a discrete-SAC gate)
did not route within 7k updates, while per-episode REINFORCE on success routed in minutes.
For trained network experts SAC with a frozen expert stack works unchanged (see
:mod:`lexpol.sac`); this trainer accepts both kinds.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from lexpol.bundle import GatedPolicy, load_bundle, save_bundle
from lexpol.catalogue import load_catalogue
from lexpol.encoder import DEFAULT_ENCODER, TextEncoder
from lexpol.envs import EPISODE_STEPS, make_vector_env, step_success
from lexpol.evaluation import LearningCurve, evaluate, plot_curves
from lexpol.experts import FrozenExperts, ScriptedExperts
from lexpol.models import GatingNetwork
from lexpol.run_folder import save_checkpoint, start_run

__all__ = ["ExpertBandit", "GateTrainConfig", "refit_gate", "train_gate"]


@dataclass
class GateTrainConfig:
    """Options of ``lexpol train`` with ``algorithm: gate`` (frozen experts, gate learned)."""

    algorithm: str = "gate"
    """Which trainer reads this config: ``gate`` (this one) or ``sac``."""
    benchmark: str = "MT10"
    """Tasks to train on: ``MT10``, ``MT50`` or one task name."""
    experts: str = "scripted"
    """``scripted`` (MetaWorld's controllers) or the path of a bundle whose experts are reused."""
    expert_tasks: tuple[str, ...] | None = None
    """Tasks whose scripted controllers become experts (default: the benchmark's tasks)."""
    encoder: str = DEFAULT_ENCODER
    """Text encoder id or local Hugging Face model folder."""
    paraphrases: bool = True
    """Train on the canonical description and its paraphrases (``False``: canonical only)."""
    gate_hidden: tuple[int, ...] = (50, 50)
    """Hidden layer sizes of the gating MLP."""
    head: tuple[int, ...] | None = None
    """Hidden sizes of the trainable context head before the gate (``None``: no head)."""
    episodes_per_task: int = 300
    """Training budget: episodes per task."""
    lr: float = 1e-3
    """Adam learning rate of the gate."""
    exploration: str = "reinforce"
    """How the expert of an episode is chosen: ``reinforce`` (sampled from the gate) or ``ucb``
    (a per-task bandit; the gate is fit to each task's best expert). See the module doc."""
    ucb_c: float = 0.3
    """``ucb``: weight of the exploration term (returns lie in [0, 1])."""
    fit: str = "adam"
    """``ucb``: how the gate is fit to the targets before each evaluation: ``adam`` (``fit_steps``
    full-batch cross-entropy steps from its initial weights) or ``l2`` (a linear gate,
    ``gate_hidden: []``: penalised logistic regression to convergence, logits times ``sharpen``;
    see the module doc)."""
    fit_steps: int = 2000
    """``ucb`` with ``fit: adam``: full-batch cross-entropy steps of the gate."""
    fit_l2: float = 1e-3
    """``fit: l2``: weight of the squared-weight penalty."""
    sharpen: float = 30.0
    """``fit: l2``: factor on the fitted logits (an inverse softmax temperature)."""
    pair_text_weight: float = 0.0
    """``gate_classes: tasks``: weight of each near-opposite pair text
    (:meth:`~lexpol.catalogue.TaskCatalogue.pair_texts`) in the task classifier's fit, against 1
    for a training text, as the context node's resolver fits them (0: left out)."""
    gate_classes: str = "experts"
    """``fit: l2``: what the linear gate classifies texts into: ``experts`` (each task's texts
    labelled with its best expert) or ``tasks`` (a task classifier; each task routes to its best
    expert, see the module doc)."""
    entropy_coef: float = 0.02
    """``reinforce``: weight of the gate-entropy bonus."""
    speed_bonus: float = 0.5
    """Share of the return lost by a success at the last step (0: plain success)."""
    baseline_momentum: float = 0.9
    """``reinforce``: EMA momentum of the per-task success baseline."""
    batch_episodes: int = 10
    """Finished episodes per gradient step."""
    episode_steps: int = EPISODE_STEPS
    """Episode length."""
    eval_every: int = 50
    """Evaluate every this many episodes per task."""
    eval_episodes: int = 5
    """Episodes per task in each evaluation (the protocol's 5)."""
    seed: int = 0
    """Seed of torch, the training env and (offset by 1000) the evaluation env."""
    deterministic: bool = False
    """Use only torch's deterministic algorithms (and one thread), so that a run can be replayed
    exactly on the same machine; other machines may still differ (their kernels)."""
    time_limit_min: float = 30.0
    """Stop training after this many minutes, whatever the budget says."""
    out_dir: str = "runs/gate"
    """Where the curve, checkpoint and bundle are written."""


def _frozen_experts(cfg: GateTrainConfig, tasks: tuple[str, ...]) -> FrozenExperts:
    if cfg.experts == "scripted":
        return ScriptedExperts(cfg.expert_tasks or tasks)
    return load_bundle(cfg.experts).experts


def train_gate(cfg: GateTrainConfig, progress: bool = True) -> dict:
    """Train the gate; write ``curve.csv``, ``curve.png``, ``checkpoint.pt`` and ``bundle/``.

    Resumes from ``out_dir/checkpoint.pt`` when one is there. Returns a summary dict.
    """
    _check_config(cfg)
    out, rng = start_run(cfg.out_dir, cfg.seed, cfg.deterministic)
    tasks = load_catalogue().benchmark(cfg.benchmark)
    experts = _frozen_experts(cfg, tasks)

    encoder, texts, embeddings = _training_texts(cfg, tasks)
    pairs = _pair_texts(cfg, encoder, tasks)
    canonical = torch.stack([e[0] for e in embeddings])
    gate = _new_gate(cfg, encoder, embeddings, experts.k)
    initial_gate = {k: v.clone() for k, v in gate.state_dict().items()}
    opt = torch.optim.Adam(gate.parameters(), lr=cfg.lr)
    bandit = ExpertBandit(len(tasks), experts.k, cfg.ucb_c)
    baseline = np.zeros(len(tasks))
    episodes_done = np.zeros(len(tasks), dtype=int)
    curve = LearningCurve()
    best = -1.0
    ckpt = out / "checkpoint.pt"
    if ckpt.is_file():
        state = torch.load(ckpt, weights_only=False)
        gate.load_state_dict(state["gate"])
        opt.load_state_dict(state["opt"])
        baseline, episodes_done = state["baseline"], state["episodes_done"]
        curve, best = state["curve"], state["best"]
        rng = state["rng"]
        if "bandit" in state:
            bandit.count, bandit.total = state["bandit"]

    def policy() -> GatedPolicy:
        return GatedPolicy(experts, gate, encoder.encoder_id, tasks,
                           {"config": asdict(cfg), "trainer": "gate-reinforce"})

    eval_envs = make_vector_env(cfg.benchmark, seed=cfg.seed + 1000,
                                episode_steps=cfg.episode_steps, terminate_on_success=True)

    def run_eval() -> None:
        nonlocal best
        if cfg.exploration == "ucb":
            gate.load_state_dict(initial_gate)
            _fit_to_best(gate, embeddings, bandit, cfg, pairs, encoder.blocks)
        served = policy()
        result = evaluate(lambda o: served.act(o, canonical).action, eval_envs,
                          cfg.eval_episodes)
        curve.add(int(episodes_done.min()), result)
        # The protocol reports the best evaluation; keep that gate, and of tied ones the latest,
        # which was fit to more episodes.
        if result.mean >= best:
            best = result.mean
            save_bundle(served, out / "bundle")
        curve.write_csv(out / "curve.csv")
        plot_curves({"gate": [curve]}, out / "curve.png", xlabel="episodes per task")
        if cfg.exploration == "ucb":
            bandit.write_csv(out / "bandit.csv", tasks)
        save_checkpoint({"gate": gate.state_dict(), "opt": opt.state_dict(),
                         "baseline": baseline, "episodes_done": episodes_done,
                         "curve": curve, "best": best, "rng": rng,
                         "bandit": (bandit.count, bandit.total)}, ckpt)

    envs = make_vector_env(cfg.benchmark, seed=cfg.seed + int(episodes_done.sum()),
                           episode_steps=cfg.episode_steps, terminate_on_success=True)
    n = len(tasks)
    text_idx = np.zeros(n, dtype=int)
    chosen = np.zeros(n, dtype=int)

    @torch.no_grad()
    def start_episodes(envs_idx: np.ndarray) -> None:
        for i in envs_idx:
            text_idx[i] = rng.integers(len(texts[i]))
        if cfg.exploration == "ucb":
            for i in envs_idx:
                chosen[i] = bandit.choose(i, rng)
            return
        ctx = torch.stack([embeddings[i][text_idx[i]] for i in envs_idx])
        probs = gate(ctx).numpy().astype(np.float64)
        for j, i in enumerate(envs_idx):
            chosen[i] = rng.choice(experts.k, p=probs[j] / probs[j].sum())

    obs, _ = envs.reset()
    start_episodes(np.arange(n))
    success = np.zeros(n, dtype=bool)
    steps = np.zeros(n, dtype=int)
    batch: list[tuple[int, int, int, float]] = []  # (task, text, expert, return)
    t0 = time.monotonic()
    total = cfg.episodes_per_task
    bar = tqdm(total=total, initial=int(episodes_done.min()), desc="gate", unit="ep/task",
               disable=not progress)
    if not curve.results:
        run_eval()
    next_eval = (int(episodes_done.min()) // cfg.eval_every + 1) * cfg.eval_every
    while episodes_done.min() < total and (time.monotonic() - t0) / 60 < cfg.time_limit_min:
        obs, _, term, trunc, infos = envs.step(experts.actions(obs, which=chosen))
        done = term | trunc
        steps += 1
        success |= step_success(infos, done)
        ended = np.flatnonzero(done)
        if len(ended) == 0:
            continue
        for i in ended:
            ret = float(success[i]) * (1.0 - cfg.speed_bonus * steps[i] / cfg.episode_steps)
            batch.append((i, text_idx[i], chosen[i], ret))
            bandit.add(i, chosen[i], ret)
            episodes_done[i] += 1
        success[ended] = False
        steps[ended] = 0
        start_episodes(ended)
        if len(batch) >= cfg.batch_episodes:
            if cfg.exploration == "reinforce":
                _reinforce_step(gate, opt, embeddings, batch, baseline, cfg)
            batch.clear()
        bar.set_postfix(best=f"{best:.2f}", last=f"{curve.results[-1].mean:.2f}", refresh=False)
        bar.update(int(episodes_done.min()) - bar.n)
        if episodes_done.min() >= next_eval:
            run_eval()
            next_eval += cfg.eval_every
    bar.close()
    if curve.steps[-1] != int(episodes_done.min()):
        run_eval()
    summary = {"best_mean_success": best, "final_mean_success": curve.results[-1].mean,
               "episodes_per_task": int(episodes_done.min()),
               "minutes": round((time.monotonic() - t0) / 60, 2),
               "per_task_at_best": next(r for r in reversed(curve.results)
                                        if r.mean == best).per_task}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    envs.close()
    eval_envs.close()
    return summary


def _check_config(cfg: GateTrainConfig) -> None:
    if cfg.exploration not in ("reinforce", "ucb"):
        raise ValueError(f"exploration must be 'reinforce' or 'ucb', not {cfg.exploration!r}")
    if cfg.fit not in ("adam", "l2"):
        raise ValueError(f"fit must be 'adam' or 'l2', not {cfg.fit!r}")
    if cfg.fit == "l2" and (cfg.exploration != "ucb" or cfg.gate_hidden or cfg.head):
        raise ValueError("fit: l2 fits a linear gate to the bandit's targets: it needs "
                         "exploration: ucb, gate_hidden: [] and no head (got exploration "
                         f"{cfg.exploration!r}, gate_hidden {list(cfg.gate_hidden)}, "
                         f"head {cfg.head})")
    if cfg.gate_classes not in ("experts", "tasks"):
        raise ValueError(f"gate_classes must be 'experts' or 'tasks', not {cfg.gate_classes!r}")
    if cfg.gate_classes == "tasks" and cfg.fit != "l2":
        raise ValueError(f"gate_classes: tasks needs fit: l2, not fit: {cfg.fit!r}")


def _training_texts(cfg: GateTrainConfig, tasks: tuple[str, ...]
                    ) -> tuple[TextEncoder, list[tuple[str, ...]], list[torch.Tensor]]:
    """The encoder, each task's training texts (canonical first) and their embeddings."""
    catalogue = load_catalogue()
    encoder = TextEncoder(cfg.encoder)
    texts = [catalogue.task(t).training_texts if cfg.paraphrases
             else (catalogue.task(t).description,) for t in tasks]
    return encoder, texts, [torch.as_tensor(encoder.encode(list(ts))) for ts in texts]


def _pair_texts(cfg: GateTrainConfig, encoder: TextEncoder, tasks: tuple[str, ...]
                ) -> tuple[torch.Tensor, torch.Tensor] | None:
    """The embeddings and task indices of the near-opposite pair texts of ``tasks``, or None
    where ``cfg`` leaves them out."""
    pairs = load_catalogue().pair_texts(tasks) if cfg.pair_text_weight else []
    if not pairs:
        return None
    return (torch.as_tensor(encoder.encode([x for _, x in pairs])),
            torch.as_tensor([tasks.index(t) for t, _ in pairs]))


def _new_gate(cfg: GateTrainConfig, encoder: TextEncoder, embeddings: list[torch.Tensor],
              k: int) -> GatingNetwork:
    # A task-classes gate routes task i to expert i mod k until the bandit knows better.
    classes = [i % k for i in range(len(embeddings))] if cfg.gate_classes == "tasks" else None
    gate = GatingNetwork(encoder.dim, k, cfg.gate_hidden, 0, cfg.head, classes)
    gate.fit_normalizer(torch.cat(embeddings))
    return gate


def refit_gate(cfg: GateTrainConfig, statistics: str | Path) -> GatedPolicy:
    """The policy a ``ucb`` run's last evaluation would serve with ``cfg``'s gate and fit: a
    fresh gate fit to the best experts of the bandit statistics in ``statistics`` (another run's
    ``checkpoint.pt``, or the ``bandit.csv`` it wrote, trained with the same tasks, experts and
    texts). The bandit chooses its experts without the gate, so a run trained with ``cfg`` from
    the start reaches the same statistics and its final gate is this one."""
    _check_config(cfg)
    if cfg.exploration != "ucb":
        raise ValueError("refit_gate needs exploration: ucb (the gate is fit to the bandit's "
                         f"targets), not {cfg.exploration!r}")
    tasks = load_catalogue().benchmark(cfg.benchmark)
    experts = _frozen_experts(cfg, tasks)
    if Path(statistics).suffix == ".csv":
        bandit = ExpertBandit.read_csv(statistics, tasks, experts.k, cfg.ucb_c)
        episodes = int(bandit.count.sum(1).min())
    else:
        state = torch.load(statistics, weights_only=False)
        if "bandit" not in state:
            raise ValueError(f"{statistics} holds no bandit statistics (not a ucb run)")
        bandit = ExpertBandit(len(tasks), experts.k, cfg.ucb_c)
        bandit.count, bandit.total = state["bandit"]
        if bandit.count.shape != (len(tasks), experts.k):
            raise ValueError(f"{statistics}: bandit statistics for {bandit.count.shape[0]} tasks "
                             f"x {bandit.count.shape[1]} experts, not {len(tasks)} x {experts.k}")
        episodes = int(state["episodes_done"].min())
    encoder, _, embeddings = _training_texts(cfg, tasks)
    gate = _new_gate(cfg, encoder, embeddings, experts.k)
    _fit_to_best(gate, embeddings, bandit, cfg, _pair_texts(cfg, encoder, tasks), encoder.blocks)
    return GatedPolicy(experts, gate, encoder.encoder_id, tasks,
                       {"config": asdict(cfg), "trainer": "gate-reinforce",
                        "refit_from": str(statistics), "episodes_per_task": episodes})


def _reinforce_step(gate: GatingNetwork, opt: torch.optim.Optimizer,
                    embeddings: list[torch.Tensor], batch: list[tuple[int, int, int, float]],
                    baseline: np.ndarray, cfg: GateTrainConfig) -> None:
    task = np.array([b[0] for b in batch])
    reward = np.array([b[3] for b in batch])
    ctx = torch.stack([embeddings[t][x] for t, x, _, _ in batch])
    expert = torch.as_tensor([b[2] for b in batch])
    advantage = torch.as_tensor(reward - baseline[task], dtype=torch.float32)
    logp = torch.log_softmax(gate.logits(ctx), dim=-1)
    entropy = -(logp.exp() * logp).sum(-1)
    chosen_logp = logp.gather(1, expert[:, None]).squeeze(1)
    loss = -(advantage * chosen_logp).mean() - cfg.entropy_coef * entropy.mean()
    opt.zero_grad()
    loss.backward()
    opt.step()
    for t, r in zip(task, reward, strict=True):
        baseline[t] = cfg.baseline_momentum * baseline[t] + (1 - cfg.baseline_momentum) * r


class ExpertBandit:
    """Per-task return statistics of every expert and the UCB choice (see the module doc).

    :param n_tasks: number of tasks (one bandit each).
    :param k: number of experts (the arms).
    :param c: weight of the exploration term.
    """

    def __init__(self, n_tasks: int, k: int, c: float) -> None:
        self.count = np.zeros((n_tasks, k))
        self.total = np.zeros((n_tasks, k))
        self.c = c

    def choose(self, task: int, rng: np.random.Generator) -> int:
        """The expert to run next on ``task``: an untried one at random, else the UCB maximiser
        (ties at random: on a task no expert has solved yet, all scores tie)."""
        n = self.count[task]
        untried = np.flatnonzero(n == 0)
        if len(untried):
            return int(rng.choice(untried))
        score = self.total[task] / n + self.c * np.sqrt(np.log(n.sum()) / n)
        return int(rng.choice(np.flatnonzero(score == score.max())))

    def add(self, task: int, expert: int, ret: float) -> None:
        self.count[task, expert] += 1
        self.total[task, expert] += ret

    def mean(self) -> np.ndarray:
        """Mean return ``[task, expert]`` (NaN where never tried)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.count > 0, self.total / np.maximum(self.count, 1), np.nan)

    def best(self) -> np.ndarray:
        """Each task's best expert so far: highest mean return, ties to the most tried; -1 for a
        task with no finished episode."""
        mean = np.nan_to_num(self.mean(), nan=-1.0)
        out = np.full(len(mean), -1)
        for t, row in enumerate(mean):
            if self.count[t].sum():
                tied = np.flatnonzero(row == row.max())
                out[t] = tied[np.argmax(self.count[t, tied])]
        return out

    @classmethod
    def read_csv(cls, path: str | Path, tasks: tuple[str, ...], k: int, c: float
                 ) -> ExpertBandit:
        """The statistics :meth:`write_csv` wrote (means to 4 decimals, counts exact) for
        ``tasks`` and ``k`` experts; a row naming another task or expert is an error."""
        bandit = cls(len(tasks), k, c)
        index = {t: i for i, t in enumerate(tasks)}
        lines = Path(path).read_text().split()
        if not lines or lines[0] != "task,expert,episodes,mean_return":
            raise ValueError(f"{path}: not a bandit.csv (header task,expert,episodes,mean_return)")
        for n, line in enumerate(lines[1:], 2):
            task, expert, episodes, mean = line.split(",")
            if task not in index or not 0 <= int(expert) < k:
                raise ValueError(f"{path} line {n}: task {task!r} expert {expert} is not one of "
                                 f"these {len(tasks)} tasks x {k} experts")
            bandit.count[index[task], int(expert)] = int(episodes)
            bandit.total[index[task], int(expert)] = int(episodes) * float(mean)
        return bandit

    def write_csv(self, path: Path, tasks: tuple[str, ...]) -> None:
        """``task, expert, episodes, mean_return`` for every tried pair."""
        mean = self.mean()
        lines = ["task,expert,episodes,mean_return"]
        for t, e in zip(*np.nonzero(self.count), strict=True):
            lines.append(f"{tasks[t]},{e},{int(self.count[t, e])},{mean[t, e]:.4f}")
        path.write_text("\n".join(lines) + "\n")


def _fit_to_best(gate: GatingNetwork, embeddings: list[torch.Tensor], bandit: ExpertBandit,
                 cfg: GateTrainConfig,
                 pairs: tuple[torch.Tensor, torch.Tensor] | None = None,
                 blocks: tuple[tuple[int, float], ...] | None = None) -> None:
    """Fit the gate towards each task's best expert, on all its texts: ``cfg.fit_steps``
    full-batch cross-entropy steps (fresh Adam), or with ``fit: l2`` the penalised linear fit
    (on the encoder's ``blocks``)."""
    best = bandit.best()
    known = np.flatnonzero(best >= 0)
    if not len(known):  # before the first finished episode: the initial gate
        return
    if cfg.gate_classes == "tasks":
        ctx = torch.cat(embeddings)
        target = torch.cat([torch.full((len(e),), t) for t, e in enumerate(embeddings)])
        weights = None
        if pairs is not None:  # None where pair_text_weight is 0
            pair_ctx, pair_target = pairs
            weights = torch.cat([torch.ones(len(ctx)),
                                 torch.full((len(pair_ctx),), cfg.pair_text_weight)])
            ctx, target = torch.cat([ctx, pair_ctx]), torch.cat([target, pair_target])
        gate.fit_linear(ctx, target, cfg.fit_l2, cfg.sharpen, weights, blocks)
        gate.route_classes(np.where(best >= 0, best, gate.class_expert.numpy()))
        return
    ctx = torch.cat([embeddings[t] for t in known])
    target = torch.cat([torch.full((len(embeddings[t]),), int(best[t])) for t in known])
    if cfg.fit == "l2":
        gate.fit_linear(ctx, target, cfg.fit_l2, cfg.sharpen, blocks=blocks)
        return
    opt = torch.optim.Adam(gate.parameters(), lr=cfg.lr)
    for _ in range(cfg.fit_steps):
        loss = torch.nn.functional.cross_entropy(gate.logits(ctx), target)
        opt.zero_grad()
        loss.backward()
        opt.step()

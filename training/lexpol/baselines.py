"""Baseline actors for :class:`lexpol.sac.SAC`: the paper's comparison methods.

Every actor answers ``sample(obs, ctx) -> (action, log_prob, weights)``,
``deterministic(obs, ctx)`` and ``normalize_context(ctx)`` (what the critics see), like
:class:`lexpol.models.LexpolActor`.

* ``MTSACActor``: one tanh-Gaussian policy over the state concatenated with the task context (the
  paper's multi-task SAC uses a one-hot task id as context).
* ``CAREActor`` (Sodhani et al. 2021): ``k`` state encoders mixed by attention weights computed
  from the context embedding; the mixed encoding, concatenated with the context encoding, feeds
  one policy.
* ``LexpolCareActor`` (the paper's LEXPOL+CARE): CARE's mixture of state encoders, each mixture
  with its own gate: the mixed state feeds LEXPOL's gated experts.
* ``FiLMActor`` (SAC + FiLM, Perez et al. 2018): the language context scales and shifts every
  hidden layer of one policy.
* ``SoftModularizationActor`` (Yang et al. 2020): a routing network fed by the state and task
  embeddings softly wires layers of shared modules, per sample.
* ``AMESACActor`` (AMESAC-style, Cheng et al. 2023): experts on a shared state backbone emit keys
  and values; a query from a task embedding learned from the one-hot id attends over them.

The one-hot methods (multi-task SAC, Soft Modularization, AMESAC) see no language; the others see
the frozen sentence embedding of the task description.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from lexpol.models import (
    ContextHead,
    ContextNormalizer,
    GatingNetwork,
    GaussianExperts,
    LexpolActor,
    StackedMLP,
    blend,
    bounded_log_std,
    mlp,
    sample_squashed,
)

__all__ = [
    "AMESACActor",
    "CAREActor",
    "FiLMActor",
    "LexpolCareActor",
    "MTSACActor",
    "SoftModularizationActor",
]


class _GaussianHead(nn.Module):
    """Shared tanh-Gaussian sampling for actors that produce one (mean, log_std)."""

    act_dim: int

    def _mean_log_std(self, obs: torch.Tensor, ctx: torch.Tensor):
        raise NotImplementedError

    def distribution(self, obs: torch.Tensor, ctx: torch.Tensor):
        mean, raw, weights = self._mean_log_std(obs, ctx)
        return mean, bounded_log_std(raw), weights

    def sample(self, obs: torch.Tensor, ctx: torch.Tensor):
        mean, log_std, weights = self.distribution(obs, ctx)
        return (*sample_squashed(mean, log_std), weights)

    def deterministic(self, obs: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.distribution(obs, ctx)[0])


class MTSACActor(_GaussianHead):
    """Multi-task SAC: a 3x400 policy over ``[state, context]``.

    :param obs_dim: observation size.
    :param ctx_dim: context size (the number of tasks for a one-hot id).
    :param act_dim: action size.
    :param hidden: hidden sizes of the policy.
    """

    def __init__(self, obs_dim: int, ctx_dim: int, act_dim: int,
                 hidden: Sequence[int] = (400, 400, 400)) -> None:
        super().__init__()
        self.act_dim = act_dim
        self.policy = mlp(obs_dim + ctx_dim, hidden, 2 * act_dim)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        return ctx

    def _mean_log_std(self, obs, ctx):
        mean, raw = self.policy(torch.cat([obs, ctx.detach()], -1)).chunk(2, -1)
        return mean, raw, None


class CAREActor(_GaussianHead, ContextNormalizer):
    """CARE: a language-gated mixture of state encoders feeding one policy.

    :param obs_dim: observation size.
    :param ctx_dim: size of the frozen context embedding.
    :param act_dim: action size.
    :param num_encoders: k (the paper: 6 for MT10, 10 for MT50).
    :param encoder_hidden: hidden sizes of each state encoder.
    :param feature_dim: output size of each state encoder.
    :param context_hidden: the context encoder (paper: two layers of 50).
    :param hidden: hidden sizes of the policy.
    """

    def __init__(self, obs_dim: int, ctx_dim: int, act_dim: int, num_encoders: int = 6,
                 encoder_hidden: Sequence[int] = (50,), feature_dim: int = 50,
                 context_hidden: Sequence[int] = (50, 50),
                 hidden: Sequence[int] = (400, 400, 400)) -> None:
        super().__init__()
        self.act_dim = act_dim
        self._init_normalizer(ctx_dim)
        self.encoders = StackedMLP(num_encoders, obs_dim, encoder_hidden, feature_dim)
        self.context = ContextHead(ctx_dim, context_hidden)
        self.attention = nn.Linear(self.context.out_dim, num_encoders)
        self.policy = mlp(feature_dim + self.context.out_dim, hidden, 2 * act_dim)

    def _mean_log_std(self, obs, ctx):
        z = self.context(self.normalize_context(ctx))
        weights = torch.softmax(self.attention(z), -1)
        state = blend(weights, self.encoders(obs))
        mean, raw = self.policy(torch.cat([state, z], -1)).chunk(2, -1)
        return mean, raw, weights


class LexpolCareActor(nn.Module):
    """LEXPOL + CARE: language-gated state encoders, then language-gated expert policies.

    :param obs_dim: observation size.
    :param ctx_dim: size of the frozen context embedding.
    :param act_dim: action size.
    :param num_encoders: number of state encoders.
    :param num_experts: number of expert policies.
    :param feature_dim: output size of each state encoder.
    :param hidden: hidden sizes of each expert.
    """

    def __init__(self, obs_dim: int, ctx_dim: int, act_dim: int, num_encoders: int = 6,
                 num_experts: int = 4, feature_dim: int = 50,
                 hidden: Sequence[int] = (400, 400, 400)) -> None:
        super().__init__()
        self.encoders = StackedMLP(num_encoders, obs_dim, (50,), feature_dim)
        self.encoder_gate = GatingNetwork(ctx_dim, num_encoders)
        self.lexpol = LexpolActor(GaussianExperts(num_experts, feature_dim, act_dim, hidden),
                                  GatingNetwork(ctx_dim, num_experts))
        self.gate = self.lexpol.gate  # the experts' gate (its normaliser serves the critics)

    def fit_normalizer(self, embeddings: torch.Tensor) -> None:
        self.encoder_gate.fit_normalizer(embeddings)
        self.gate.fit_normalizer(embeddings)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        return self.lexpol.normalize_context(ctx)

    def _state(self, obs: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
        return blend(self.encoder_gate(ctx), self.encoders(obs))

    def sample(self, obs: torch.Tensor, ctx: torch.Tensor):
        return self.lexpol.sample(self._state(obs, ctx), ctx)

    def deterministic(self, obs: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
        return self.lexpol.deterministic(self._state(obs, ctx), ctx)


class FiLMActor(_GaussianHead, ContextNormalizer):
    """SAC + FiLM: ``h <- relu((1 + gamma(c)) * W h + beta(c))`` at every hidden layer.

    :param obs_dim: observation size.
    :param ctx_dim: size of the frozen context embedding.
    :param act_dim: action size.
    :param hidden: hidden sizes of the policy.
    :param context_hidden: the context encoder producing ``c`` (two layers of 50, as CARE's).
    """

    def __init__(self, obs_dim: int, ctx_dim: int, act_dim: int,
                 hidden: Sequence[int] = (400, 400, 400),
                 context_hidden: Sequence[int] = (50, 50)) -> None:
        super().__init__()
        self.act_dim = act_dim
        self._init_normalizer(ctx_dim)
        self.context = ContextHead(ctx_dim, context_hidden)
        dims = [obs_dim, *hidden]
        self.layers = nn.ModuleList(nn.Linear(a, b) for a, b in zip(dims[:-1], dims[1:],
                                                                   strict=True))
        self.film = nn.Linear(self.context.out_dim, 2 * sum(hidden))
        with torch.no_grad():  # start as the unconditioned policy: gamma = beta = 0
            self.film.weight.mul_(0.01)
            self.film.bias.zero_()
        self.out = nn.Linear(dims[-1], 2 * act_dim)
        self._splits = [w for width in hidden for w in (width, width)]

    def _mean_log_std(self, obs, ctx):
        film = self.film(self.context(self.normalize_context(ctx))).split(self._splits, -1)
        h = obs
        for i, layer in enumerate(self.layers):
            gamma, beta = film[2 * i], film[2 * i + 1]
            h = torch.relu((1.0 + gamma) * layer(h) + beta)
        mean, raw = self.out(h).chunk(2, -1)
        return mean, raw, None


class SoftModularizationActor(_GaussianHead):
    """Soft Modularization: ``num_layers`` layers of ``num_modules`` shared modules, wired per
    sample by routing probabilities computed from ``f(state) * g(task)``.

    Routing as in Yang et al. (2020): ``p^1 = W_d^1 relu(f*g)``,
    ``p^{l+1} = W_d^{l+1} (relu(W_u^l p^l) * f*g)``, each a softmax over the source modules; the
    last routing mixes the last layer's modules into the output head.

    :param obs_dim: observation size.
    :param ctx_dim: task context size (a one-hot id in the paper's comparison).
    :param act_dim: action size.
    :param num_layers: layers of modules.
    :param num_modules: modules per layer.
    :param module_dim: width of each module.
    :param embed_dim: width of the state and task embeddings.
    """

    def __init__(self, obs_dim: int, ctx_dim: int, act_dim: int, num_layers: int = 2,
                 num_modules: int = 2, module_dim: int = 400, embed_dim: int = 400) -> None:
        super().__init__()
        self.act_dim, self.n = act_dim, num_modules
        self.state_embed = mlp(obs_dim, (embed_dim,), embed_dim)
        self.task_embed = nn.Linear(ctx_dim, embed_dim, bias=False)
        dims = [embed_dim] + [module_dim] * num_layers
        self.modules_per_layer = nn.ModuleList(
            StackedMLP(num_modules, a, (), b) for a, b in zip(dims[:-1], dims[1:], strict=True))
        # num_layers - 1 routings between layers (n x n each) and one into the output (n)
        outs = [num_modules * num_modules] * (num_layers - 1) + [num_modules]
        self.route_down = nn.ModuleList(nn.Linear(embed_dim, o) for o in outs)
        self.route_up = nn.ModuleList(nn.Linear(o, embed_dim) for o in outs[:-1])
        self.head = nn.Linear(module_dim, 2 * act_dim)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        return ctx

    def routing(self, obs: torch.Tensor, ctx: torch.Tensor) -> list[torch.Tensor]:
        """Routing probabilities: ``(B, n, n)`` between layers, then ``(B, n)`` into the head."""
        h = torch.relu(self.state_embed(obs)) * self.task_embed(ctx.detach())
        probs, logits = [], self.route_down[0](torch.relu(h))
        for i in range(len(self.route_down)):
            if i > 0:
                logits = self.route_down[i](torch.relu(self.route_up[i - 1](
                    probs[-1].flatten(1))) * h)
            shape = (-1, self.n, self.n) if i < len(self.route_down) - 1 else (-1, self.n)
            probs.append(torch.softmax(logits.view(shape), -1))
        return probs

    def _mean_log_std(self, obs, ctx):
        probs = self.routing(obs, ctx)
        x = torch.relu(self.modules_per_layer[0](torch.relu(self.state_embed(obs))))  # (n, B, d)
        for layer, p in zip(self.modules_per_layer[1:], probs[:-1], strict=True):
            mixed = torch.einsum("bji,ibd->jbd", p, x)  # module j's input: its routed mixture
            x = torch.relu(layer(mixed))
        mean, raw = self.head(blend(probs[-1], x)).chunk(2, -1)
        return mean, raw, probs[-1]


class AMESACActor(_GaussianHead):
    """AMESAC-style attention over experts, without language.

    A shared backbone encodes the state; each of ``num_experts`` experts maps the backbone
    features to a key and a value; a query from a task embedding (learned from the one-hot id)
    attends over the keys; the attended value, with the task embedding, feeds the policy head.

    :param obs_dim: observation size.
    :param ctx_dim: task context size (one-hot id).
    :param act_dim: action size.
    :param num_experts: number of experts.
    :param backbone_dim: width of the shared backbone.
    :param key_dim: size of keys and queries.
    :param value_dim: size of each expert's value.
    :param task_dim: size of the learned task embedding.
    :param hidden: hidden sizes of the policy head.
    """

    def __init__(self, obs_dim: int, ctx_dim: int, act_dim: int, num_experts: int = 4,
                 backbone_dim: int = 400, key_dim: int = 64, value_dim: int = 400,
                 task_dim: int = 50, hidden: Sequence[int] = (400, 400)) -> None:
        super().__init__()
        self.act_dim, self.key_dim = act_dim, key_dim
        self.backbone = mlp(obs_dim, (backbone_dim,), backbone_dim)
        self.experts = StackedMLP(num_experts, backbone_dim, (backbone_dim,), key_dim + value_dim)
        self.task = nn.Linear(ctx_dim, task_dim, bias=False)
        self.query = nn.Linear(task_dim, key_dim)
        self.policy = mlp(value_dim + task_dim, hidden, 2 * act_dim)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        return ctx

    def _mean_log_std(self, obs, ctx):
        e = self.task(ctx.detach())
        kv = self.experts(torch.relu(self.backbone(obs)))  # (k, B, key + value)
        keys, values = kv[..., :self.key_dim], kv[..., self.key_dim:]
        scores = torch.einsum("bd,kbd->bk", self.query(e), keys) / self.key_dim ** 0.5
        weights = torch.softmax(scores, -1)
        mean, raw = self.policy(torch.cat([blend(weights, values), e], -1)).chunk(2, -1)
        return mean, raw, weights

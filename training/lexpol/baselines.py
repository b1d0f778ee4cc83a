"""Baseline actors for :class:`lexpol.sac.SAC`: multi-task SAC and CARE.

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
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from lexpol.encoder import ContextHead
from lexpol.models import (
    GatingNetwork,
    GaussianExperts,
    LexpolActor,
    StackedMLP,
    blend,
    bounded_log_std,
    sample_squashed,
)

__all__ = ["CAREActor", "LexpolCareActor", "MTSACActor"]


def _mlp(in_dim: int, hidden: Sequence[int], out_dim: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_dim, width), nn.ReLU()]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    return nn.Sequential(*layers)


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
        self.policy = _mlp(obs_dim + ctx_dim, hidden, 2 * act_dim)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        return ctx

    def _mean_log_std(self, obs, ctx):
        mean, raw = self.policy(torch.cat([obs, ctx.detach()], -1)).chunk(2, -1)
        return mean, raw, None


class CAREActor(_GaussianHead):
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
        self.register_buffer("ctx_mean", torch.zeros(ctx_dim))
        self.register_buffer("ctx_std", torch.ones(ctx_dim))
        self.encoders = StackedMLP(num_encoders, obs_dim, encoder_hidden, feature_dim)
        self.context = ContextHead(ctx_dim, context_hidden)
        self.attention = nn.Linear(self.context.out_dim, num_encoders)
        self.policy = _mlp(feature_dim + self.context.out_dim, hidden, 2 * act_dim)

    @torch.no_grad()
    def fit_normalizer(self, embeddings: torch.Tensor) -> None:
        """Fixed standardisation of the frozen embeddings, as the LEXPOL gate does."""
        self.ctx_mean.copy_(embeddings.mean(0))
        self.ctx_std.copy_(embeddings.std(0).clamp(min=1e-3) if len(embeddings) > 1 else 1.0)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        return (ctx.detach() - self.ctx_mean) / self.ctx_std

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

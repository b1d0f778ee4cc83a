"""LEXPOL networks: stacked experts, the language gate, the blended actor and twin critics.

What is blended (Algorithm 1 leaves it open). Each network expert ``i`` outputs a pre-squash
Gaussian ``N(mu_i(s), sigma_i(s))``; the gate's softmax weights ``w(c)`` blend the means and the
log-stds: ``mu = sum_i w_i mu_i`` and ``log sigma = sum_i w_i log sigma_i``. The action is
``tanh(mu + sigma * eps)``. The blend is one diagonal Gaussian, so SAC's log-probability (with
the exact tanh change of variables) stays exact, and a one-hot gate reproduces its expert's
distribution exactly. Scripted experts have no distribution: their actions are blended directly
(``a = sum_i w_i a_i``), see :mod:`lexpol.experts`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from torch import nn
from torch.nn import functional as F

__all__ = [
    "LOG_STD_MAX",
    "LOG_STD_MIN",
    "ContextHead",
    "ContextNormalizer",
    "ExpertMeans",
    "GatingNetwork",
    "GaussianExperts",
    "LexpolActor",
    "StackedMLP",
    "TwinCritic",
    "blend",
    "bounded_log_std",
    "fit_softmax_regression",
    "mlp",
    "sample_squashed",
    "squashed_gaussian_log_prob",
]

LOG_STD_MIN = -20.0
LOG_STD_MAX = 2.0


def mlp(in_dim: int, hidden: Sequence[int], out_dim: int) -> nn.Sequential:
    """``Linear`` layers with ReLU between them (none after the last): the one MLP builder."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_dim, width), nn.ReLU()]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    return nn.Sequential(*layers)


def fit_softmax_regression(x: torch.Tensor, y: torch.Tensor, n_classes: int, l2: float,
                           sample_weights: torch.Tensor | None = None,
                           blocks: Sequence[tuple[int, float]] | None = None
                           ) -> tuple[torch.Tensor, torch.Tensor]:
    """Multinomial logistic regression: weights ``(dim, n_classes)`` and biases ``(n_classes,)``
    minimising the mean cross-entropy of ``x @ w + b`` on labels ``y`` (weighted by
    ``sample_weights`` where given: a row of weight 2 counts as two copies of it) plus ``l2``
    times the summed squared weights (biases free), from zeros by L-BFGS; convex, so one answer
    per data. ``blocks`` (``(size, weight)`` of consecutive column blocks, a joint encoder's
    :attr:`~lexpol.encoder.TextEncoder.blocks`): each block is fit on its own and the result is
    their weighted sum, ``x @ w + b = sum_i weight_i * (x_i @ w_i + b_i)``."""
    if blocks is not None and len(blocks) > 1:
        if sum(size for size, _ in blocks) != x.shape[1]:
            raise ValueError(f"blocks {list(blocks)} do not add up to the {x.shape[1]} columns")
        ws, b, start = [], torch.zeros(n_classes), 0
        for size, weight in blocks:
            w_i, b_i = fit_softmax_regression(x[:, start:start + size], y, n_classes, l2,
                                              sample_weights)
            ws.append(weight * w_i)
            b, start = b + weight * b_i, start + size
        return torch.cat(ws), b
    w = torch.zeros(x.shape[1], n_classes, requires_grad=True)
    b = torch.zeros(n_classes, requires_grad=True)
    opt = torch.optim.LBFGS([w, b], max_iter=300, line_search_fn="strong_wolfe")

    def closure() -> torch.Tensor:
        opt.zero_grad()
        if sample_weights is None:
            fit = F.cross_entropy(x @ w + b, y)
        else:
            per_row = F.cross_entropy(x @ w + b, y, reduction="none")
            fit = (per_row * sample_weights).sum() / sample_weights.sum()
        loss = fit + l2 * (w ** 2).sum()
        loss.backward()
        return loss

    with torch.enable_grad():
        opt.step(closure)
    return w.detach(), b.detach()


class ContextNormalizer:
    """Mixin: a fixed standardisation of the frozen context embeddings (buffers ``ctx_mean`` and
    ``ctx_std``), set from the training texts' embeddings. The encoder's outputs share a large
    common component, so opposite instructions differ only in a few directions."""

    ctx_mean: torch.Tensor
    ctx_std: torch.Tensor

    def _init_normalizer(self, ctx_dim: int) -> None:
        self.register_buffer("ctx_mean", torch.zeros(ctx_dim))  # type: ignore[attr-defined]
        self.register_buffer("ctx_std", torch.ones(ctx_dim))  # type: ignore[attr-defined]

    @torch.no_grad()
    def fit_normalizer(self, embeddings: torch.Tensor) -> None:
        """Set the standardisation from training embeddings ``(n, ctx_dim)``."""
        self.ctx_mean.copy_(embeddings.mean(0))
        self.ctx_std.copy_(embeddings.std(0).clamp(min=1e-3) if len(embeddings) > 1 else 1.0)

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        """The standardised context (no gradient into the encoder); what the critics see."""
        return (ctx.detach() - self.ctx_mean) / self.ctx_std


class ContextHead(nn.Module):
    """The paper's optional trainable task-encoder head: a ReLU MLP on the frozen embedding.

    :param in_dim: size of the frozen embedding.
    :param hidden: sizes of the layers (the paper: two layers of 50; the last is the output).
    """

    def __init__(self, in_dim: int, hidden: Sequence[int] = (50, 50)) -> None:
        super().__init__()
        self.net = mlp(in_dim, hidden[:-1], hidden[-1])
        self.out_dim = hidden[-1]

    def forward(self, embedding: torch.Tensor) -> torch.Tensor:
        return self.net(embedding.detach())  # stopgrad: nothing flows back into the encoder


class StackedMLP(nn.Module):
    """``k`` independent ReLU MLPs whose weights are stacked and run as one batched matmul.

    :param k: number of MLPs.
    :param in_dim: input size.
    :param hidden: hidden layer sizes.
    :param out_dim: output size.
    """

    def __init__(self, k: int, in_dim: int, hidden: Sequence[int], out_dim: int) -> None:
        super().__init__()
        self.k = k
        dims = [in_dim, *hidden, out_dim]
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for d_in, d_out in zip(dims[:-1], dims[1:], strict=True):
            bound = 1.0 / math.sqrt(d_in)  # nn.Linear's default init, per member
            self.weights.append(nn.Parameter(torch.empty(k, d_in, d_out).uniform_(-bound, bound)))
            self.biases.append(nn.Parameter(torch.empty(k, 1, d_out).uniform_(-bound, bound)))

    def forward(self, x: torch.Tensor, frozen: bool = False) -> torch.Tensor:
        """``x`` of shape ``(B, in)`` (shared) or ``(k, B, in)``; returns ``(k, B, out)``.

        With ``frozen`` the weights are constants of the graph: gradients reach ``x`` only, and
        the backward pass skips the weight-gradient matmuls.
        """
        h = x.unsqueeze(0).expand(self.k, *x.shape) if x.dim() == 2 else x
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            if frozen:
                w, b = w.detach(), b.detach()
            h = torch.baddbmm(b, h, w)
            if i < last:
                h = F.relu(h)
        return h

    def member(self, i: int) -> nn.Sequential:
        """MLP ``i`` as a plain ``nn.Sequential`` of ``Linear``/``ReLU`` (a copy)."""
        layers: list[nn.Module] = []
        last = len(self.weights) - 1
        for j, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            lin = nn.Linear(w.shape[1], w.shape[2])
            with torch.no_grad():
                lin.weight.copy_(w[i].T)
                lin.bias.copy_(b[i, 0])
            layers.append(lin)
            if j < last:
                layers.append(nn.ReLU())
        return nn.Sequential(*layers)


class GaussianExperts(nn.Module):
    """``k`` tanh-squashed Gaussian SAC policies over the same state, stacked.

    :param k: number of experts.
    :param obs_dim: observation size.
    :param act_dim: action size.
    :param hidden: hidden layer sizes of each expert (default 3x400, the paper's appendix).
    """

    def __init__(
        self, k: int, obs_dim: int, act_dim: int, hidden: Sequence[int] = (400, 400, 400)
    ) -> None:
        super().__init__()
        self.k, self.obs_dim, self.act_dim, self.hidden = k, obs_dim, act_dim, tuple(hidden)
        self.net = StackedMLP(k, obs_dim, hidden, 2 * act_dim)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Per-expert pre-squash means and log-stds, each ``(k, B, act_dim)``."""
        mean, raw = self.net(obs).chunk(2, dim=-1)
        return mean, bounded_log_std(raw)

    @torch.no_grad()
    def set_log_std(self, log_std: float) -> None:
        """Make every expert's log-std the constant ``log_std`` (the means are untouched)."""
        if not LOG_STD_MIN < log_std < LOG_STD_MAX:
            raise ValueError(f"log_std must lie in ({LOG_STD_MIN}, {LOG_STD_MAX}), not {log_std}")
        raw = math.atanh(2 * (log_std - LOG_STD_MIN) / (LOG_STD_MAX - LOG_STD_MIN) - 1)
        self.net.weights[-1][..., self.act_dim:] = 0.0
        self.net.biases[-1][..., self.act_dim:] = raw

    @torch.no_grad()
    def zero_means(self) -> None:
        """Make every expert's mean 0 on every state (its last layer's mean half to zero): a
        residual policy then starts as the policy it corrects."""
        self.net.weights[-1][..., :self.act_dim] = 0.0
        self.net.biases[-1][..., :self.act_dim] = 0.0


class ExpertMeans:
    """The pre-squash means of frozen :class:`GaussianExperts`, for serving: a snapshot of their
    weights laid out for small batches, run without autograd or module calls.

    The first layer of all ``k`` experts is one matmul over weights stacked side by side, and
    the last layer keeps only the mean half; the hidden layers are the same ``baddbmm`` as
    :meth:`StackedMLP.forward`. The result equals ``experts(obs)[0]`` to float rounding
    (tested). A batch-1 action still reads every weight once, so its time is bounded below by
    the weights' size over the memory bandwidth (``make bench`` prints both).

    :param experts: the experts; later changes to their weights are not seen.
    """

    def __init__(self, experts: GaussianExperts) -> None:
        net, act = experts.net, experts.act_dim
        weights = [w.detach() for w in net.weights]
        biases = [b.detach() for b in net.biases]
        weights[-1], biases[-1] = weights[-1][..., :act], biases[-1][..., :act]  # the means
        contiguous = torch.contiguous_format
        first_w, first_b = weights[0], biases[0]
        self.first_w = first_w.permute(1, 0, 2).reshape(first_w.shape[1], -1).clone(
            memory_format=contiguous)
        self.first_b = first_b.reshape(1, -1).clone(memory_format=contiguous)
        self.weights = [w.clone(memory_format=contiguous) for w in weights[1:]]
        self.biases = [b.clone(memory_format=contiguous) for b in biases[1:]]
        self.k, self.width = experts.k, first_w.shape[2]
        self.nbytes = sum(t.numel() * t.element_size()
                          for t in (self.first_w, self.first_b, *self.weights, *self.biases))

    @torch.inference_mode()
    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        """``obs (B, obs_dim)`` -> means ``(k, B, act_dim)``."""
        h = torch.addmm(self.first_b, obs, self.first_w)
        h = h.view(len(obs), self.k, self.width).transpose(0, 1)
        for w, b in zip(self.weights, self.biases, strict=True):  # ReLU between layers
            h = torch.baddbmm(b, h.relu_(), w)
        return h


def bounded_log_std(raw: torch.Tensor) -> torch.Tensor:
    """Map a network's raw output smoothly into [LOG_STD_MIN, LOG_STD_MAX]."""
    return LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(raw) + 1.0)


def sample_squashed(mean: torch.Tensor, log_std: torch.Tensor
                    ) -> tuple[torch.Tensor, torch.Tensor]:
    """Reparameterised ``tanh(mean + std * eps)`` and its exact log-probability."""
    u = mean + log_std.exp() * torch.randn_like(mean)
    return torch.tanh(u), squashed_gaussian_log_prob(u, mean, log_std)


def blend(weights: torch.Tensor, per_expert: torch.Tensor) -> torch.Tensor:
    """Gate-weighted sum over experts: ``weights (B, k)``, ``per_expert (k, B, d)`` -> ``(B, d)``.
    """
    return torch.einsum("bk,kbd->bd", weights, per_expert)


def squashed_gaussian_log_prob(
    pre_tanh: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor
) -> torch.Tensor:
    """Log-density of ``tanh(u)`` for ``u ~ N(mean, exp(log_std))``, summed over action dims."""
    normal = -0.5 * ((pre_tanh - mean) / log_std.exp()) ** 2 - log_std - 0.5 * math.log(2 * math.pi)
    # log(1 - tanh(u)^2) computed stably as 2 * (log 2 - u - softplus(-2u))
    log_det = 2.0 * (math.log(2.0) - pre_tanh - F.softplus(-2.0 * pre_tanh))
    return (normal - log_det).sum(-1)


class GatingNetwork(ContextNormalizer, nn.Module):
    """The language gate: context (optionally plus state) -> softmax weights over ``k`` experts.

    The frozen embedding is first standardised with a fixed mean/std (set from the training
    texts by :meth:`fit_normalizer`; the encoder's outputs share a large common component, so
    opposite instructions differ only in a few directions), then optionally passed through the
    trainable :class:`~lexpol.encoder.ContextHead`, then through the gating MLP.

    :param ctx_dim: size of the frozen context embedding.
    :param k: number of experts.
    :param hidden: hidden layer sizes of the gating MLP (paper: two layers of 50).
    :param state_dim: observation size when the gate also sees the state, else 0.
    :param head: hidden sizes of the trainable context head, or ``None`` for no head.
    :param classes: for a class-factored gate, the expert each class routes to: the MLP then
        scores ``len(classes)`` classes (tasks, say) and an expert's logit is the log-sum-exp
        of its classes' scores, so its weight is its classes' summed softmax. ``None``: the MLP
        scores the experts themselves.
    """

    def __init__(
        self,
        ctx_dim: int,
        k: int,
        hidden: Sequence[int] = (50, 50),
        state_dim: int = 0,
        head: Sequence[int] | None = None,
        classes: Sequence[int] | None = None,
    ) -> None:
        super().__init__()
        self.ctx_dim, self.k, self.state_dim = ctx_dim, k, state_dim
        self.hidden = tuple(hidden)
        self.head_sizes = tuple(head) if head else None
        self._init_normalizer(ctx_dim)
        self.head = ContextHead(ctx_dim, head) if head else None
        feat = (self.head.out_dim if self.head else ctx_dim) + state_dim
        self.n_classes = len(classes) if classes is not None else None
        if classes is not None:
            # Not in the state dict: a bundle keeps the routing in its manifest.
            self.register_buffer("class_expert", torch.zeros(len(classes), dtype=torch.long),
                                 persistent=False)
            self.route_classes(classes)
        self.mlp = mlp(feat, hidden, self.n_classes or k)

    @torch.no_grad()
    def route_classes(self, experts: Sequence[int]) -> None:
        """Set the expert each class of a class-factored gate routes to."""
        if self.n_classes is None:
            raise ValueError("route_classes needs a class-factored gate (classes=...)")
        idx = torch.as_tensor(list(experts), dtype=torch.long)
        if idx.shape != (self.n_classes,) or not ((idx >= 0) & (idx < self.k)).all():
            raise ValueError(f"classes must give one expert in [0, {self.k}) for each of the "
                             f"{self.n_classes} classes, got {idx.tolist()}")
        self.class_expert.copy_(idx)

    def _scores(self, ctx: torch.Tensor, obs: torch.Tensor | None) -> torch.Tensor:
        """The MLP's outputs: expert scores, or a class-factored gate's class scores."""
        z = self.normalize_context(ctx)
        if self.head is not None:
            z = self.head(z)
        if self.state_dim:
            if obs is None:
                raise ValueError("this gate takes the state as input: pass obs")
            z = torch.cat([z, obs], dim=-1)
        return self.mlp(z)

    def class_probabilities(self, ctx: torch.Tensor,
                            obs: torch.Tensor | None = None) -> torch.Tensor:
        """A class-factored gate's softmax over its classes, ``(B, n_classes)``."""
        if self.n_classes is None:
            raise ValueError("class_probabilities needs a class-factored gate (classes=...)")
        return torch.softmax(self._scores(ctx, obs), dim=-1)

    def logits(self, ctx: torch.Tensor, obs: torch.Tensor | None = None) -> torch.Tensor:
        """Unnormalised gate scores ``(B, k)``; ``ctx`` is ``(B, ctx_dim)``."""
        z = self._scores(ctx, obs)
        if self.n_classes is None:
            return z
        # An expert with no class gets a floor, not -inf, so log-weights and entropies stay finite.
        routed = F.one_hot(self.class_expert, self.k).to(z.dtype)
        scores = z.unsqueeze(-1) + torch.log(routed)
        return torch.maximum(torch.logsumexp(scores, dim=-2), z.amin(-1, keepdim=True) - 1e4)

    @torch.no_grad()
    def fit_linear(self, ctx: torch.Tensor, target: torch.Tensor, l2: float,
                   sharpen: float, sample_weights: torch.Tensor | None = None,
                   blocks: Sequence[tuple[int, float]] | None = None) -> None:
        """Fit a linear gate (no hidden layers, head or state) to labels ``target`` on contexts
        ``ctx`` (experts, or a class-factored gate's classes) by :func:`fit_softmax_regression`
        on the standardised contexts, then scale its logits by ``sharpen`` (an inverse softmax
        temperature: the penalty keeps the fitted logits small, the scale makes the weights near
        one-hot again); ``sample_weights`` weigh the rows and ``blocks`` split the columns as in
        that fit."""
        if self.hidden or self.head is not None or self.state_dim:
            raise ValueError("fit_linear needs a linear gate: no hidden layers "
                             f"(gate_hidden is {list(self.hidden)}), no head, no state input")
        w, b = fit_softmax_regression(self.normalize_context(ctx), target,
                                      self.n_classes or self.k, l2, sample_weights, blocks)
        layer = self.mlp[0]
        layer.weight.copy_(sharpen * w.T)
        layer.bias.copy_(sharpen * b)

    def forward(self, ctx: torch.Tensor, obs: torch.Tensor | None = None) -> torch.Tensor:
        """Softmax weights over the experts, ``(B, k)``, summing to 1."""
        return torch.softmax(self.logits(ctx, obs), dim=-1)


class LexpolActor(nn.Module):
    """LEXPOL's actor: ``k`` Gaussian experts blended by the language gate (see module doc).

    :param experts: the stacked experts.
    :param gate: the gating network.
    """

    def __init__(self, experts: GaussianExperts, gate: GatingNetwork) -> None:
        super().__init__()
        if experts.k != gate.k:
            raise ValueError(f"{experts.k} experts but the gate has {gate.k} outputs")
        self.experts, self.gate = experts, gate

    def distribution(
        self, obs: torch.Tensor, ctx: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Blended pre-squash ``(mean, log_std)``, each ``(B, act_dim)``, and gate weights."""
        weights = self.gate(ctx, obs)
        mean_k, log_std_k = self.experts(obs)
        return blend(weights, mean_k), blend(weights, log_std_k), weights

    def sample(
        self, obs: torch.Tensor, ctx: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Reparameterised action in (-1, 1), its exact log-probability, and gate weights."""
        mean, log_std, weights = self.distribution(obs, ctx)
        return (*sample_squashed(mean, log_std), weights)

    def deterministic(self, obs: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
        """The evaluation action ``tanh(mean)``."""
        return torch.tanh(self.distribution(obs, ctx)[0])

    def normalize_context(self, ctx: torch.Tensor) -> torch.Tensor:
        """The context as the critics see it: the gate's fixed standardisation."""
        return self.gate.normalize_context(ctx)


class TwinCritic(nn.Module):
    """Two Q networks over (state, context embedding, action), stacked as one batched MLP.

    :param obs_dim: observation size.
    :param ctx_dim: context input size (0 for none).
    :param act_dim: action size.
    :param hidden: hidden sizes of each Q network (default 3x400).
    """

    def __init__(
        self, obs_dim: int, ctx_dim: int, act_dim: int, hidden: Sequence[int] = (400, 400, 400)
    ) -> None:
        super().__init__()
        self.net = StackedMLP(2, obs_dim + ctx_dim + act_dim, hidden, 1)

    def forward(
        self, obs: torch.Tensor, ctx: torch.Tensor | None, act: torch.Tensor,
        frozen: bool = False,
    ) -> torch.Tensor:
        """Both Q values, ``(2, B)``; ``frozen``: gradients reach ``act`` only (the actor's loss).
        """
        parts = [obs, act] if ctx is None else [obs, ctx.detach(), act]
        return self.net(torch.cat(parts, dim=-1), frozen).squeeze(-1)

import math

import numpy as np
import pytest
import torch
from scipy.stats import norm

from lexpol.experts import NetworkExperts, ScriptedExperts
from lexpol.models import (
    GatingNetwork,
    GaussianExperts,
    LexpolActor,
    StackedMLP,
    blend,
    squashed_gaussian_log_prob,
)


def one_hot_gate(gate: GatingNetwork, i: int) -> None:
    """Make ``gate`` put all its weight on expert ``i`` whatever the input."""
    last = gate.mlp[-1]
    with torch.no_grad():
        last.weight.zero_()
        last.bias.fill_(-1e4)
        last.bias[i] = 1e4


@pytest.mark.parametrize("state_dim,head", [(0, None), (0, (50, 50)), (39, None)])
def test_gate_weights_are_a_distribution(state_dim, head):
    torch.manual_seed(0)
    gate = GatingNetwork(384, 7, state_dim=state_dim, head=head)
    ctx = torch.randn(32, 384)
    obs = torch.randn(32, 39) if state_dim else None
    w = gate(ctx, obs)
    assert w.shape == (32, 7)
    assert (w >= 0).all()
    torch.testing.assert_close(w.sum(-1), torch.ones(32))


def test_gate_with_state_requires_state():
    gate = GatingNetwork(384, 3, state_dim=39)
    with pytest.raises(ValueError, match="takes the state"):
        gate(torch.randn(2, 384))


def test_linear_gate_fit_is_the_penalised_regression_times_sharpen():
    """fit_linear: the penalised optimum (its gradient vanishes) on standardised contexts, every
    training context on its label, logits scaled by sharpen; MLP gates are refused."""
    from lexpol.models import fit_softmax_regression

    g = torch.Generator().manual_seed(0)
    centres = 3 * torch.randn(4, 16, generator=g)
    label = torch.arange(4).repeat_interleave(10)
    ctx = centres[label] + 0.5 * torch.randn(40, 16, generator=g)
    gates = []
    for sharpen in (1.0, 30.0):
        gate = GatingNetwork(16, 4, hidden=())
        gate.fit_normalizer(ctx)
        gate.fit_linear(ctx, label, l2=1e-3, sharpen=sharpen)
        gates.append(gate)
    z = gates[0].normalize_context(ctx)
    torch.testing.assert_close(gates[1].logits(ctx), 30 * gates[0].logits(ctx), rtol=1e-5,
                               atol=1e-4)
    weights = gates[1](ctx)
    assert (weights.argmax(1) == label).all() and weights.max(1).values.min() > 0.99
    assert gates[0](ctx).max(1).values.mean() < weights.max(1).values.mean()
    w, b = (x.requires_grad_() for x in fit_softmax_regression(z, label, 4, 1e-3))
    loss = torch.nn.functional.cross_entropy(z @ w + b, label) + 1e-3 * (w ** 2).sum()
    grads = torch.autograd.grad(loss, (w, b))
    assert max(float(x.abs().max()) for x in grads) < 1e-3
    with pytest.raises(ValueError, match=r"needs a linear gate.*gate_hidden is \[50, 50\]"):
        GatingNetwork(16, 4).fit_linear(ctx, label, 1e-3, 30.0)


def test_a_sample_weight_of_two_fits_as_two_copies_of_the_row():
    from lexpol.models import fit_softmax_regression

    g = torch.Generator().manual_seed(1)
    label = torch.arange(3).repeat_interleave(6)
    x = torch.randn(3, 8, generator=g)[label] + torch.randn(18, 8, generator=g)
    weights = torch.ones(18)
    weights[:4] = 2.0
    copied = fit_softmax_regression(torch.cat([x, x[:4]]), torch.cat([label, label[:4]]), 3, 1e-2)
    weighted = fit_softmax_regression(x, label, 3, 1e-2, weights)
    plain = fit_softmax_regression(x, label, 3, 1e-2)
    for a, b in zip(copied, weighted, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-3, atol=1e-3)
    assert (copied[0] - plain[0]).abs().max() > 1e-2  # the copies change the fit


def test_a_blocked_fit_is_each_blocks_own_fit_weighted_and_summed():
    """blocks=[(5, 1), (3, 0.5)]: the first five columns are fit as if alone, the last three as
    if alone, and the answer is their logits summed at weights 1 and 0.5; not the joint fit."""
    from lexpol.models import fit_softmax_regression

    g = torch.Generator().manual_seed(2)
    label = torch.arange(3).repeat_interleave(6)
    x = torch.randn(3, 8, generator=g)[label] + torch.randn(18, 8, generator=g)
    w, b = fit_softmax_regression(x, label, 3, 1e-2, blocks=[(5, 1.0), (3, 0.5)])
    w1, b1 = fit_softmax_regression(x[:, :5], label, 3, 1e-2)
    w2, b2 = fit_softmax_regression(x[:, 5:], label, 3, 1e-2)
    torch.testing.assert_close(w, torch.cat([w1, 0.5 * w2]))
    torch.testing.assert_close(b, b1 + 0.5 * b2)
    joint, _ = fit_softmax_regression(x, label, 3, 1e-2)
    assert (joint - w).abs().max() > 1e-2
    with pytest.raises(ValueError, match=r"do not add up to the 8 columns"):
        fit_softmax_regression(x, label, 3, 1e-2, blocks=[(5, 1.0), (4, 0.5)])


def test_class_factored_gate_weighs_each_expert_by_its_classes_summed_softmax():
    """classes=[0, 0, 2]: expert 0 gets classes 0 and 1, expert 1 none (weight 0, finite logit),
    expert 2 class 2; route_classes re-routes, and refuses a class list that does not fit."""
    torch.manual_seed(0)
    gate = GatingNetwork(8, 3, hidden=(), classes=[0, 0, 2])
    ctx = torch.randn(5, 8)
    class_probs = torch.softmax(gate.mlp(gate.normalize_context(ctx)), -1)
    weights, logits = gate(ctx), gate.logits(ctx)
    torch.testing.assert_close(weights[:, 0], class_probs[:, 0] + class_probs[:, 1])
    torch.testing.assert_close(weights[:, 2], class_probs[:, 2])
    assert (weights[:, 1] == 0).all() and torch.isfinite(logits).all()
    assert "class_expert" not in gate.state_dict()  # the bundle keeps it in its manifest
    gate.route_classes([1, 2, 2])
    torch.testing.assert_close(gate(ctx)[:, 2], class_probs[:, 1] + class_probs[:, 2])
    with pytest.raises(ValueError, match=r"one expert in \[0, 3\) for each of the 3 classes"):
        gate.route_classes([0, 3, 1])
    with pytest.raises(ValueError, match="needs a class-factored gate"):
        GatingNetwork(8, 3).route_classes([0, 1, 2])
    label = torch.tensor([0, 1, 2, 0, 1])  # fit_linear fits classes, not experts
    gate.fit_normalizer(ctx)
    gate.fit_linear(ctx, label, 1e-3, 30.0)
    assert (gate.mlp(gate.normalize_context(ctx)).argmax(1) == label).all()


def test_stacked_mlp_matches_its_members():
    torch.manual_seed(0)
    net = StackedMLP(5, 39, (64, 64), 8)
    x = torch.randn(16, 39)
    out = net(x)
    for i in range(5):
        torch.testing.assert_close(out[i], net.member(i)(x), rtol=1e-5, atol=1e-5)


def test_one_hot_gate_reproduces_network_expert_exactly():
    torch.manual_seed(0)
    experts = GaussianExperts(4, 39, 4, hidden=(32, 32))
    actor = LexpolActor(experts, GatingNetwork(384, 4))
    obs, ctx = torch.randn(8, 39), torch.randn(8, 384)
    mean_k, log_std_k = experts(obs)
    for i in range(4):
        one_hot_gate(actor.gate, i)
        mean, log_std, w = actor.distribution(obs, ctx)
        assert torch.equal(w, torch.nn.functional.one_hot(torch.full((8,), i), 4).float())
        assert torch.equal(mean, mean_k[i]) and torch.equal(log_std, log_std_k[i])
        served = NetworkExperts(experts, [f"e{j}" for j in range(4)])
        final, per_expert = served.blend(w.detach().numpy(), obs.numpy())
        np.testing.assert_array_equal(final, per_expert[i])


def test_one_hot_gate_reproduces_scripted_expert_exactly(mt10):
    from lexpol.envs import make_single_env

    env = make_single_env("drawer-open-v3", seed=3)
    obs, _ = env.reset(seed=3)
    experts = ScriptedExperts(mt10)
    per_expert = experts.actions(obs[None])
    for i in range(experts.k):
        w = np.zeros((1, experts.k))
        w[0, i] = 1.0
        final, _ = experts.blend(w, obs[None])
        np.testing.assert_array_equal(final[0], per_expert[i, 0])
    env.close()


def test_experts_with_zero_weight_are_not_run_and_the_blend_is_unchanged(mt10):
    from lexpol.envs import make_single_env

    env = make_single_env("door-open-v3", seed=4)
    obs, _ = env.reset(seed=4)
    experts = ScriptedExperts(mt10)
    obs2 = np.stack([obs, env.step(np.zeros(4))[0]])
    everything = experts.actions(obs2)
    rng = np.random.default_rng(0)
    w = rng.dirichlet(np.ones(experts.k), size=2)
    w[:, [1, 4, 7]] = 0.0  # zero on both rows: not run
    w[0, 2] = 0.0  # zero on one row only: still run
    final, per_expert = experts.blend(w, obs2)
    np.testing.assert_array_equal(final, np.einsum("bk,kbd->bd", w, everything))
    assert np.isnan(per_expert[[1, 4, 7]]).all()
    run = [i for i in range(experts.k) if i not in (1, 4, 7)]
    np.testing.assert_array_equal(per_expert[run], everything[run])
    env.close()


def test_blended_log_prob_matches_numerical_density():
    """The actor's log-prob equals log of the numerically differentiated CDF of tanh(u)."""
    torch.manual_seed(1)
    experts = GaussianExperts(3, 39, 4, hidden=(32,)).double()
    actor = LexpolActor(experts, GatingNetwork(16, 3).double())
    obs, ctx = torch.randn(5, 39, dtype=torch.float64), torch.randn(5, 16, dtype=torch.float64)
    action, logp, w = actor.sample(obs, ctx)
    # the blend, recomputed independently from each member network
    outs = torch.stack([experts.net.member(i).double()(obs) for i in range(3)])
    mu_k, raw_k = outs.chunk(2, -1)
    log_std_k = -20 + 11 * (torch.tanh(raw_k) + 1)
    mu = sum(w[:, i:i + 1] * mu_k[i] for i in range(3))
    log_std = sum(w[:, i:i + 1] * log_std_k[i] for i in range(3))
    a = action.detach().numpy()
    h = 1e-6
    mu_np, std_np = mu.detach().numpy(), np.exp(log_std.detach().numpy())

    def cdf(x):
        return norm.cdf((np.arctanh(x) - mu_np) / std_np)

    density = (cdf(a + h) - cdf(a - h)) / (2 * h)
    numeric = np.log(density).sum(-1)
    np.testing.assert_allclose(logp.detach().numpy(), numeric, rtol=1e-4, atol=1e-4)


def test_log_prob_formula_is_stable_for_saturated_actions():
    u = torch.tensor([[30.0, -30.0, 0.0, 5.0]])
    lp = squashed_gaussian_log_prob(u, torch.zeros(1, 4), torch.zeros(1, 4))
    assert torch.isfinite(lp).all()
    expected = sum(-0.5 * x**2 - 0.5 * math.log(2 * math.pi) - math.log(4) + 2 * abs(x)
                   + 2 * math.log1p(math.exp(-2 * abs(x))) for x in (30.0, -30.0, 0.0, 5.0))
    assert lp.item() == pytest.approx(expected, rel=1e-5)


def test_blend_weights_each_expert():
    w = torch.tensor([[0.25, 0.75]])
    per = torch.tensor([[[4.0]], [[8.0]]])
    assert blend(w, per).item() == 7.0


def test_scripted_experts_do_not_corrupt_the_observation(mt10):
    """door-open's controller edits its input in place; the expert set must shield the others."""
    from lexpol.envs import make_single_env

    env = make_single_env("door-open-v3", seed=0)
    obs, _ = env.reset(seed=0)
    before = obs.copy()
    experts = ScriptedExperts(mt10)
    together = experts.actions(obs[None])
    np.testing.assert_array_equal(obs, before)
    for i in range(experts.k):
        alone = ScriptedExperts([mt10[i]]).actions(before[None].copy())
        np.testing.assert_array_equal(together[i], alone[0])
    env.close()


@pytest.mark.parametrize("hidden", [(), (32, 32), (400, 400, 400)])
@pytest.mark.parametrize("batch", [1, 7])
def test_served_expert_means_equal_the_training_actors(hidden, batch):
    """The serving path (ExpertMeans, used by NetworkExperts) gives the training actor's
    deterministic action: the same means, and the same blended action under the gate's
    weights computed once for the context."""
    from lexpol.models import ExpertMeans

    torch.manual_seed(1)
    experts = GaussianExperts(10, 39, 4, hidden=hidden)
    actor = LexpolActor(experts, GatingNetwork(384, 10)).eval()
    obs, ctx = torch.randn(batch, 39), torch.randn(1, 384)
    with torch.no_grad():
        reference_means = experts(obs)[0]
        reference_action = actor.deterministic(obs, ctx.expand(batch, 384))
        weights = actor.gate(ctx)
    torch.testing.assert_close(ExpertMeans(experts)(obs), reference_means, rtol=0, atol=1e-6)
    served = NetworkExperts(experts, [f"e{j}" for j in range(10)])
    final, _ = served.blend(np.repeat(weights.numpy(), batch, 0), obs.numpy())
    np.testing.assert_allclose(final, reference_action.numpy(), rtol=0, atol=1e-6)


def test_served_expert_means_are_a_snapshot():
    from lexpol.models import ExpertMeans

    experts = GaussianExperts(2, 5, 2, hidden=(8,))
    fast, obs = ExpertMeans(experts), torch.randn(3, 5)
    before = fast(obs).clone()
    with torch.no_grad():
        for tensor in experts.parameters():
            tensor.add_(1.0)
    torch.testing.assert_close(fast(obs), before)
    assert not torch.allclose(experts(obs)[0], before)

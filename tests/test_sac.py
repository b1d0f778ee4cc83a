import numpy as np
import pytest
import torch
from torch.nn import functional as F

from lexpol.sac import SAC, MultiTaskReplay, SACConfig


def tiny_config(**kw) -> SACConfig:
    base = dict(num_experts=3, expert_hidden=(64, 64), critic_hidden=(64, 64), batch_per_task=32,
                device="cpu")
    return SACConfig(**(base | kw))


def filled_replay(n_tasks=2, size=256, seed=0) -> MultiTaskReplay:
    rng = np.random.default_rng(seed)
    rb = MultiTaskReplay(n_tasks, size, 39, 4)
    for _ in range(size):
        rb.add(rng.normal(size=(n_tasks, 39)), rng.uniform(-1, 1, (n_tasks, 4)),
               rng.normal(size=n_tasks), rng.normal(size=(n_tasks, 39)),
               np.zeros(n_tasks))
    return rb


def test_replay_samples_every_task_evenly():
    rb = filled_replay(n_tasks=3)
    batch = rb.sample(16, np.random.default_rng(0))
    assert batch["obs"].shape == (48, 39) and batch["act"].shape == (48, 4)
    assert np.bincount(batch["task"]).tolist() == [16, 16, 16]
    # rows of task 2 come from task 2's buffer
    assert any((rb.obs[2] == batch["obs"][40]).all(1))


@pytest.mark.parametrize("bf16", [False, True])
def test_sac_update_lowers_critic_loss_on_a_fixed_batch(bf16):
    torch.manual_seed(0)
    agent = SAC(tiny_config(bf16=bf16), torch.randn(2, 384))
    batch = filled_replay().sample(32, np.random.default_rng(1))
    before = agent.critic_loss(batch)
    for _ in range(60):
        logs = agent.update(batch)
    after = agent.critic_loss(batch)
    assert all(np.isfinite(v) for v in logs.values())
    assert after < 0.5 * before, (before, after)


def test_per_task_temperatures_move_independently():
    torch.manual_seed(0)
    agent = SAC(tiny_config(per_task_alpha=True), torch.randn(2, 384))
    assert agent.log_alpha.shape == (2,)
    rb = filled_replay()
    batch = rb.sample(32, np.random.default_rng(0))
    keep = batch["task"] == 0  # train on task 0 only: task 1's temperature must not move
    agent.update({k: v[keep] for k, v in batch.items()})
    la = agent.log_alpha.detach()
    assert la[0] != 0.0 and la[1] == 0.0


def test_fused_adam_is_the_same_update_and_stays_fused_after_a_resume():
    batch = filled_replay().sample(32, np.random.default_rng(0))
    agents = {}
    for fused in (False, True):
        torch.manual_seed(0)
        agents[fused] = SAC(tiny_config(fused_adam=fused), torch.randn(2, 384))
        for _ in range(5):
            agents[fused].update(batch)
    for a, b in zip(agents[False].actor.parameters(), agents[True].actor.parameters(),
                    strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-5)
    assert all(g["fused"] for g in agents[True].critic_opt.param_groups)
    agents[True].load_state_dict(agents[False].state_dict())  # a checkpoint of the loop kind
    for opt in (agents[True].actor_opt, agents[True].critic_opt, agents[True].alpha_opt):
        assert all(g["fused"] for g in opt.param_groups)
    agents[True].update(batch)  # and the loaded moments work with the fused kernel


def test_compiled_update_is_the_eager_update(monkeypatch):
    import torch._inductor.config

    # compiled code draws its own random numbers; eager ones make the two comparable
    monkeypatch.setattr(torch._inductor.config, "fallback_random", True)
    batch = filled_replay().sample(32, np.random.default_rng(0))
    logs = {}
    agents = {}
    for compiled in (False, True):
        torch.manual_seed(0)
        agents[compiled] = SAC(tiny_config(compile=compiled), torch.randn(2, 384))
        for _ in range(3):
            logs[compiled] = agents[compiled].update(batch)
    assert logs[True] == pytest.approx(logs[False], rel=1e-3, abs=1e-5)
    for a, b in zip(agents[False].critic.parameters(), agents[True].critic.parameters(),
                    strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-5)


def reference_update(agent: SAC, batch: dict) -> dict[str, float]:
    """SAC's update written plainly (critic, actor, temperature, Polyak), as before any speed-up:
    the critics' weight gradients from the actor's loss are computed and thrown away, and the
    target critics are averaged one tensor at a time."""
    b = {k: torch.as_tensor(v) for k, v in batch.items()}
    task, obs, act, nxt = b["task"].long(), b["obs"], b["act"], b["next_obs"]
    ctx = agent.contexts[task]
    cctx = agent.actor.normalize_context(ctx)
    alpha = agent.alpha(task).detach()
    with torch.no_grad(), agent._autocast():
        next_a, next_logp, _ = agent.actor.sample(nxt, ctx)
        target_q = agent.critic_target(nxt, cctx, next_a).float().min(0).values
        target = b["rew"] + b["not_done"] * agent.cfg.discount * (
            target_q - alpha * next_logp.float())
    with agent._autocast():
        q = agent.critic(obs, cctx, act).float()
    critic_loss = F.mse_loss(q[0], target) + F.mse_loss(q[1], target)
    agent.critic_opt.zero_grad(set_to_none=True)
    critic_loss.backward()
    agent.critic_opt.step()
    with agent._autocast():
        new_a, logp, _ = agent.actor.sample(obs, ctx)
        q_pi = agent.critic(obs, cctx, new_a).float().min(0).values
    logp = logp.float()
    actor_loss = (alpha * logp - q_pi).mean()
    agent.actor_opt.zero_grad(set_to_none=True)
    actor_loss.backward()
    agent.actor_opt.step()
    alpha_loss = (agent.alpha(task) * (-logp.detach() - agent.target_entropy)).mean()
    agent.alpha_opt.zero_grad(set_to_none=True)
    alpha_loss.backward()
    agent.alpha_opt.step()
    with torch.no_grad():
        for p, tp in zip(agent.critic.parameters(), agent.critic_target.parameters(), strict=True):
            tp.lerp_(p, agent.cfg.tau)
    return {"critic_loss": critic_loss.item(), "actor_loss": actor_loss.item(),
            "alpha_loss": alpha_loss.item()}


@pytest.mark.parametrize(("method", "bf16"), [("lexpol", False), ("lexpol", True),
                                               ("care", True), ("mtsac", False)])
def test_update_is_the_reference_update(method, bf16):
    """The optimised update computes what the plain one does (bf16: within bf16 rounding)."""
    batch = filled_replay().sample(32, np.random.default_rng(0))
    agents, logs = {}, {}
    for kind in ("reference", "optimised"):
        torch.manual_seed(0)
        agents[kind] = SAC(tiny_config(method=method, bf16=bf16), torch.randn(2, 384))
        for _ in range(4):
            logs[kind] = (reference_update(agents[kind], batch) if kind == "reference"
                          else agents[kind].update(batch))
    tol = dict(rtol=2e-2, atol=2e-3) if bf16 else dict(rtol=1e-4, atol=1e-5)
    for key in ("critic_loss", "actor_loss", "alpha_loss"):
        assert logs["optimised"][key] == pytest.approx(logs["reference"][key],
                                                       rel=tol["rtol"], abs=tol["atol"]), key
    ref, opt = agents["reference"], agents["optimised"]
    for module in ("actor", "critic", "critic_target"):
        for a, b in zip(getattr(ref, module).parameters(), getattr(opt, module).parameters(),
                        strict=True):
            torch.testing.assert_close(a, b, **tol)
    assert any(not torch.equal(a, b) for a, b in  # the updates did move the critics
               zip(opt.critic.parameters(), SAC(tiny_config(method=method), torch.randn(2, 384))
                   .critic.parameters(), strict=True))


def test_frozen_experts_only_the_gate_learns():
    torch.manual_seed(0)
    agent = SAC(tiny_config(freeze_experts=True), torch.randn(2, 384))
    experts0 = [p.clone() for p in agent.actor.experts.parameters()]
    gate0 = [p.clone() for p in agent.actor.gate.parameters()]
    batch = filled_replay().sample(32, np.random.default_rng(0))
    for _ in range(3):
        agent.update(batch)
    experts1 = list(agent.actor.experts.parameters())
    gate1 = list(agent.actor.gate.parameters())
    assert all(torch.equal(a, b) for a, b in zip(experts0, experts1, strict=True))
    assert any(not torch.equal(a, b) for a, b in zip(gate0, gate1, strict=True))


def test_train_sac_smoke_run_checkpoints_and_resumes(tmp_path):
    """The real loop on reach-v3 with a tiny budget, then resumed to a longer one."""
    from lexpol.bundle import load_bundle
    from lexpol.sac import train_sac

    cfg = tiny_config(benchmark="reach-v3", total_steps=200, init_steps=100, eval_every=200,
                      checkpoint_every=100, eval_episodes=1, out_dir=str(tmp_path / "run"))
    first = train_sac(cfg, progress=False)
    assert first["steps_per_task"] == 200
    assert (tmp_path / "run" / "checkpoint.pt").is_file()
    cfg.total_steps = 300
    cfg.eval_every = 300
    second = train_sac(cfg, progress=False)
    assert second["steps_per_task"] == 300
    assert second["minutes"] >= first["minutes"]  # training time adds up across a resume
    policy = load_bundle(tmp_path / "run" / "bundle")
    # the bundle is the best-evaluated policy, the latest of equals
    curve = np.loadtxt(tmp_path / "run" / "curve.csv", delimiter=",", skiprows=1, ndmin=2)
    assert curve[:, 0].tolist() == [200, 300]
    best_step = curve[curve[:, 1] == curve[:, 1].max(), 0].max()
    assert policy.metadata["steps_per_task"] == best_step and len(policy.expert_names) == 3
    assert policy.metadata["eval_mean_success"] == pytest.approx(curve[:, 1].max(), abs=1e-4)


def test_fine_tuning_starts_from_a_bundle_and_holds_the_actor_while_the_critics_learn(tmp_path):
    """init_from: the distilled MT10 bundle's actor explores and is served as it is while
    actor_delay lasts (it solves reach from the first evaluation); then the actor learns."""
    from conftest import ROOT

    from lexpol.bundle import load_bundle
    from lexpol.sac import train_sac

    source_path = ROOT / "training" / "bundles" / "mt10-distilled"
    source = load_bundle(source_path)
    cfg = tiny_config(benchmark="reach-v3", init_from=str(source_path), total_steps=100,
                      init_steps=50, actor_delay=50, eval_every=100, checkpoint_every=100,
                      eval_episodes=2, out_dir=str(tmp_path / "run"))
    held = train_sac(cfg, progress=False)
    assert held["best_mean_success"] == 1.0  # the bundle's own success on reach
    state = torch.load(tmp_path / "run" / "checkpoint.pt", weights_only=False)["agent"]["actor"]
    start = {f"experts.{k}": v for k, v in source.experts.net.state_dict().items()}
    start |= {f"gate.{k}": v for k, v in source.gate.state_dict().items()}
    assert all(torch.equal(state[k], v) for k, v in start.items())
    cfg.total_steps = 130
    train_sac(cfg, progress=False)
    state = torch.load(tmp_path / "run" / "checkpoint.pt", weights_only=False)["agent"]["actor"]
    assert any(not torch.equal(state[k], v) for k, v in start.items())
    with pytest.raises(ValueError, match="init_from starts a lexpol actor"):
        train_sac(tiny_config(init_from=str(source_path), method="care",
                              out_dir=str(tmp_path / "bad")), progress=False)


def test_the_anchor_keeps_a_fine_tuned_actor_near_the_bundle_it_starts_from(tmp_path):
    """anchor_weight: on the same batches, the anchored actor's deterministic actions move less
    from the starting bundle's than the actor's without the anchor; it needs init_from."""
    from conftest import ROOT

    from lexpol.bundle import load_bundle
    from lexpol.models import LexpolActor
    from lexpol.sac import SAC, train_sac

    source_path = ROOT / "training" / "bundles" / "mt10-distilled"
    contexts = torch.as_tensor(np.random.default_rng(0).normal(size=(2, 384)), dtype=torch.float32)
    obs = torch.as_tensor(filled_replay(size=64).sample(32, np.random.default_rng(9))["obs"])
    task = torch.tensor([0] * 32 + [1] * 32)
    drift = {}
    for weight in (0.0, 50.0):
        source = load_bundle(source_path)
        actor = LexpolActor(source.experts.net.requires_grad_(True),
                            source.gate.requires_grad_(True))
        torch.manual_seed(0)
        agent = SAC(tiny_config(actor_lr=1e-3, anchor_weight=weight), contexts, actor)
        with torch.no_grad():
            start = agent.actor.deterministic(obs, contexts[task]).clone()
        replay, rng = filled_replay(), np.random.default_rng(1)
        for _ in range(40):
            agent.update(replay.sample(32, rng))
        with torch.no_grad():
            drift[weight] = (agent.actor.deterministic(obs, contexts[task]) - start).abs().mean()
    assert drift[0.0] > 0.01  # without the anchor the actor does move
    assert drift[50.0] < 0.5 * drift[0.0]
    with pytest.raises(ValueError, match="anchor_weight .* needs init_from"):
        train_sac(tiny_config(anchor_weight=1.0, out_dir=str(tmp_path / "bad")), progress=False)


def test_init_log_std_resets_the_exploration_of_a_bundle_and_keeps_its_means(tmp_path):
    """A distilled bundle's log-std is untrained; set_log_std makes it one constant for every
    expert, state and action without touching the means; init_log_std needs init_from."""
    from conftest import ROOT

    from lexpol.bundle import load_bundle
    from lexpol.sac import train_sac

    experts = load_bundle(ROOT / "training" / "bundles" / "mt10-distilled").experts.net
    obs = torch.as_tensor(np.random.default_rng(0).normal(size=(16, 39)), dtype=torch.float32)
    mean_before, log_std_before = experts(obs)
    assert log_std_before.std() > 0.1  # varies by state and expert before
    experts.set_log_std(-1.6)
    mean, log_std = experts(obs)
    torch.testing.assert_close(mean, mean_before)
    torch.testing.assert_close(log_std, torch.full_like(log_std, -1.6))
    with pytest.raises(ValueError, match="log_std must lie in"):
        experts.set_log_std(5.0)
    with pytest.raises(ValueError, match="init_log_std .* needs init_from"):
        train_sac(tiny_config(init_log_std=-1.0, out_dir=str(tmp_path / "bad")), progress=False)


def test_a_residual_actor_starts_as_its_base_and_is_saved_as_a_correction_of_it(tmp_path):
    """residual_over: the fresh actor's means start at zero, so its deterministic policy is the
    base's (the MT10 scripted gate solves reach from the first evaluation, which an actor
    acting alone with zero means would not); the bundle holds the base and answers the base's
    action while the correction is zero; then the actor learns."""
    from conftest import ROOT

    from lexpol.bundle import load_bundle
    from lexpol.sac import train_sac

    base_path = ROOT / "training" / "bundles" / "mt10-scripted-gate"
    cfg = tiny_config(benchmark="reach-v3", residual_over=str(base_path), residual_scale=0.5,
                      init_log_std=-1.6, total_steps=100, init_steps=50, actor_delay=50,
                      eval_every=100, checkpoint_every=100, eval_episodes=2,
                      out_dir=str(tmp_path / "run"))
    held = train_sac(cfg, progress=False)
    assert held["best_mean_success"] == 1.0
    served, base = load_bundle(tmp_path / "run" / "bundle"), load_bundle(base_path)
    assert served.residual_scale == 0.5 and served.base.expert_names == base.expert_names
    obs = np.random.default_rng(0).uniform(-0.5, 0.5, size=(4, 39))
    ctx = np.random.default_rng(1).normal(size=(4, 384)).astype(np.float32)
    np.testing.assert_allclose(served.act(obs, ctx).action, base.act(obs, ctx).action, atol=1e-6)
    cfg.total_steps = 130
    train_sac(cfg, progress=False)
    state = torch.load(tmp_path / "run" / "checkpoint.pt", weights_only=False)["agent"]["actor"]
    assert state["experts.net.weights.2"][..., :4].abs().max() > 0  # the means moved off zero
    with pytest.raises(ValueError, match="residual_over trains a fresh lexpol actor"):
        train_sac(tiny_config(residual_over=str(base_path), method="care",
                              out_dir=str(tmp_path / "bad")), progress=False)

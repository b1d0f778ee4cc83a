"""Core-library benchmark: prints, in one run,
1. batch-1 gated-action latency for k=4 and k=10: the training actor's deterministic action
   (stacked experts) vs. a Python loop over per-expert modules and vs. the served path (ratios),
   and the served path against one matrix-vector product over as many bytes as its weights
   (the memory traffic a batch-1 action cannot avoid), and
2. SAC update time at batch 1280 (128 x 10 MT10 tasks, LEXPOL k=4, 3x400), fp32 vs. bf16
   autocast (ratio),
3. the SAC update of every method (bf16): GFLOP per update (counted by torch's FLOP counter),
   ms, achieved TFLOP/s and its ratio to a bf16 matmul of the update's hidden-layer shape
   (1280x400 @ 400x400) timed interleaved in the same run, against LEXPOL's time (ratio), and
   what an MT10 run costs,
4. where CUDA is present, the LEXPOL k=4 update on the GPU against this CPU (ratio; fp32 and
   bf16 each), and
5. the LEXPOL k=4 bf16 update with torch's default CPU Adam (a loop over tensors), with the
   fused Adam that SACConfig uses, and with that plus ``compile: true`` (ratios), and
6. the LEXPOL k=4 bf16 update with glibc's default allocator (``LEXPOL_MALLOC=system``) against
   the retained freed memory that SAC sets (:func:`lexpol.cpu.retain_freed_memory`), each in
   its own child process, the two alternated, and
7. the simulator's scene switch (``EpisodeRunner.reset(task)``) to a scene it has not opened
   against one it keeps cached (ratio), and
8. the MT50 scripted gate's batch-1 action running all 50 controllers against running only
   those with a nonzero gate weight, as served (ratio), and
9. the MT10 scripted gate's batch-1 served action against its ten controllers' own calls (the
   serving overhead, ratio).
Timings are medians over repeats; the two sides of each ratio run interleaved in the same
process, so machine noise hits both. The load average is printed: other work on this 2-core
machine halves absolute numbers, ratios less so.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

import numpy as np
import torch
from torch.utils.flop_counter import FlopCounterMode

from lexpol.experts import NetworkExperts
from lexpol.models import ExpertMeans, GatingNetwork, GaussianExperts, LexpolActor
from lexpol.sac import METHODS, ONE_HOT_METHODS, SAC, MultiTaskReplay, SACConfig


def median_time(fn, repeats: int, inner: int) -> float:
    """Median seconds per call of ``fn`` over ``repeats`` blocks of ``inner`` calls."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(inner):
            fn()
        times.append((time.perf_counter() - t) / inner)
    return statistics.median(times)


def latency(k: int, repeats: int) -> dict:
    """Median seconds per batch-1 action of: the training actor (``deterministic``, the gate run
    every call), a Python loop over per-expert modules, the served path
    (:class:`~lexpol.experts.NetworkExperts` over :class:`~lexpol.models.ExpertMeans`, the gate's
    weights computed once for the context, numpy in and out), and one matrix-vector product over
    as many bytes as the served weights (the memory traffic a batch-1 action cannot avoid)."""
    torch.manual_seed(0)
    actor = LexpolActor(GaussianExperts(k, 39, 4), GatingNetwork(384, k)).eval()
    members = [actor.experts.net.member(i).eval() for i in range(k)]
    obs, ctx = torch.randn(1, 39), torch.randn(1, 384)
    served = NetworkExperts(actor.experts, [f"e{i}" for i in range(k)])
    with torch.no_grad():
        weights = actor.gate(ctx).numpy()
    obs_np = obs.numpy()
    nbytes = ExpertMeans(actor.experts).nbytes
    floor_matrix, floor_vector = torch.randn(nbytes // 4 // 400, 400), torch.randn(400)

    @torch.no_grad()
    def training_actor():
        return actor.deterministic(obs, ctx)

    @torch.no_grad()
    def looped():
        w = actor.gate(ctx)
        outs = [m(obs) for m in members]
        means = torch.stack([o[:, :4] for o in outs])
        return torch.tanh(torch.einsum("bk,kbd->bd", w, means))

    def served_action():
        return served.blend(weights, obs_np)[0]

    @torch.inference_mode()
    def read_weights():
        return torch.mv(floor_matrix, floor_vector)

    torch.testing.assert_close(training_actor(), looped(), rtol=1e-4, atol=1e-5)
    gap = float(np.abs(served_action() - training_actor().numpy()).max())
    fns = {"actor": training_actor, "loop": looped, "served": served_action,
           "read": read_weights}
    for _ in range(50):
        for fn in fns.values():
            fn()
    times: dict = {name: [] for name in fns}
    for _ in range(repeats):  # interleave them so load changes hit all
        for name, fn in fns.items():
            times[name].append(median_time(fn, 1, 200))
    out = {name: statistics.median(t) for name, t in times.items()}
    out.update(nbytes=nbytes, gap=gap)
    return out


def update_time(agents: dict, batch: dict, updates: int) -> dict:
    """Median seconds per update of each agent, timed interleaved after 3 warm-up updates."""
    for agent in agents.values():
        for _ in range(3):
            agent.update(batch)
    times: dict = {k: [] for k in agents}
    for _ in range(updates):
        for k, agent in agents.items():
            if agent.device.type == "cuda":
                torch.cuda.synchronize()
            t = time.perf_counter()
            agent.update(batch)
            if agent.device.type == "cuda":
                torch.cuda.synchronize()
            times[k].append(time.perf_counter() - t)
    return {k: statistics.median(v) for k, v in times.items()}


def _bench_batch() -> dict:
    """A batch of 128 x 10 tasks from a replay of random transitions."""
    rng = np.random.default_rng(0)
    rb = MultiTaskReplay(10, 2000, 39, 4)
    for _ in range(2000):
        rb.add(rng.normal(size=(10, 39)), rng.uniform(-1, 1, (10, 4)), rng.normal(size=10),
               rng.normal(size=(10, 39)), np.zeros(10))
    return rb.sample(128, rng)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=15, help="latency repeats (x200 calls)")
    p.add_argument("--updates", type=int, default=20, help="SAC updates timed per precision")
    p.add_argument("--skip", type=int, nargs="*", default=[], help="sections not to run")
    p.add_argument("--threads", type=int, help="torch threads (default: torch's, the cores)")
    p.add_argument("--profile", action="store_true",
                   help="only print torch.profiler's top operators of 5 LEXPOL bf16 updates")
    args = p.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    if args.profile:
        args.skip.append(1)
    print(f"torch {torch.__version__}, threads {torch.get_num_threads()}, "
          f"load average {os.getloadavg()[0]:.2f} (other work lowers absolute numbers)")

    print("\n1. batch-1 gated action (3x400 experts, gate 2x50), median per action; served = "
          "the gating node's path (weights cached per context)")
    for k in () if 1 in args.skip else (4, 10):
        t = latency(k, args.repeats)
        print(f"   k={k:2d}: training actor {t['actor'] * 1e6:6.1f} us   loop over modules "
              f"{t['loop'] * 1e6:6.1f} us   served {t['served'] * 1e6:6.1f} us   "
              f"actor/served = {t['actor'] / t['served']:.2f}x   loop/actor = "
              f"{t['loop'] / t['actor']:.2f}x")
        print(f"         one read of {t['nbytes'] / 1e6:.1f} MB (the served weights) "
              f"{t['read'] * 1e6:6.1f} us = {t['nbytes'] / t['read'] / 1e9:.0f} GB/s   "
              f"served/read = {t['served'] / t['read']:.2f}x   served - actor: max "
              f"{t['gap']:.1e}")

    print("\n2. SAC update, LEXPOL k=4, batch 1280 (128 x 10 tasks), median per update")
    batch = _bench_batch()
    language = torch.randn(10, 384)

    def agent(method: str = "lexpol", bf16: bool = False, device: str = "cpu",
              **options) -> SAC:
        torch.manual_seed(0)
        ctx = torch.eye(10) if method in ONE_HOT_METHODS else language
        return SAC(SACConfig(method=method, num_experts=4, bf16=bf16, device=device, **options),
                   ctx)

    if args.profile:
        from torch.profiler import profile

        lexpol = agent(bf16=True)
        update_time({"lexpol": lexpol}, batch, 3)
        with profile() as prof:
            for _ in range(5):
                lexpol.update(batch)
        print(prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=20))
        return

    if 2 not in args.skip:
        t = update_time({"fp32": agent(), "bf16": agent(bf16=True)}, batch, args.updates)
        print(f"   fp32 {t['fp32'] * 1e3:7.1f} ms   bf16 autocast {t['bf16'] * 1e3:7.1f} ms   "
              f"fp32/bf16 = {t['fp32'] / t['bf16']:.2f}x")

    if 3 not in args.skip:
        print("\n3. SAC update of each method, bf16, batch 1280, median per update; the ceiling is "
              "a bf16 matmul 1280x400 @ 400x400 timed between the updates")
        agents = {m: agent(m, bf16=True) for m in METHODS}
        gflop = {m: update_gflop(a, batch) for m, a in agents.items()}
        t, matmul_tflops = update_time_against_matmul(agents, batch, args.updates)
        print(f"   bf16 matmul ceiling: {matmul_tflops:.2f} TFLOP/s")
        for m in METHODS:
            achieved = gflop[m] / t[m] / 1e3
            hours = (t[m] + 0.004) * 100_000 / 3600  # + ~4 ms of MT10 env step and action
            print(f"   {m:20s} {gflop[m]:5.1f} GFLOP {t[m] * 1e3:7.1f} ms {achieved:5.2f} TFLOP/s"
                  f"   /ceiling = {achieved / matmul_tflops:.2f}   method/LEXPOL = "
                  f"{t[m] / t['lexpol']:.2f}x   MT10 100k steps per task: ~{hours:.1f} h")

    print("\n4. LEXPOL k=4 update, CUDA vs this CPU")
    if 4 in args.skip or not torch.cuda.is_available():
        print("   no CUDA device here: skipped")
    else:
        print(f"   GPU: {torch.cuda.get_device_name()}")
        for bf16 in (False, True):
            t = update_time({"cpu": agent(bf16=bf16), "cuda": agent(bf16=bf16, device="cuda")},
                            batch, args.updates)
            print(f"   {'bf16' if bf16 else 'fp32'}: CPU {t['cpu'] * 1e3:7.1f} ms   CUDA "
                  f"{t['cuda'] * 1e3:7.1f} ms   CPU/CUDA = {t['cpu'] / t['cuda']:.1f}x")

    if 5 not in args.skip:
        print("\n5. LEXPOL k=4 update, bf16, batch 1280: Adam kinds and torch.compile "
              "(compiling takes a while)")
        t = update_time({"loop": agent(bf16=True, fused_adam=False), "fused": agent(bf16=True),
                         "compiled": agent(bf16=True, compile=True)}, batch, args.updates)
        print(f"   torch's default Adam (loop over tensors) {t['loop'] * 1e3:7.1f} ms")
        print(f"   fused Adam                               {t['fused'] * 1e3:7.1f} ms   "
              f"loop/fused = {t['loop'] / t['fused']:.2f}x")
        print(f"   fused Adam + compile: true               {t['compiled'] * 1e3:7.1f} ms   "
              f"fused/compiled = {t['fused'] / t['compiled']:.2f}x")

    if 6 not in args.skip:
        print("\n6. LEXPOL k=4 update, bf16, batch 1280: glibc's default allocator vs retained "
              "freed memory (a child process each, alternated)")
        runs: dict[str, list[float]] = {"system": [], "retained": []}
        for _ in range(3):
            for kind in runs:
                runs[kind].append(_child_update_ms(kind, args.updates))
        system, retained = (statistics.median(v) for v in runs.values())
        print(f"   default allocator {system:7.1f} ms   retained {retained:7.1f} ms   "
              f"default/retained = {system / retained:.2f}x")

    if 7 not in args.skip:
        print("\n7. scene switch between 4 MT10 scenes, median per switch")
        cold, warm = scene_switch_times()
        print(f"   new scene {cold * 1e3:7.1f} ms   cached scene {warm * 1e3:6.2f} ms   "
              f"new/cached = {cold / warm:.0f}x")

    if 8 not in args.skip:
        print("\n8. MT50 scripted gate (committed bundle), batch-1 served action, median per "
              "action")
        every, nonzero = scripted_blend_times(args.repeats)
        print(f"   every controller run {every * 1e6:7.1f} us   only the nonzero-weight ones "
              f"{nonzero * 1e6:6.1f} us   every/nonzero = {every / nonzero:.1f}x")

    if 9 not in args.skip:
        print("\n9. MT10 scripted gate (committed bundle), batch-1 served action, median per "
              "action: the ten controllers' own calls against the served act around them")
        own, served = mt10_scripted_act_times(args.repeats)
        print(f"   controllers alone {own * 1e6:7.1f} us   served act {served * 1e6:7.1f} us   "
              f"served/controllers = {served / own:.2f}x")


def scene_switch_times(rounds: int = 3) -> tuple[float, float]:
    """Median seconds of a switch with no cache (every scene built again) and with the cache."""
    from lexpol.episodes import EpisodeRunner

    tasks = ("reach-v3", "push-v3", "drawer-open-v3", "window-close-v3")
    uncached, cached = EpisodeRunner(tasks[0], cached_scenes=1), EpisodeRunner(tasks[0])
    for task in tasks:
        cached.reset(task)
    times: dict[str, list[float]] = {"uncached": [], "cached": []}
    for _ in range(rounds):
        for task in tasks:  # interleaved, so load changes hit both
            for kind, runner in (("uncached", uncached), ("cached", cached)):
                t = time.perf_counter()
                runner.reset(task)
                times[kind].append(time.perf_counter() - t)
    uncached.close()
    cached.close()
    return statistics.median(times["uncached"]), statistics.median(times["cached"])


def drawer_open_step(bundle: str) -> tuple:
    """A committed bundle, its context for drawer-open's description, the gate weights
    ``(1, k)`` and the scene's first observation ``(1, 39)``."""
    from pathlib import Path

    from lexpol.bundle import load_bundle
    from lexpol.catalogue import load_catalogue
    from lexpol.encoder import TextEncoder
    from lexpol.envs import make_single_env

    policy = load_bundle(Path(__file__).parents[1] / "training/bundles" / bundle)
    text = load_catalogue().task("drawer-open-v3").description
    ctx = TextEncoder(policy.encoder_id).encode([text])
    env = make_single_env("drawer-open-v3", seed=0)
    obs = env.reset(seed=0)[0][None]
    env.close()
    return policy, ctx, policy.gate_weights(ctx), obs


def scripted_blend_times(repeats: int) -> tuple[float, float]:
    """Median seconds per batch-1 action of the MT50 scripted gate's blend, running all 50
    controllers and running only those with a nonzero weight (what the gating node does),
    interleaved; the two final actions are checked equal."""
    policy, _, weights, obs = drawer_open_step("mt50-scripted-gate")
    experts = policy.experts

    def every() -> np.ndarray:
        return np.einsum("bk,kbd->bd", weights, experts.actions(obs))

    def nonzero() -> np.ndarray:
        return experts.blend(weights, obs)[0]

    np.testing.assert_array_equal(every(), nonzero())
    times = {"every": [], "nonzero": []}
    for _ in range(repeats):
        for name, fn in (("every", every), ("nonzero", nonzero)):
            times[name].append(median_time(fn, 3, 20))
    return statistics.median(times["every"]), statistics.median(times["nonzero"])


def mt10_scripted_act_times(repeats: int) -> tuple[float, float]:
    """Median seconds per batch-1 step of the MT10 scripted gate: the ten controllers'
    ``get_action`` calls alone, and ``GatedPolicy.act`` with cached gate weights (what the
    gating node calls: the controllers, clipping and the blend), interleaved."""
    policy, ctx, weights, obs = drawer_open_step("mt10-scripted-gate")
    assert (weights != 0).all(), "every controller runs for this task"
    controllers = policy.experts._policies

    def own() -> None:
        for c in controllers:
            c.get_action(obs[0].astype(np.float64))

    def served() -> None:
        policy.act(obs, ctx, weights)

    times = {"own": [], "served": []}
    for _ in range(repeats):
        for name, fn in (("own", own), ("served", served)):
            times[name].append(median_time(fn, 3, 20))
    return statistics.median(times["own"]), statistics.median(times["served"])


def update_gflop(agent: SAC, batch: dict) -> float:
    """GFLOP of one update, counted by torch (matmuls; elementwise work is not counted)."""
    agent.update(batch)
    with FlopCounterMode(display=False) as counter:
        agent.update(batch)
    return counter.get_total_flops() / 1e9


def update_time_against_matmul(agents: dict, batch: dict, updates: int) -> tuple[dict, float]:
    """Median seconds per update of each agent, and the TFLOP/s of a bf16 1280x400 @ 400x400
    matmul timed between them (so load changes hit both)."""
    x = torch.randn(1280, 400, dtype=torch.bfloat16)
    w = torch.randn(400, 400, dtype=torch.bfloat16)

    def matmuls():
        for _ in range(20):
            torch.mm(x, w)

    matmul_times = []

    def timed_matmul():
        t = time.perf_counter()
        matmuls()
        matmul_times.append((time.perf_counter() - t) / 20)

    matmuls()
    times: dict = {k: [] for k in agents}
    for agent in agents.values():
        for _ in range(3):
            agent.update(batch)
    for _ in range(updates):
        for k, agent in agents.items():
            timed_matmul()
            t = time.perf_counter()
            agent.update(batch)
            times[k].append(time.perf_counter() - t)
    tflops = 2 * 1280 * 400 * 400 / statistics.median(matmul_times) / 1e12
    return {k: statistics.median(v) for k, v in times.items()}, tflops


def _child_update_ms(malloc: str, updates: int) -> float:
    env = dict(os.environ, LEXPOL_MALLOC=malloc)
    out = subprocess.run([sys.executable, __file__, "--child-update", str(updates)], env=env,
                         check=True, capture_output=True, text=True).stdout
    return float(out.split()[-1])


def _child_update(updates: int) -> None:
    """Print the median ms of a LEXPOL k=4 bf16 update at batch 1280 (section 6's child)."""
    torch.manual_seed(0)
    agent = SAC(SACConfig(method="lexpol", num_experts=4, bf16=True, device="cpu"),
                torch.randn(10, 384))
    print(update_time({"x": agent}, _bench_batch(), updates)["x"] * 1e3)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child-update":
        _child_update(int(sys.argv[2]))
    else:
        main()

"""Core-library benchmark: prints, in one run,
1. batch-1 gated-action latency for k=4 and k=10, stacked experts vs. a Python loop over
   per-expert modules (ratio), and
2. SAC update time at batch 1280 (128 x 10 MT10 tasks, LEXPOL k=4, 3x400), fp32 vs. bf16
   autocast (ratio).
Timings are medians over repeats; the two sides of each ratio run interleaved in the same
process, so machine noise hits both. The load average is printed: other work on this 2-core
machine halves absolute numbers, ratios less so.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np
import torch

from lexpol.models import GatingNetwork, GaussianExperts, LexpolActor
from lexpol.sac import SAC, MultiTaskReplay, SACConfig


def median_time(fn, repeats: int, inner: int) -> float:
    """Median seconds per call of ``fn`` over ``repeats`` blocks of ``inner`` calls."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(inner):
            fn()
        times.append((time.perf_counter() - t) / inner)
    return statistics.median(times)


def latency(k: int, repeats: int) -> tuple[float, float]:
    torch.manual_seed(0)
    actor = LexpolActor(GaussianExperts(k, 39, 4), GatingNetwork(384, k)).eval()
    members = [actor.experts.net.member(i).eval() for i in range(k)]
    obs, ctx = torch.randn(1, 39), torch.randn(1, 384)

    @torch.no_grad()
    def stacked():
        return actor.deterministic(obs, ctx)

    @torch.no_grad()
    def looped():
        w = actor.gate(ctx)
        outs = [m(obs) for m in members]
        means = torch.stack([o[:, :4] for o in outs])
        return torch.tanh(torch.einsum("bk,kbd->bd", w, means))

    torch.testing.assert_close(stacked(), looped(), rtol=1e-4, atol=1e-5)
    for _ in range(50):
        stacked(), looped()
    ts, tl = [], []
    for _ in range(repeats):  # interleave the two so load changes hit both
        ts.append(median_time(stacked, 1, 200))
        tl.append(median_time(looped, 1, 200))
    return statistics.median(ts), statistics.median(tl)




def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=15, help="latency repeats (x200 calls)")
    p.add_argument("--updates", type=int, default=20, help="SAC updates timed per precision")
    args = p.parse_args()
    print(f"torch {torch.__version__}, threads {torch.get_num_threads()}, "
          f"load average {os.getloadavg()[0]:.2f} (other work lowers absolute numbers)")

    print("\n1. batch-1 gated action (3x400 experts, gate 2x50), median per action")
    for k in (4, 10):
        s, l_ = latency(k, args.repeats)
        print(f"   k={k:2d}: stacked {s * 1e6:7.1f} us   loop over modules {l_ * 1e6:7.1f} us   "
              f"loop/stacked = {l_ / s:.2f}x")

    print("\n2. SAC update, LEXPOL k=4, batch 1280 (128 x 10 tasks), median per update")
    rng = np.random.default_rng(0)
    rb = MultiTaskReplay(10, 2000, 39, 4)
    for _ in range(2000):
        rb.add(rng.normal(size=(10, 39)), rng.uniform(-1, 1, (10, 4)), rng.normal(size=10),
               rng.normal(size=(10, 39)), np.zeros(10))
    batch = rb.sample(128, rng)
    agents = {}
    for bf16 in (False, True):
        torch.manual_seed(0)
        agents[bf16] = SAC(SACConfig(num_experts=4, bf16=bf16, device="cpu"), torch.randn(10, 384))
        for _ in range(3):  # warm-up
            agents[bf16].update(batch)
    t32, t16 = [], []
    for _ in range(args.updates):  # interleaved
        t32.append(median_time(lambda: agents[False].update(batch), 1, 1))
        t16.append(median_time(lambda: agents[True].update(batch), 1, 1))
    m32, m16 = statistics.median(t32), statistics.median(t16)
    print(f"   fp32 {m32 * 1e3:7.1f} ms   bf16 autocast {m16 * 1e3:7.1f} ms   "
          f"fp32/bf16 = {m32 / m16:.2f}x")


if __name__ == "__main__":
    main()

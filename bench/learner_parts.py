"""Where one DDPG update's time goes, and two candidate cuts, measured side by side.

    .venv/bin/python bench/learner_parts.py

seed_literal networks, batch 64, one thread. Prints: ``Adam(fused=True).step()`` against
``agents.optim.adam_step`` on the actor's parameters; the update's top operators by self
time (torch profiler, 100 updates); its matrix products by shape, with their throughput;
and the update with the activations in place against not (same batches, results checked
equal).
"""

from __future__ import annotations

import copy
import statistics

import numpy as np
import torch
from gymnasium import spaces
from timing import median_update_us, median_us

from agents.ddpg import DDPG
from agents.optim import adam_step
from agents.presets import preset


def main() -> None:
    torch.set_num_threads(1)
    cfg = preset("seed_literal")
    o, a = spaces.Box(-np.inf, np.inf, (10,), np.float32), spaces.Box(-1, 1, (2,), np.float32)
    agent = DDPG(o, a, cfg)
    rng = np.random.default_rng(0)
    n = 5000
    obs = rng.normal(size=(n, 10)).astype(np.float32)
    act = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
    rew = rng.normal(size=n).astype(np.float32)
    batches = [(obs[i], act[i], rew[i], obs[(i + 1) % n], np.zeros(64, np.float32))
               for i in (rng.integers(0, n, 64) for _ in range(100))]

    nets = [copy.deepcopy(agent.actor) for _ in range(2)]
    for net in nets:
        for p in net.parameters():
            p.grad = torch.randn_like(p)
    opts = [torch.optim.Adam(net.parameters(), 1e-4, fused=True) for net in nets]
    for opt in opts:
        opt.step()
    print(f"actor's Adam step: step() {median_us(opts[0].step, warmup=50):.0f} us, "
          f"adam_step {median_us(lambda: adam_step(opts[1]), warmup=50):.0f} us")

    for b in batches[:30]:
        agent.update(*b)
    with torch.profiler.profile() as prof:
        for b in batches:
            agent.update(*b)
    rows = sorted(prof.key_averages(), key=lambda e: -e.self_cpu_time_total)
    total = sum(e.self_cpu_time_total for e in rows)
    print("share of the update's self time (profiler, 100 updates):")
    for e in rows[:6]:
        print(f"  {e.key:<32} {100 * e.self_cpu_time_total / total:5.1f} %")
    gemms(agent, batches)

    plain, inplace = DDPG(o, a, cfg), DDPG(o, a, cfg)
    for net in (inplace.actor, inplace.critics, inplace.actor_target, inplace.critic_targets):
        for m in net.modules():
            if isinstance(m, (torch.nn.LeakyReLU, torch.nn.ReLU)):
                m.inplace = True
    for b in batches[:20]:
        if plain.update(*b) != inplace.update(*b):
            raise SystemExit("in-place activations changed the update")

    x, y = [], []
    for _ in range(7):
        x.append(median_update_us(plain, batches))
        y.append(median_update_us(inplace, batches))
    print(f"activations in place: {statistics.median(p / q for p, q in zip(x, y, strict=True)):.3f}"
          "x (median of block ratios; results equal)")


def gemms(agent: DDPG, batches: list[tuple]) -> None:
    """The update's matrix products by shape: calls, time and throughput in the update
    (profiler), and their share of its self time: how far the update is from the GEMMs'
    own floor."""
    with torch.profiler.profile(record_shapes=True) as prof:
        for b in batches:
            agent.update(*b)
    n = len(batches)
    every = prof.key_averages(group_by_input_shape=True)
    total = sum(e.self_cpu_time_total for e in every) / n
    rows = []
    for e in every:
        if e.key not in ("aten::mm", "aten::addmm"):
            continue
        a, b = e.input_shapes[1:3] if e.key == "aten::addmm" else e.input_shapes[:2]
        flop = 2 * a[0] * a[1] * b[1]
        rows.append((e.self_cpu_time_total / n, e.count / n, e.key, a, b, flop))
    rows.sort(reverse=True)
    print("matrix products in the update (per update; alone: the same shapes, contiguous):")
    for us, count, key, a, b, flop in rows:
        x, y = torch.randn(*a), torch.randn(*b)
        alone = median_us(lambda x=x, y=y: x @ y, n=300, warmup=30)
        print(f"  {key:<11} {a} @ {b}: {count:.0f} x {us / count:6.1f} us, "
              f"{flop / (us / count) / 1e3:5.1f} GFLOP/s (alone {flop / alone / 1e3:5.1f})")
    us = sum(r[0] for r in rows)
    flop = sum(r[1] * r[5] for r in rows)
    print(f"  all: {flop / 1e6:.0f} MFLOP in {us:.0f} us ({flop / us / 1e3:.1f} GFLOP/s), "
          f"{100 * us / total:.0f} % of the update's {total:.0f} us of self time")


if __name__ == "__main__":
    main()

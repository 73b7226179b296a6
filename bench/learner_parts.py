"""Where one DDPG update's time goes, and two candidate cuts, measured side by side.

    .venv/bin/python bench/learner_parts.py

seed_literal networks, batch 64, one thread. Prints: ``Adam(fused=True).step()`` against
``agents.optim.adam_step`` on the actor's parameters; the update's top operators by self
time (torch profiler, 100 updates); and the update with the activations in place against
not (same batches, results checked equal).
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


if __name__ == "__main__":
    main()

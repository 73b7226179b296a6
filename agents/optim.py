"""One step of a fused ``torch.optim.Adam`` without its per-call Python.

``Adam(fused=True).step()`` spends about a third of its time in Python (its hooks, state
checks and tensor grouping) for the DDPG actor: 205 us a step against 140 us for the kernel
alone here (``bench/learner_parts.py``). :func:`adam_step` calls the same kernel on the
optimiser's own state, so the result is bit-identical (``tests/test_ddpg.py`` checks it against
``step()``), checkpoints are unchanged, and anything it does not cover falls back to
``step()``: the first step (state not yet created), a missing gradient, several
parameter groups, AMSGrad, weight decay, or a PyTorch without the kernel.
"""

from __future__ import annotations

import torch

_KERNEL = getattr(torch, "_fused_adam_", None)


def _plain(opt: torch.optim.Optimizer) -> bool:
    if _KERNEL is None or type(opt) is not torch.optim.Adam or len(opt.param_groups) != 1:
        return False
    g = opt.param_groups[0]
    return bool(g.get("fused")) and not (g["amsgrad"] or g["weight_decay"] or g["maximize"]
                                         or g["capturable"] or g["differentiable"]
                                         or g.get("decoupled_weight_decay"))


def adam_step(opt: torch.optim.Optimizer) -> None:
    """``opt.step()``, through the fused kernel directly when ``opt`` is a plain fused Adam."""
    if not _plain(opt):
        opt.step()
        return
    g = opt.param_groups[0]
    params, grads, avgs, sqs, steps = [], [], [], [], []
    for p in g["params"]:
        s = opt.state.get(p)
        if p.grad is None or not s or p.grad.is_sparse:
            opt.step()
            return
        params.append(p)
        grads.append(p.grad)
        avgs.append(s["exp_avg"])
        sqs.append(s["exp_avg_sq"])
        steps.append(s["step"])
    beta1, beta2 = g["betas"]
    with torch.no_grad():
        torch._foreach_add_(steps, 1)
        _KERNEL(params, grads, avgs, sqs, [], steps, amsgrad=False, lr=g["lr"], beta1=beta1,
                beta2=beta2, weight_decay=0.0, eps=g["eps"], maximize=False)

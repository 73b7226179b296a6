"""Seeds numpy's and torch's global generators as each Python program starts, when
``ZB_SEED`` is set: deepworlds' runners seed nothing, so ``SEED=N bash run.sh ...`` puts
this folder on ``PYTHONPATH`` to make a run repeatable without changing their code."""

import os

if os.environ.get("ZB_SEED"):
    import numpy

    numpy.random.seed(int(os.environ["ZB_SEED"]))
    try:
        import torch
    except ImportError:
        pass
    else:
        torch.manual_seed(int(os.environ["ZB_SEED"]))

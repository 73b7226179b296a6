"""The tasks shipped with zenbots, each written once for both schemes."""

from supervisor_env.tasks.cartpole import CartPoleTask
from supervisor_env.tasks.navigation import REWARDS, NavigationTask

__all__ = ["REWARDS", "CartPoleTask", "NavigationTask"]

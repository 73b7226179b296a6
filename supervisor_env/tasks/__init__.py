"""Task logic shared by both schemes: observation, reward, termination."""

from supervisor_env.tasks.cartpole import CartPoleTask
from supervisor_env.tasks.navigation import REWARDS, NavigationTask

__all__ = ["REWARDS", "CartPoleTask", "NavigationTask"]

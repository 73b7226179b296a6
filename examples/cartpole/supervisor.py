"""CartPole in both schemes: a SupervisorCSV and a RobotSupervisor."""

from __future__ import annotations

from supervisor_env import RobotSupervisor, SupervisorCSV
from supervisor_env.tasks.cartpole import CART_SPEED, CartPoleTask


class CartPoleSupervisor(CartPoleTask, SupervisorCSV):
    def __init__(self, world="cartpole", *, max_episode_steps: int = 200, **kw):
        super().__init__(world, max_episode_steps=max_episode_steps, **kw)
        self.setup_task()

    def positions(self) -> list[float]:
        return self.handle_receiver()


class CartPoleRobotSupervisor(CartPoleTask, RobotSupervisor):
    def __init__(self, world="cartpole", *, max_episode_steps: int = 200, **kw):
        super().__init__(world, max_episode_steps=max_episode_steps, **kw)
        self.setup_task()
        self.cart = self.getDevice("cart sensor")
        self.pole = self.getDevice("pole sensor")
        self.cart.enable(self.timestep)
        self.pole.enable(self.timestep)
        self.motor = self.getDevice("cart motor")
        self.motor.setPosition(float("inf"))
        self.motor.setVelocity(0.0)

    def positions(self) -> list[float]:
        return [self.cart.getValue(), self.pole.getValue()]

    def apply_action(self, action) -> None:
        self.motor.setVelocity(max(-1.0, min(1.0, float(action[0]))) * CART_SPEED)

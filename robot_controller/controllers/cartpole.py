"""The deepbots CartPole controller: sends [cart position, pole angle], applies the cart
velocity (one value in [-1, 1], in units of :data:`CART_SPEED`)."""

from __future__ import annotations

from robot_controller.emitter_receiver import RobotEmitterReceiverCSV

CART_SPEED = 1.0  # m/s for action 1


class CartPoleController(RobotEmitterReceiverCSV):
    def __init__(self):
        super().__init__()
        self.cart = self.robot.getDevice("cart sensor")
        self.pole = self.robot.getDevice("pole sensor")
        self.cart.enable(self.timestep)
        self.pole.enable(self.timestep)
        self.motor = self.robot.getDevice("cart motor")
        self.motor.setPosition(float("inf"))
        self.motor.setVelocity(0.0)

    def create_message(self) -> list[float]:
        return [self.cart.getValue(), self.pole.getValue()]

    def use_message_data(self, message: list[float]) -> None:
        self.motor.setVelocity(max(-1.0, min(1.0, message[0])) * CART_SPEED)


if __name__ == "__main__":
    CartPoleController().run()

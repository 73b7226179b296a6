"""The deepbots CartPole tutorial's robot: sends the pole angle (``polePosSensor``), drives
``wheel1``..``wheel4`` at one velocity (an action in [-1, 1] of the wheels' maximum,
10 rad/s)."""

from __future__ import annotations

from robot_controller.emitter_receiver import RobotEmitterReceiverCSV

WHEELS = ("wheel1", "wheel2", "wheel3", "wheel4")


class CartPoleController(RobotEmitterReceiverCSV):
    def __init__(self):
        super().__init__()
        self.pole = self.robot.getDevice("polePosSensor")
        self.pole.enable(self.timestep)
        self.wheels = [self.robot.getDevice(n) for n in WHEELS]
        for w in self.wheels:
            w.setPosition(float("inf"))
            w.setVelocity(0.0)

    def create_message(self) -> list[float]:
        return [self.pole.getValue()]

    def use_message_data(self, message: list[float]) -> None:
        a = max(-1.0, min(1.0, message[0]))
        for w in self.wheels:
            w.setVelocity(a * w.getMaxVelocity())


if __name__ == "__main__":
    CartPoleController().run()

"""The seed's e-puck controller: sends the 8 raw IR values, applies ``[gas, wheel]``.

Run as a script (``python -m robot_controller.controllers.epuck_navigation``) it joins the
supervisor named by the ``ZENBOTS_*`` environment, as Webots runs a controller file.
"""

from __future__ import annotations

from robot_controller.emitter_receiver import RobotEmitterReceiverCSV

IR_NAMES = tuple(f"ps{i}" for i in range(8))


def wheel_velocities(gas: float, wheel: float, max_velocity: float) -> tuple[float, float]:
    """``[gas, wheel]`` in [-1, 1] to (left, right) wheel velocities within the limit:
    left ``gas - wheel``, right ``gas + wheel``, each clipped to [-1, 1] (``wheel > 0``
    turns left)."""
    left = min(1.0, max(-1.0, float(gas) - float(wheel)))
    right = min(1.0, max(-1.0, float(gas) + float(wheel)))
    return left * max_velocity, right * max_velocity


class DifferentialDriveController(RobotEmitterReceiverCSV):
    """``[gas, wheel]`` in, on the ``left wheel motor`` and ``right wheel motor``; a
    subclass writes ``create_message``."""

    def __init__(self):
        super().__init__()
        self.left = self.robot.getDevice("left wheel motor")
        self.right = self.robot.getDevice("right wheel motor")
        for m in (self.left, self.right):
            m.setPosition(float("inf"))
            m.setVelocity(0.0)

    def use_message_data(self, message: list[float]) -> None:
        gas, wheel = message
        left, right = wheel_velocities(gas, wheel, self.left.getMaxVelocity())
        self.left.setVelocity(left)
        self.right.setVelocity(right)


class GoalCommand:
    """Mixed in before a :class:`DifferentialDriveController`: the command is ``[gas,
    wheel, goal_x, goal_y]``, the drive and then the goal in the robot's start frame
    (``self.goal``), as a navigation stack is given one."""

    goal: tuple[float, float] | None = None

    def use_message_data(self, message: list[float]) -> None:
        gas, wheel, gx, gy = message
        self.goal = (float(gx), float(gy))
        super().use_message_data([gas, wheel])


class EpuckNavigationController(DifferentialDriveController):
    """8 IR values out, ``[gas, wheel]`` in."""

    def __init__(self):
        super().__init__()
        self.sensors = [self.robot.getDevice(n) for n in IR_NAMES]
        for s in self.sensors:
            s.enable(self.timestep)

    def ir(self) -> list[float]:
        return [s.getValue() for s in self.sensors]

    def create_message(self) -> list[float]:
        return self.ir()


if __name__ == "__main__":
    EpuckNavigationController().run()

"""The two-joint arm: sends its joint angles (encoders), applies joint velocities (one value
in [-1, 1] per joint, scaled to each motor's maximum)."""

from __future__ import annotations

from robot_controller.emitter_receiver import RobotEmitterReceiverCSV

JOINTS = ("shoulder", "elbow")


class ArmReachController(RobotEmitterReceiverCSV):
    def __init__(self):
        super().__init__()
        self.sensors = [self.robot.getDevice(f"{j} sensor") for j in JOINTS]
        for s in self.sensors:
            s.enable(self.timestep)
        self.motors = [self.robot.getDevice(f"{j} motor") for j in JOINTS]
        for m in self.motors:
            m.setPosition(float("inf"))
            m.setVelocity(0.0)

    def create_message(self) -> list[float]:
        return [s.getValue() for s in self.sensors]

    def use_message_data(self, message: list[float]) -> None:
        for m, v in zip(self.motors, message, strict=True):
            m.setVelocity(max(-1.0, min(1.0, v)) * m.getMaxVelocity())


if __name__ == "__main__":
    ArmReachController().run()

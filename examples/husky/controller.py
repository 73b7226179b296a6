"""The Husky's controller: it reads its five distance sensors, GPS and compass, and drives
the wheels of each side at the speed the supervisor sends. It runs in the robot process
and imports nothing of the simulator."""

from robot_controller import RobotEmitterReceiverCSV

SENSORS = ("ds left", "ds front left", "ds front", "ds front right", "ds right")


class HuskyController(RobotEmitterReceiverCSV):
    def __init__(self):
        super().__init__()
        self.sensors = [self.robot.getDevice(n) for n in SENSORS]
        self.gps, self.compass = self.robot.getDevice("gps"), self.robot.getDevice("compass")
        for d in (*self.sensors, self.gps, self.compass):
            d.enable(self.timestep)
        self.left = [self.robot.getDevice(f"{e} left wheel") for e in ("front", "rear")]
        self.right = [self.robot.getDevice(f"{e} right wheel") for e in ("front", "rear")]
        for m in (*self.left, *self.right):
            m.setPosition(float("inf"))  # velocity control
            m.setVelocity(0.0)

    def create_message(self):  # 5 distances (m), x, y (m), compass north x, y
        x, y, _ = self.gps.getValues()
        north = self.compass.getValues()
        return [s.getValue() for s in self.sensors] + [x, y, north[0], north[1]]

    def use_message_data(self, message):  # [left, right] in [-1, 1]
        for motors, v in ((self.left, message[0]), (self.right, message[1])):
            for m in motors:
                m.setVelocity(max(-1.0, min(1.0, v)) * m.getMaxVelocity())


if __name__ == "__main__":
    HuskyController().run()

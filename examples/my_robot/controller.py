from robot_controller import RobotEmitterReceiverCSV


class MyController(RobotEmitterReceiverCSV):
    def __init__(self):
        super().__init__()  # joins the supervisor; self.robot, self.timestep, emitter, receiver
        self.front = [self.robot.getDevice(n) for n in ("ps0", "ps7")]
        for s in self.front:
            s.enable(self.timestep)
        self.wheels = [self.robot.getDevice(f"{side} wheel motor") for side in ("left", "right")]
        for m in self.wheels:
            m.setPosition(float("inf"))  # velocity control
            m.setVelocity(0.0)

    def create_message(self):  # sent after every step
        return [s.getValue() for s in self.front]

    def use_message_data(self, message):  # the supervisor's action, as floats
        for m, v in zip(self.wheels, message, strict=True):
            m.setVelocity(v * m.getMaxVelocity())


if __name__ == "__main__":  # run as a file by `zenbots run`, as Webots runs a controller
    MyController().run()

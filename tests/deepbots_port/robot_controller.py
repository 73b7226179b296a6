"""A deepbots 1.0 CSVRobot of the CartPole tutorial's shape (zenbots' own code). Its file
name is the tutorial's: it must not hide zenbots' robot_controller package."""

from zenbots.deepbots.robots.controllers.csv_robot import CSVRobot


class Cart(CSVRobot):
    def __init__(self):
        super().__init__()
        self.pole = self.getDevice("polePosSensor")  # the robot is a Robot (deepbots 1.0)
        self.pole.enable(self.timestep)
        self.wheels = [self.getDevice(f"wheel{i}") for i in range(1, 5)]
        for w in self.wheels:
            w.setPosition(float("inf"))
            w.setVelocity(0.0)

    def create_message(self):
        return [str(self.pole.getValue()), "ok"]  # strings, a word among them

    def use_message_data(self, message):
        speed = {0: 5.0, 1: -5.0}.get(int(message[0]), 0.0)  # a list of str
        for w in self.wheels:
            w.setVelocity(speed)


Cart().run()  # the Webots habit: no main guard

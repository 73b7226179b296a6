"""A deepbots 1.0 CSVRobot that reports what it saw: its time, how many packets the last
step brought, and the last one's text (zenbots' own code, for the stepping tests)."""

from zenbots.deepbots.robots import CSVRobot


class Echo(CSVRobot):
    def __init__(self):
        super().__init__()
        self.count, self.last = 0, "none"

    def create_message(self):
        message = [repr(self.getTime()), str(self.count), self.last]
        self.count = 0
        return message

    def use_message_data(self, message):
        self.count += 1
        self.last = message[0]


Echo().run()

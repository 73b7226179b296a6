from zenbots.deepbots._classes import RobotEmitterReceiverCSV  # noqa: F401

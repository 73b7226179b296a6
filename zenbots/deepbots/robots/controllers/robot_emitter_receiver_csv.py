from zenbots.deepbots._robots import RobotEmitterReceiverCSV  # noqa: F401

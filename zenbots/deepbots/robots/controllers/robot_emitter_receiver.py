from zenbots.deepbots._robots import RobotEmitterReceiver  # noqa: F401

from zenbots.deepbots._classes import RobotEmitterReceiver  # noqa: F401

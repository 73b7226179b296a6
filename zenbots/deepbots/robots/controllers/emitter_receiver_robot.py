from zenbots.deepbots._robots import EmitterReceiverRobot  # noqa: F401

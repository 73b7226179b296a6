from zenbots.deepbots._classes import EmitterReceiverRobot  # noqa: F401

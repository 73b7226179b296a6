from zenbots.deepbots._classes import CSVRobot  # noqa: F401

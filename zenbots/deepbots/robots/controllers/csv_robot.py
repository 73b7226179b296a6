from zenbots.deepbots._robots import CSVRobot  # noqa: F401

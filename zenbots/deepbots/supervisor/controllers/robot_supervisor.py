from zenbots.deepbots._classes import RobotSupervisor  # noqa: F401

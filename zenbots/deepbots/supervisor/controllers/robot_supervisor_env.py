from zenbots.deepbots._classes import RobotSupervisorEnv  # noqa: F401

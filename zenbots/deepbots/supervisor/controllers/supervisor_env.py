from zenbots.deepbots._classes import SupervisorEnv  # noqa: F401

from zenbots.deepbots._classes import CSVSupervisorEnv  # noqa: F401

from zenbots.deepbots._classes import DeepbotsSupervisorEnv  # noqa: F401

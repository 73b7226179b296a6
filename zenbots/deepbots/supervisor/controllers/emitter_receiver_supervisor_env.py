from zenbots.deepbots._classes import EmitterReceiverSupervisorEnv  # noqa: F401

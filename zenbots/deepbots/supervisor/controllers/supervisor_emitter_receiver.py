from zenbots.deepbots._classes import SupervisorCSV, SupervisorEmitterReceiver  # noqa: F401

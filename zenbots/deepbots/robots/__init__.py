from zenbots.deepbots._classes import CSVRobot, EmitterReceiverRobot

__all__ = ["CSVRobot", "EmitterReceiverRobot"]

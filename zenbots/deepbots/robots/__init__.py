from zenbots.deepbots._robots import CSVRobot, EmitterReceiverRobot

__all__ = ["CSVRobot", "EmitterReceiverRobot"]

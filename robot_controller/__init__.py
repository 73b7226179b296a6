"""What runs in the robot process: the Webots-style Robot, RobotEmitterReceiver(CSV)."""

from robot_controller.devices import (
    GPS,
    Accelerometer,
    Camera,
    Compass,
    DistanceSensor,
    Gyro,
    InertialUnit,
    Lidar,
    Motor,
    PositionSensor,
    TouchSensor,
)
from robot_controller.emitter_receiver import (
    CSVRobot,
    EmitterReceiverRobot,
    RobotEmitterReceiver,
    RobotEmitterReceiverCSV,
)
from robot_controller.robot import Robot

__all__ = ["GPS", "Accelerometer", "CSVRobot", "Camera", "Compass", "DistanceSensor",
           "EmitterReceiverRobot", "Gyro", "InertialUnit", "Lidar", "Motor", "PositionSensor",
           "Robot", "RobotEmitterReceiver", "RobotEmitterReceiverCSV", "TouchSensor"]

"""What runs in the robot process: the Webots-style Robot, RobotEmitterReceiver(CSV)."""

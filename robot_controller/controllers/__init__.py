"""The robot controllers of the bundled worlds. They run in the robot process and import
only :mod:`robot_controller` and :mod:`transport`, never the simulator."""

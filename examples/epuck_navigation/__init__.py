"""The seed's e-puck navigation task in both schemes (controller + supervisor, or one
RobotSupervisor), sharing the device code in ``drive.py`` and the task logic in
:mod:`supervisor_env.tasks.navigation`."""

"""Grid SLAM with a Rao-Blackwellized particle filter (GMapping), in numpy.

One job per file: :mod:`slam.grid` (log-odds occupancy grid), :mod:`slam.motion` (the
odometry motion model from wheel encoders), :mod:`slam.measurement` (the beam-endpoint
likelihood of a scan in a map), :mod:`slam.scan_match` (the pose that best explains a
scan), :mod:`slam.rbpf` (particles, each with its own map; the scan-matched proposal;
adaptive resampling). It knows only numpy and the kinematics of :mod:`worlds.kinematics`
(plain math), so it runs in a robot's own process.
"""

from slam.grid import OccupancyGrid
from slam.motion import OdometryModel
from slam.rbpf import RBPF

__all__ = ["RBPF", "OccupancyGrid", "OdometryModel"]

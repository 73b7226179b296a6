"""A differential-drive robot with a lidar: sends its scan folded into sectors, applies
``[gas, wheel]`` (as the e-puck's controller does, on this robot's wheels)."""

from __future__ import annotations

from robot_controller.controllers.epuck_navigation import DifferentialDriveController

SECTORS = 16


def sector_minima(ranges: list[float], sectors: int, max_range: float) -> list[float]:
    """The nearest range in each of ``sectors`` equal slices of the scan, over
    ``max_range`` (the scan's first beam starts the first slice)."""
    n = len(ranges)
    out = []
    for k in range(sectors):
        part = ranges[k * n // sectors:(k + 1) * n // sectors]
        out.append(min(min(part), max_range) / max_range)
    return out


class LidarNavigationController(DifferentialDriveController):
    def __init__(self):
        super().__init__()
        self.lidar = self.robot.getDevice("lidar")
        self.lidar.enable(self.timestep)

    def create_message(self) -> list[float]:
        return sector_minima(self.lidar.getRangeImage(), SECTORS, self.lidar.getMaxRange())


if __name__ == "__main__":
    LidarNavigationController().run()

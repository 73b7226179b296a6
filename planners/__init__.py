"""Classical path planners on a world's geometry (report §2), one algorithm per file.

Every planner takes a :class:`~planners.problem.Problem` (an occupancy grid of the world
inflated by the robot's radius, a start and a goal) and returns a
:class:`~planners.problem.Plan` (a path of points, or none, and its compute time).
:data:`PLANNERS` names them; :mod:`planners.follower` drives a robot along a path.
"""

from planners.problem import Plan, Problem

PLANNERS = {
    "dijkstra": "planners.astar:dijkstra",
    "astar": "planners.astar:astar",
    "prm": "planners.sampling:prm",
    "rrt": "planners.sampling:rrt",
    "rrtstar": "planners.sampling:rrtstar",
    "potential_field": "planners.potential_field:plan",
    "genetic": "planners.genetic:plan",
}


def planner(name: str):
    """The planning function called ``name``; an unknown name lists the known ones."""
    import importlib

    ref = PLANNERS.get(name)
    if ref is None:
        raise ValueError(f"planner {name!r}: expected one of {', '.join(PLANNERS)}")
    module, attr = ref.split(":")
    return getattr(importlib.import_module(module), attr)


__all__ = ["PLANNERS", "Plan", "Problem", "planner"]

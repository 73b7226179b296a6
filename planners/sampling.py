"""Sampling planners from OMPL (PyPI ``ompl`` 2.x, nanobind API): PRM, RRT and RRT*.

The state space is SE(2) with the heading ignored (the grid is inflated by the robot's
radius, so the robot is a point); a state is valid when its cell is free; OMPL checks
motions at a sixth of a cell and the path is checked again at a third. Each planner gets
``problem.time_limit`` seconds; PRM and RRT paths are then simplified (shortcut), RRT*'s is its own.

OMPL has one random generator per process, seeded once (by the first problem's seed):
runs are repeatable as a whole, and, planning being time-bounded, only as far as the CPU
time each plan gets is. OMPL's log goes to stdout; it is set to errors only.
"""

from __future__ import annotations

import time

from planners.problem import Plan, Problem

_seeded = False


def _solve(p: Problem, make, simplify: bool) -> Plan:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    t0 = time.perf_counter()
    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, p.origin[0])
    bounds.setHigh(0, p.origin[0] + p.size[0])
    bounds.setLow(1, p.origin[1])
    bounds.setHigh(1, p.origin[1] + p.size[1])
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: p.is_free((s.getX(), s.getY())))
    si = ss.getSpaceInformation()
    # OMPL's resolution is a fraction of the space's extent (heading included)
    si.setStateValidityCheckingResolution(p.resolution / 6 / si.getMaximumExtent())
    global _seeded
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    if not _seeded:  # OMPL refuses a new seed once it has sampled
        ou.RNG.setSeed(int(p.seed) + 1)
        _seeded = True
    start, goal = space.allocState(), space.allocState()
    for st, (x, y) in ((start, p.start), (goal, p.goal)):
        st.setX(x)
        st.setY(y)
        st.setYaw(0.0)
    ss.setStartAndGoalStates(start, goal, p.resolution)
    ss.setPlanner(make(si))
    solved = ss.solve(p.time_limit)
    if not solved or not ss.haveExactSolutionPath():
        return Plan(None, (time.perf_counter() - t0) * 1e3,
                    f"no path within {p.time_limit:g} s")
    if simplify:
        ss.simplifySolution()
    path = ss.getSolutionPath()
    pts = [(s.getX(), s.getY()) for s in path.getStates()]
    out = [p.start, *pts[1:-1], p.goal]
    ms = (time.perf_counter() - t0) * 1e3
    if not all(p.segment_free(a, b) for a, b in zip(out[:-1], out[1:], strict=True)):
        return Plan(None, ms, "the path grazes a blocked cell between OMPL's checks")
    return Plan(out, ms)


def prm(p: Problem) -> Plan:
    from ompl import geometric as og

    return _solve(p, og.PRM, True)


def rrt(p: Problem) -> Plan:
    from ompl import geometric as og

    return _solve(p, og.RRT, True)


def rrtstar(p: Problem) -> Plan:
    from ompl import geometric as og

    return _solve(p, og.RRTstar, False)

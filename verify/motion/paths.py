"""Collision-free joint paths: a straight joint-space segment when it is free, else RRTConnect.

Most moves between neighbouring waypoints are short and free, so the straight segment
(checked at a fine joint step) answers them in a few milliseconds; OMPL's RRTConnect runs
only when the segment is blocked, under a time bound, because an infeasible query spends
its whole budget. The validity-checking resolution is fine (OMPL's default of 0.01 let
paths clip a 5 cm wall).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

Validity = Callable[[np.ndarray], bool]


@dataclass(frozen=True)
class PathOptions:
    max_seconds: float = 1.0          # RRTConnect time bound
    resolution: float = 0.002         # OMPL validity checking, fraction of the space extent
    joint_step: float = 0.03          # largest joint-space step (rad, L2) between checks


def interpolate(q0: np.ndarray, q1: np.ndarray, step: float) -> list[np.ndarray]:
    """Configurations from q0 to q1 (both included), at most `step` apart."""
    count = max(1, int(np.ceil(np.linalg.norm(q1 - q0) / step)))
    return [q0 + (q1 - q0) * t for t in np.linspace(0.0, 1.0, count + 1)]


def densify(waypoints: list[np.ndarray], step: float) -> list[np.ndarray]:
    path = [waypoints[0]]
    for a, b in pairwise(waypoints):
        path.extend(interpolate(a, b, step)[1:])
    return path


def straight_path(q0: np.ndarray, q1: np.ndarray, valid: Validity,
                  options: PathOptions) -> list[np.ndarray] | None:
    path = interpolate(q0, q1, options.joint_step)
    return path if _free_after_start(path, valid) else None


def _free_after_start(path: list[np.ndarray], valid: Validity) -> bool:
    """Every state of a dense path but its first (the caller checked that) is valid."""
    return all(valid(q) for q in path[1:])


def rrt_connect(q0: np.ndarray, q1: np.ndarray, valid: Validity, lower: np.ndarray,
                upper: np.ndarray, options: PathOptions) -> list[np.ndarray] | None:
    """RRTConnect in joint space within the time bound; the dense path, or None.

    OMPL checks a solution's segments at its own resolution, not at the dense path's joint
    step, so a dense state can graze an obstacle that OMPL stepped over (4 paths in 1,000
    round a 5 cm wall did). Every dense state is checked, and a path that fails is searched
    for again in the time left."""
    space = ob.RealVectorStateSpace(len(q0))
    bounds = ob.RealVectorBounds(len(q0))
    for i, (lo, hi) in enumerate(zip(lower, upper, strict=True)):
        bounds.setLow(i, float(lo))
        bounds.setHigh(i, float(hi))
    space.setBounds(bounds)
    ou.setLogLevel(ou.LOG_ERROR)
    setup = og.SimpleSetup(space)
    dim = len(q0)
    setup.setStateValidityChecker(lambda s: valid(np.array([s[i] for i in range(dim)])))
    setup.getSpaceInformation().setStateValidityCheckingResolution(options.resolution)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    start, goal = space.allocState(), space.allocState()
    for i in range(dim):
        start[i], goal[i] = float(q0[i]), float(q1[i])
    setup.setStartAndGoalStates(start, goal)
    deadline = time.perf_counter() + options.max_seconds
    while (left := deadline - time.perf_counter()) > 0:
        setup.clear()
        if not setup.solve(left) or not setup.haveExactSolutionPath():
            return None
        solution = setup.getSolutionPath()
        states = [np.array([solution.getState(k)[i] for i in range(dim)])
                  for k in range(solution.getStateCount())]
        path = densify(states, options.joint_step)
        if _free_after_start(path, valid):
            return path
    return None


def plan_path(q0: np.ndarray, q1: np.ndarray, valid: Validity, lower: np.ndarray,
              upper: np.ndarray, options: PathOptions = PathOptions()) -> list[np.ndarray] | None:
    """A collision-free joint path from q0 to q1 (dense), or None within the time bound."""
    if not valid(q0) or not valid(q1):
        return None
    return straight_path(q0, q1, valid, options) or rrt_connect(q0, q1, valid, lower, upper,
                                                                options)

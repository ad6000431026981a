"""Inverse kinematics for the tool centre point: damped least squares with Pinocchio.

The first attempt starts from the seed (usually the previous waypoint's configuration), so
consecutive waypoints get nearby solutions and the joint path between them stays short;
then come a few elbow-up seeds, the tool down or pitched as the target's, turned toward
the target (where the arm works over a table, and where a random seed rarely lands), then
random restarts within the joint limits, while attempts fail or land in collision. A
solution within `limit_margin` of a joint limit is kept only as a fallback while the other
seeds are tried: the short Cartesian moves that follow a goal (a press after its approach)
would run into that limit.
Iterations, restarts and wall time are all bounded, because an unreachable pose would
otherwise spin forever.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from verify.motion.robot import PinRobot

SHOULDER_OFFSET = 0.1333     # UR5e d4: the TCP sits this far beside the arm's plane
# (shoulder lift, elbow) pairs from folded to stretched; wrist 1 keeps the tool down.
POSTURES = ((-1.9, 1.9), (-1.4, 1.7), (-1.0, 1.2), (-0.6, 0.6), (-2.3, 2.3))


@dataclass(frozen=True)
class IKOptions:
    max_iterations: int = 100
    tolerance: float = 1e-4      # on the 6-D pose error (metres and radians)
    damping: float = 1e-4        # lambda^2 of damped least squares
    max_step: float = 0.5        # radians per iteration, largest joint change
    restarts: int = 25
    max_seconds: float = 0.3
    seed: int = 0
    limit_margin: float = 0.2    # radians from a joint limit; 0 takes the first valid


def _descend(robot: PinRobot, target: pin.SE3, q: np.ndarray,
             options: IKOptions) -> np.ndarray | None:
    """Damped least squares from q; the converged configuration, or None."""
    model, data = robot.model, robot.data
    eye = np.eye(6)
    for _ in range(options.max_iterations):
        pin.framesForwardKinematics(model, data, q)
        error = pin.log6(data.oMf[robot.tcp].actInv(target)).vector
        if np.linalg.norm(error) < options.tolerance:
            return q
        jac = pin.computeFrameJacobian(model, data, q, robot.tcp, pin.LOCAL)
        dq = jac.T @ np.linalg.solve(jac @ jac.T + options.damping * eye, error)
        largest = np.abs(dq).max()
        if largest > options.max_step:
            dq *= options.max_step / largest
        q = np.clip(q + dq, robot.lower, robot.upper)
    return None


def table_seeds(target: pin.SE3) -> list[np.ndarray]:
    """Elbow-up configurations with the tool down, or pitched as the target's tool axis
    is toward or away from the base, the arm's plane turned so the TCP lies in the
    target's direction, the wrist turned to the target's yaw."""
    x, y = target.translation[:2]
    reach = max(float(np.hypot(x, y)), SHOULDER_OFFSET + 1e-3)
    pan = float(np.arctan2(y, x) - np.arcsin(SHOULDER_OFFSET / reach))
    yaw = float(np.arctan2(target.rotation[1, 0], target.rotation[0, 0]))
    wrist = float(np.angle(np.exp(1j * (pan - yaw - np.pi / 2))))
    axis = target.rotation[:, 2]
    outward = float(axis[:2] @ np.array([np.cos(pan), np.sin(pan)]))
    tilt = float(np.arctan2(outward, -axis[2]))   # 0 straight down, > 0 away from the base
    return [np.array([pan, lift, elbow, -np.pi / 2 - lift - elbow - tilt, -np.pi / 2, wrist])
            for lift, elbow in POSTURES]


def _near_limit(robot: PinRobot, q: np.ndarray, margin: float) -> bool:
    return bool(np.any(q - robot.lower < margin) or np.any(robot.upper - q < margin))


def solve_ik(robot: PinRobot, target: pin.SE3, seed: np.ndarray,
             is_valid: Callable[[np.ndarray], bool] | None = None,
             options: IKOptions = IKOptions()) -> np.ndarray | None:
    """A configuration whose TCP is at `target` and that `is_valid` accepts, or None."""
    rng = np.random.default_rng(options.seed)
    deadline = time.perf_counter() + options.max_seconds
    starts = [np.asarray(seed, dtype=float), *table_seeds(target)]
    fallback = None
    for attempt in range(options.restarts + len(starts)):
        start = starts[attempt] if attempt < len(starts) else rng.uniform(robot.lower,
                                                                            robot.upper)
        q = _descend(robot, target, np.clip(start, robot.lower, robot.upper), options)
        if q is not None and (is_valid is None or is_valid(q)):
            if not _near_limit(robot, q, options.limit_margin):
                return q
            fallback = q if fallback is None else fallback
        if time.perf_counter() > deadline:
            break
    return fallback

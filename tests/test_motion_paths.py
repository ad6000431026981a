"""Joint paths: what plan_path returns is collision-free at every dense state."""

from __future__ import annotations

from itertools import pairwise

import numpy as np

from verify.motion.paths import PathOptions, plan_path


def _outside_thin_wall(q: np.ndarray) -> bool:
    """A 2-DOF space with a wall 0.03 thick across x = 0, open only where |y| > 0.9."""
    return not (abs(q[0]) < 0.015 and abs(q[1]) < 0.9)


def test_a_path_never_crosses_a_wall_that_ompl_steps_over():
    """OMPL checks segments at its resolution (here 0.015 of the space's extent, 0.042,
    wider than the wall), the dense path at the joint step (0.01): a path that crosses the
    wall between two of OMPL's checks must be refused and searched for again."""
    options = PathOptions(max_seconds=1.0, resolution=0.015, joint_step=0.01)
    start, goal = np.array([-0.5, 0.0]), np.array([0.5, 0.0])
    for _ in range(5):
        path = plan_path(start, goal, _outside_thin_wall, -np.ones(2), np.ones(2), options)
        assert path is not None and np.allclose(path[0], start) and np.allclose(path[-1], goal)
        assert all(_outside_thin_wall(q) for q in path)
        assert all(np.linalg.norm(b - a) <= options.joint_step + 1e-9 for a, b in pairwise(path))

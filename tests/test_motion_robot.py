"""Robot models: pybullet and Pinocchio agree on the tool pose; IK and collision checks work."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from verify.motion.collision import CollisionWorld
from verify.motion.ik import IKOptions, solve_ik
from verify.motion.paths import PathOptions, plan_path
from verify.motion.primitives import down
from verify.motion.robot import HOME, load_bullet_robot, load_pin_robot


@pytest.fixture(scope="module")
def robot():
    return load_pin_robot()


@pytest.fixture(scope="module")
def bullet():
    client = p.connect(p.DIRECT)
    yield load_bullet_robot(client)
    p.disconnect(client)


def test_model_is_six_dof_with_gripper_geometry(robot):
    assert robot.model.nq == 6
    names = [g.name for g in robot.geom_model.geometryObjects]
    assert any("finger" in n for n in names) and "wrist_3_link_0" in names


def test_pybullet_and_pinocchio_agree_on_tool0(robot, bullet):
    rng = np.random.default_rng(3)
    for _ in range(25):
        q = rng.uniform(-np.pi, np.pi, 6)
        bullet.set_configuration(q)
        pos, orn = bullet.tool0_pose()
        pose = robot.tool0_pose(q)
        rotation = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        assert np.allclose(pose.translation, pos, atol=1e-4)
        assert np.allclose(pose.rotation, rotation, atol=1e-4)


def test_gripper_follows_tool0_in_pybullet(robot, bullet):
    q = HOME + 0.3
    bullet.set_configuration(q)
    pos, _ = p.getBasePositionAndOrientation(bullet.gripper, physicsClientId=bullet.client)
    assert np.allclose(pos, robot.tool0_pose(q).translation, atol=1e-4)


def test_ik_reaches_a_pose_within_tolerance(robot):
    target = down(np.array([0.45, 0.1, 0.1]), 0.3)
    q = solve_ik(robot, target, HOME)
    assert q is not None
    error = pin.log6(robot.tcp_pose(q).actInv(target)).vector
    assert np.linalg.norm(error) < 1e-3
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)


def test_ik_gives_up_out_of_reach_within_its_time_bound(robot):
    options = IKOptions(max_seconds=0.05)
    assert solve_ik(robot, down(np.array([1.5, 0.0, 0.1]), 0.0), HOME, options=options) is None


def test_collision_world_sees_a_box_and_path_goes_round_a_wall(robot):
    import coal

    world = CollisionWorld(robot)
    world.add_body("table", coal.Box(1.9, 1.9, 0.05), pin.SE3(np.eye(3), np.array([0, 0, -0.026])))
    assert world.first_collision(HOME) is None
    a = solve_ik(robot, down(np.array([0.45, -0.3, 0.1]), 0.0), HOME)
    b = solve_ik(robot, down(np.array([0.45, 0.3, 0.1]), 0.0), a)
    world.add_body("wall", coal.Box(0.3, 0.05, 0.4), pin.SE3(np.eye(3), np.array([0.45, 0, 0.2])))

    def valid(q: np.ndarray) -> bool:
        return world.first_collision(q) is None

    assert valid(a) and valid(b)
    path = plan_path(a, b, valid, robot.lower, robot.upper, PathOptions(max_seconds=2.0))
    assert path is not None and np.allclose(path[0], a) and np.allclose(path[-1], b)
    assert all(valid(q) for q in path)
    assert world.first_collision(HOME, frozenset({"wall"})) is None


def test_ik_prefers_a_solution_clear_of_the_joint_limits(robot):
    """From HOME, the first solution for the pitched approach to the blender's front has
    a wrist at its limit (the press that follows could not slide on from it); the default
    margin makes IK try its other seeds and return one clear of every limit."""
    from dataclasses import replace

    from verify.motion.primitives import pitched

    target = pitched(np.array([0.422, -0.24, 0.124]), np.array([1.0, 0.0]), 0.7)
    first = solve_ik(robot, target, HOME, options=replace(IKOptions(), limit_margin=0.0))
    q = solve_ik(robot, target, HOME)
    margin = IKOptions().limit_margin
    assert np.min(np.minimum(first - robot.lower, robot.upper - first)) < margin
    assert np.min(np.minimum(q - robot.lower, robot.upper - q)) >= margin
    assert np.linalg.norm(pin.log6(robot.tcp_pose(q).actInv(target)).vector) < 1e-3

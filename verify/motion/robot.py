"""The UR5e with a Robotiq 2F-85 at tool0, in Pinocchio (planning) and in pybullet (playback).

Both come from the airo-models URDFs. Pinocchio gets one model: the gripper is appended at
tool0 with `appendModel` (its clashing frame and geometry names renamed first) and its
finger joints are locked open, so planning sees a 6-DOF arm whose last link carries the
gripper's collision meshes. pybullet loads the two URDFs as two bodies joined by a fixed
constraint; playback moves the gripper rigidly with tool0, so no physics step is needed.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import airo_models
import numpy as np
import pinocchio as pin

from verify.motion.bullet import p, quiet

ARM_JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
              "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
# Tool centre point: between the finger pads, 13 cm out of tool0 along its z axis.
TCP_OFFSET = 0.13
# Fingertips reach this far beyond the TCP.
FINGERTIP_BELOW_TCP = 0.02
# Joint limits used for planning: one turn each way is plenty on a table and keeps the
# joint space small enough for a fine collision-checking resolution.
PLANNING_LIMIT = np.pi
# Tool pointing down, the arm folded above the table in front of the base (+x).
HOME = np.array([0.0, -1.9, 1.9, -1.571, -1.571, 0.0])
GRIPPER_PREFIX = "gripper_"


@dataclass
class PinRobot:
    """The arm+gripper for planning: kinematics, collision geometry, limits."""

    model: pin.Model
    data: pin.Data
    geom_model: pin.GeometryModel
    tool0: int
    tcp: int
    lower: np.ndarray
    upper: np.ndarray

    def tcp_pose(self, q: np.ndarray) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.tcp].copy()

    def tool0_pose(self, q: np.ndarray) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.tool0].copy()


def _urdfs() -> tuple[str, str]:
    return airo_models.get_urdf_path("ur5e"), airo_models.get_urdf_path("robotiq_2f_85")


def _load(urdf: str) -> tuple[pin.Model, pin.GeometryModel]:
    model, collision, _visual = pin.buildModelsFromUrdf(
        urdf, package_dirs=[os.path.dirname(urdf)])
    return model, collision


def _rename_clashes(arm: pin.Model, arm_geoms: pin.GeometryModel, model: pin.Model,
                    geoms: pin.GeometryModel) -> None:
    """appendModel refuses frames and geometries whose names the arm already uses.

    Only clashing names change: a joint's frame must keep its joint's name, or locking the
    joint later cannot find it.
    """
    frame_names = {f.name for f in arm.frames}
    for i in range(1, len(model.frames)):
        frame = model.frames[i]
        if frame.name in frame_names:
            frame.name = GRIPPER_PREFIX + frame.name
            model.frames[i] = frame
    geom_names = {g.name for g in arm_geoms.geometryObjects}
    for geom in geoms.geometryObjects:
        if geom.name in geom_names:
            geom.name = GRIPPER_PREFIX + geom.name


def load_pin_robot() -> PinRobot:
    """Arm and gripper in one Pinocchio model, gripper joints locked open."""
    arm_urdf, gripper_urdf = _urdfs()
    arm, arm_geoms = _load(arm_urdf)
    gripper, gripper_geoms = _load(gripper_urdf)
    _rename_clashes(arm, arm_geoms, gripper, gripper_geoms)
    tool0 = arm.getFrameId("tool0")
    full, full_geoms = pin.appendModel(arm, gripper, arm_geoms, gripper_geoms, tool0,
                                       pin.SE3.Identity())
    locked = [full.getJointId(n) for n in full.names[1:] if n not in ARM_JOINTS]
    model, geoms = pin.buildReducedModel(full, full_geoms, locked, pin.neutral(full))
    tool0 = model.getFrameId("tool0")
    tcp_placement = pin.SE3(np.eye(3), np.array([0.0, 0.0, TCP_OFFSET]))
    parent = model.frames[tool0]
    tcp = model.addFrame(pin.Frame("tcp", parent.parentJoint, tool0,
                                   parent.placement * tcp_placement, pin.FrameType.OP_FRAME))
    lower = np.full(model.nq, -PLANNING_LIMIT)
    upper = np.full(model.nq, PLANNING_LIMIT)
    return PinRobot(model, model.createData(), geoms, tool0, tcp, lower, upper)


@dataclass
class BulletRobot:
    """The two pybullet bodies and the indices playback needs."""

    client: int
    arm: int
    gripper: int
    joints: tuple[int, ...]
    tool0_link: int
    constraint: int

    def set_configuration(self, q: np.ndarray) -> None:
        for index, value in zip(self.joints, q, strict=True):
            p.resetJointState(self.arm, index, float(value), physicsClientId=self.client)
        pos, orn = self.tool0_pose()
        p.resetBasePositionAndOrientation(self.gripper, pos, orn, physicsClientId=self.client)

    def tool0_pose(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        state = p.getLinkState(self.arm, self.tool0_link, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return state[4], state[5]

    def bodies(self) -> tuple[int, int]:
        return self.arm, self.gripper


def _joint_indices(body: int, client: int) -> dict[str, int]:
    count = p.getNumJoints(body, physicsClientId=client)
    info = [p.getJointInfo(body, i, physicsClientId=client) for i in range(count)]
    joints = {i[1].decode(): i[0] for i in info}
    joints.update({i[12].decode(): i[0] for i in info})  # child link names
    return joints


def load_bullet_robot(client: int) -> BulletRobot:
    """Load arm and gripper into a pybullet client and fix the gripper at tool0."""
    arm_urdf, gripper_urdf = _urdfs()
    with quiet():
        arm = p.loadURDF(arm_urdf, useFixedBase=True, physicsClientId=client)
    indices = _joint_indices(arm, client)
    tool0 = indices["tool0"]
    pos, orn = p.getLinkState(arm, tool0, computeForwardKinematics=True,
                              physicsClientId=client)[4:6]
    with quiet():
        gripper = p.loadURDF(gripper_urdf, pos, orn, physicsClientId=client)
    constraint = p.createConstraint(arm, tool0, gripper, -1, p.JOINT_FIXED, (0, 0, 0),
                                    (0, 0, 0), (0, 0, 0), physicsClientId=client)
    robot = BulletRobot(client, arm, gripper, tuple(indices[n] for n in ARM_JOINTS), tool0,
                        constraint)
    robot.set_configuration(HOME)
    return robot

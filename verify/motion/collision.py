"""Collision checking for planning: the robot's coal geometry against the scene's bodies.

Scene bodies are Pinocchio geometry objects fixed to the world, with a collision pair to
every moving robot geometry; self-collision pairs skip links that are adjacent (or on the
same joint), which touch by construction. A bounding-sphere test in numpy picks the few
pairs worth handing to coal, so a check costs tens of microseconds. An object the gripper
holds moves with the tool and is checked against the other bodies with coal directly.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from verify.motion.robot import PinRobot

SELF = "self"


@dataclass
class Held:
    """A scene body carried by the gripper: its placement relative to the TCP."""

    name: str
    tcp_to_body: pin.SE3
    carried: frozenset[str] = frozenset()   # what rests in or on it, never checked


def _bounds(geometry: coal.CollisionGeometry) -> tuple[np.ndarray, float]:
    geometry.computeLocalAABB()
    return np.array(geometry.aabb_center), float(geometry.aabb_radius)


class CollisionWorld:
    """The robot and the static bodies of one scene, for validity checks of configurations."""

    def __init__(self, robot: PinRobot) -> None:
        self.robot = robot
        self.geom_model = robot.geom_model.copy()
        self._moving = [i for i, g in enumerate(self.geom_model.geometryObjects)
                        if g.parentJoint > 0]
        bounds = [_bounds(self.geom_model.geometryObjects[i].geometry) for i in self._moving]
        self._local_centres = np.array([c for c, _ in bounds])
        self._radii = np.array([r for _, r in bounds])
        self._self_pairs = self._add_self_pairs()
        self._bodies: list[str] = []
        self._body_index: dict[str, int] = {}
        self._body_centres = np.zeros((0, 3))
        self._body_radii = np.zeros(0)
        self._pair = np.zeros((len(self._moving), 0), dtype=int)
        self.held: Held | None = None
        self._request = coal.CollisionRequest()
        self._data: pin.GeometryData | None = None

    def _add_self_pairs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        objects = self.geom_model.geometryObjects
        pairs: list[tuple[int, int, int]] = []
        for a, i in enumerate(self._moving):
            for b, j in enumerate(self._moving[a + 1:], start=a + 1):
                if abs(objects[i].parentJoint - objects[j].parentJoint) > 1:
                    self.geom_model.addCollisionPair(pin.CollisionPair(i, j))
                    pairs.append((a, b, len(self.geom_model.collisionPairs) - 1))
        a_side, b_side, pair_index = zip(*pairs, strict=True)
        return np.array(a_side), np.array(b_side), np.array(pair_index)

    def add_body(self, name: str, shape: coal.CollisionGeometry, pose: pin.SE3) -> None:
        """A body fixed in the world (until `set_pose` moves it)."""
        index = self.geom_model.addGeometryObject(pin.GeometryObject(name, 0, 0, pose, shape))
        pairs = []
        for i in self._moving:
            self.geom_model.addCollisionPair(pin.CollisionPair(i, index))
            pairs.append(len(self.geom_model.collisionPairs) - 1)
        centre, radius = _bounds(shape)
        self._bodies.append(name)
        self._body_index[name] = index
        self._body_centres = np.vstack([self._body_centres, pose.act(centre)])
        self._body_radii = np.append(self._body_radii, radius)
        self._pair = np.hstack([self._pair, np.array(pairs)[:, None]])
        self._data = None

    def set_pose(self, name: str, pose: pin.SE3) -> None:
        index = self._body_index[name]
        geom = self.geom_model.geometryObjects[index]
        geom.placement = pose
        column = self._bodies.index(name)
        self._body_centres[column] = pose.act(_bounds(geom.geometry)[0])
        if self._data is not None:
            self._data.oMg[index] = pose

    def retire(self, name: str) -> None:
        """Forget a body (its geometry stays, parked far away, and is never checked)."""
        column = self._bodies.index(name)
        self.set_pose(name, pin.SE3(np.eye(3), np.array([0.0, 0.0, -100.0])))
        self._bodies[column] = ""
        del self._body_index[name]

    def pose(self, name: str) -> pin.SE3:
        return self.geom_model.geometryObjects[self._body_index[name]].placement.copy()

    def _geometry_data(self) -> pin.GeometryData:
        if self._data is None:
            self._data = pin.GeometryData(self.geom_model)
            for k in range(len(self.geom_model.collisionPairs)):
                self._data.collisionRequests[k].num_max_contacts = 1
        return self._data

    def first_collision(self, q: np.ndarray, ignore: frozenset[str] = frozenset()) -> str | None:
        """The body the robot (or what it holds) touches at q, "self", or None when free."""
        model, data = self.robot.model, self.robot.data
        gdata = self._geometry_data()
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, self.geom_model, gdata)
        centres = np.array([gdata.oMg[i].act(c)
                            for i, c in zip(self._moving, self._local_centres, strict=True)])
        a, b, k = self._self_pairs
        close = np.linalg.norm(centres[a] - centres[b], axis=1) < self._radii[a] + self._radii[b]
        for pair in k[close]:
            if pin.computeCollision(self.geom_model, gdata, int(pair)):
                return SELF
        skip = set(ignore)
        if self.held is not None:
            skip.update({self.held.name, *self.held.carried})
        near = self._near(centres, self._radii, skip)
        for a, column in zip(*near, strict=True):
            if pin.computeCollision(self.geom_model, gdata, int(self._pair[a, column])):
                return self._bodies[column]
        if self.held is not None:
            return self._held_collision(self.held, q, skip)
        return None

    def _near(self, centres: np.ndarray, radii: np.ndarray,
              skip: set[str]) -> tuple[np.ndarray, np.ndarray]:
        gap = np.linalg.norm(centres[:, None, :] - self._body_centres[None, :, :], axis=2)
        close = gap < radii[:, None] + self._body_radii[None, :]
        for name in skip:
            if name in self._body_index:
                close[:, self._bodies.index(name)] = False
        rows, columns = np.nonzero(close)
        return rows, columns

    def _held_collision(self, held: Held, q: np.ndarray, skip: set[str]) -> str | None:
        geom = self.geom_model.geometryObjects[self._body_index[held.name]]
        pose = self.robot.tcp_pose(q) * held.tcp_to_body
        centre, radius = _bounds(geom.geometry)
        near = self._near(pose.act(centre)[None, :], np.array([radius]), skip)
        transform = coal.Transform3s(pose.rotation, pose.translation)
        for column in near[1]:
            other = self.geom_model.geometryObjects[self._body_index[self._bodies[column]]]
            result = coal.CollisionResult()
            placement = coal.Transform3s(other.placement.rotation, other.placement.translation)
            if coal.collide(geom.geometry, transform, other.geometry, placement,
                            self._request, result):
                return self._bodies[column]
        return None

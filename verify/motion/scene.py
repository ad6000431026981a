"""The kitchen as bodies: one box per object, in pybullet and in the coal collision world.

Every body rests in or on another (its support) or on the table. Moving a body moves what
rests on it, so a carried bowl takes its contents along. Packages named by a plan
("jar#2") stand in the kitchen's pantry slots in first-seen order, each ingredient a small
box on its package or on the place it starts in.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import coal
import numpy as np
import pinocchio as pin
import pybullet as p

from domains.cooking.kitchen import APPLIANCE, Kitchen
from domains.errors import InvalidInputError, UnknownNameError
from verify.motion.collision import CollisionWorld

TABLE = "table"
TABLE_SIZE = (1.9, 1.9, 0.05)
PACKAGE_SIZES: dict[str, tuple[float, float, float]] = {
    "bottle": (0.06, 0.06, 0.16), "carton": (0.06, 0.06, 0.14), "jar": (0.06, 0.06, 0.10),
    "can": (0.06, 0.06, 0.08), "bag": (0.06, 0.05, 0.12), "box": (0.06, 0.05, 0.12),
    "shaker": (0.04, 0.04, 0.10), "package": (0.06, 0.06, 0.08),
}
DEFAULT_PACKAGE = (0.06, 0.06, 0.10)
INGREDIENT_SIZE = (0.04, 0.04, 0.03)
COLOURS = {"table": (0.75, 0.6, 0.45, 1), "container": (0.85, 0.85, 0.9, 1),
           "tool": (0.5, 0.5, 0.55, 1), "appliance": (0.3, 0.3, 0.3, 1),
           "package": (0.9, 0.7, 0.3, 1), "ingredient": (0.8, 0.3, 0.2, 1),
           "product": (0.6, 0.4, 0.2, 1)}


@dataclass
class Body:
    """A box: `pose` places its centre; `support` is what it rests `relation` (in/on)."""

    name: str
    role: str          # table, container, tool, appliance, package, ingredient, product
    size: np.ndarray
    pose: pin.SE3
    support: str | None = None
    relation: str | None = None
    state: str | None = None   # on/off for appliances, open/closed for packages
    uid: int = -1

    @property
    def top(self) -> float:
        return float(self.pose.translation[2] + self.size[2] / 2)

    @property
    def bottom(self) -> float:
        return float(self.pose.translation[2] - self.size[2] / 2)

    def covers(self, xy: np.ndarray, margin: float = 0.0) -> bool:
        """Whether the point xy lies over this body's footprint (grown by margin)."""
        half = self.size[:2] / 2 + margin
        return bool(np.all(np.abs(np.asarray(xy)[:2] - self.pose.translation[:2]) <= half))


@dataclass
class SceneState:
    """What `Scene.restore` needs to undo a step."""

    poses: dict[str, pin.SE3]
    supports: dict[str, tuple[str | None, str | None]]
    states: dict[str, str | None]
    names: tuple[str, ...]


def package_category(name: str) -> str:
    return name.split("#", 1)[0].strip()


def is_package(name: str) -> bool:
    return "#" in name or package_category(name) in PACKAGE_SIZES


def _centre(x: float, y: float, bottom: float, size: np.ndarray) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([x, y, bottom + size[2] / 2]))


class Scene:
    """Bodies kept in step between pybullet (playback, contacts, pictures) and coal (planning)."""

    def __init__(self, kitchen: Kitchen, world: CollisionWorld, client: int) -> None:
        self.kitchen = kitchen
        self.world = world
        self.client = client
        self.bodies: dict[str, Body] = {}
        self.by_uid: dict[int, str] = {}
        self._add(Body(TABLE, TABLE, np.array(TABLE_SIZE),
                       pin.SE3(np.eye(3), np.array([0.0, 0.0, -TABLE_SIZE[2] / 2 - 0.001]))))
        for obj in kitchen.objects:
            size = np.array(obj.size, dtype=float)
            state = "off" if obj.kind == APPLIANCE else None
            self._add(Body(obj.name, obj.kind, size, _centre(obj.pose[0], obj.pose[1],
                                                            obj.pose[2], size), state=state))

    # -- building -------------------------------------------------------------------------
    def _add(self, body: Body) -> None:
        half = (body.size / 2).tolist()
        colour = COLOURS.get(body.role, (0.7, 0.7, 0.7, 1))
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=colour,
                                     physicsClientId=self.client)
        body.uid = p.createMultiBody(0, shape, visual, body.pose.translation.tolist(),
                                     physicsClientId=self.client)
        self.bodies[body.name] = body
        self.by_uid[body.uid] = body.name
        self.world.add_body(body.name, coal.Box(*body.size), body.pose)

    def populate(self, initial_places: dict[str, str]) -> None:
        """Packages into pantry slots (first-seen order), then each ingredient on its place."""
        packages = []
        for obj, place in initial_places.items():
            if not place or not obj:
                raise InvalidInputError(f"blank object or place in initial places: {obj!r}")
            if obj in self.bodies:
                raise InvalidInputError(f"initial place given for kitchen object {obj!r}")
            if place not in self.bodies and place not in initial_places:
                if not is_package(place):
                    raise UnknownNameError(f"unknown place {place!r} for {obj!r}")
                if place not in packages:
                    packages.append(place)
        slots = self.kitchen.pantry_slots
        if len(packages) > len(slots):
            raise InvalidInputError(f"{len(packages)} packages but only {len(slots)} pantry "
                                    f"slots: {packages}")
        for name, slot in zip(packages, slots):
            size = np.array(PACKAGE_SIZES.get(package_category(name), DEFAULT_PACKAGE))
            self._add(Body(name, "package", size, _centre(slot[0], slot[1], slot[2], size),
                           state="closed"))
        for obj in _support_order(initial_places):
            self.create(obj, "ingredient", initial_places[obj], "on")

    def add_box(self, name: str, role: str, size: tuple[float, float, float],
                centre: tuple[float, float, float]) -> Body:
        body = Body(name, role, np.array(size, dtype=float),
                    pin.SE3(np.eye(3), np.array(centre, dtype=float)))
        self._add(body)
        return body

    def create(self, name: str, role: str, support: str, relation: str) -> Body:
        """A new ingredient or product resting on `support`."""
        size = np.array(INGREDIENT_SIZE)
        body = Body(name, role, size, self.rest_pose(size, support), support, relation)
        self._add(body)
        return body

    # -- geometry -------------------------------------------------------------------------
    def get(self, name: str) -> Body:
        try:
            return self.bodies[name]
        except KeyError:
            raise UnknownNameError(f"unknown object {name!r}") from None

    def rest_pose(self, size: np.ndarray, support: str) -> pin.SE3:
        """Where a body of this size rests in or on `support`: centred on its top."""
        base = self.get(support)
        x, y = base.pose.translation[:2]
        return _centre(x, y, base.top, size)

    def dependents(self, name: str) -> list[str]:
        """Everything resting (directly or not) in or on `name`."""
        found, frontier = [], [name]
        while frontier:
            current = frontier.pop()
            for body in self.bodies.values():
                if body.support == current and body.name not in found:
                    found.append(body.name)
                    frontier.append(body.name)
        return found

    def move(self, name: str, pose: pin.SE3) -> None:
        """Set a body's pose, carrying what rests on it rigidly."""
        body = self.get(name)
        delta = pose * body.pose.inverse()
        for other in [name, *self.dependents(name)]:
            moved = self.bodies[other]
            self._set_pose(moved, delta * moved.pose if other != name else pose)

    def _set_pose(self, body: Body, pose: pin.SE3) -> None:
        body.pose = pose
        quat = pin.Quaternion(pose.rotation).coeffs().tolist()  # x, y, z, w
        p.resetBasePositionAndOrientation(body.uid, pose.translation.tolist(), quat,
                                          physicsClientId=self.client)
        self.world.set_pose(body.name, pose)

    def settle(self, name: str, support: str, relation: str) -> None:
        """Put a body upright at rest in or on `support`."""
        body = self.get(name)
        self.move(name, self.rest_pose(body.size, support))
        body.support, body.relation = support, relation

    def surface_below(self, xy: np.ndarray, exclude: set[str], below: float,
                      vessels_only: bool = False) -> str:
        """The highest body under the point xy whose top is below height `below`
        (skipping food when `vessels_only`: a spoon stirs the bowl, not the flour in it)."""
        best, height = TABLE, -1.0
        for body in self.bodies.values():
            if body.name in exclude or body.role == TABLE:
                continue
            if vessels_only and body.role in ("ingredient", "product"):
                continue
            if body.covers(xy) and height < body.top <= below + 1e-6:
                best, height = body.name, body.top
        return best

    def rests(self, name: str, relation: str, target: str, tolerance: float) -> bool:
        """Whether body `name` lies in/on `target` by position: over its footprint, bottom
        between the target's bottom and just above its top."""
        body, base = self.get(name), self.get(target)
        xy = body.pose.translation[:2]
        return (base.covers(xy, tolerance)
                and base.bottom - tolerance <= body.bottom <= base.top + tolerance)

    def highest_top(self, exclude: set[str]) -> float:
        return max(b.top for b in self.bodies.values() if b.name not in exclude)

    # -- undo -----------------------------------------------------------------------------
    def save(self) -> SceneState:
        return SceneState({n: b.pose.copy() for n, b in self.bodies.items()},
                          {n: (b.support, b.relation) for n, b in self.bodies.items()},
                          {n: b.state for n, b in self.bodies.items()}, tuple(self.bodies))

    def restore(self, saved: SceneState) -> None:
        for name in [n for n in self.bodies if n not in saved.names]:
            self._hide(name)
        for name in saved.names:
            body = self.bodies[name]
            self._set_pose(body, saved.poses[name])
            body.support, body.relation = saved.supports[name]
            body.state = saved.states[name]

    def _hide(self, name: str) -> None:
        """Bodies made by an undone step leave the scene (the coal world keeps them far)."""
        body = self.bodies.pop(name)
        self.by_uid.pop(body.uid, None)
        p.removeBody(body.uid, physicsClientId=self.client)
        self.world.retire(name)


def _support_order(initial_places: dict[str, str]) -> list[str]:
    """Ingredients ordered so each comes after the ingredient it lies on."""
    order: list[str] = []
    visiting: set[str] = set()

    def visit(name: str) -> None:
        if name in order:
            return
        if name in visiting:
            raise InvalidInputError(f"ingredients lie on each other in a cycle: {name!r}")
        visiting.add(name)
        place = initial_places[name]
        if place in initial_places:
            visit(place)
        order.append(name)

    for name in initial_places:
        visit(name)
    return order


def with_object(kitchen: Kitchen, name: str, **changes) -> Kitchen:
    """A copy of `kitchen` with one object's fields changed (tests move objects out of reach)."""
    objects = tuple(replace(o, **changes) if o.name == name else o for o in kitchen.objects)
    return replace(kitchen, objects=objects)


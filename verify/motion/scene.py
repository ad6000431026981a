"""The kitchen as bodies: one box per object, in pybullet and in the coal collision world.

Every body rests in or on another (its support) or on the table. Moving a body moves what
rests on it, so a carried bowl takes its contents along. Packages named by a plan
("jar#2", a basket) stand in the kitchen's pantry slots in first-seen order, and so does
an ingredient that starts loose on the table; every other ingredient is a small box on its
package or on the place it starts in. Things in one vessel take separate spots on it, as
far from each other as it allows, so the fingers can reach each one; a mix merges the
vessel's contents into its product.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass, replace
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from domains.cooking.kitchen import Kitchen
from domains.errors import InvalidInputError, UnknownNameError
from domains.kinds import APPLIANCE
from verify.motion.bullet import p
from verify.motion.collision import CollisionWorld

TABLE = "table"
TABLE_SIZE = (1.9, 1.9, 0.05)
PACKAGE_SIZES: dict[str, tuple[float, float, float]] = {
    "bottle": (0.06, 0.06, 0.16), "carton": (0.06, 0.06, 0.14), "jar": (0.06, 0.06, 0.10),
    "can": (0.06, 0.06, 0.08), "bag": (0.06, 0.05, 0.12), "box": (0.06, 0.05, 0.12),
    "shaker": (0.04, 0.04, 0.10), "package": (0.06, 0.06, 0.08),
    "basket": (0.07, 0.07, 0.08), "container": (0.06, 0.06, 0.08), "tray": (0.07, 0.06, 0.04),
}
DEFAULT_PACKAGE = (0.06, 0.06, 0.10)
INGREDIENT_SIZE = (0.04, 0.04, 0.03)
SPOT_GAP = 0.02            # between neighbouring spots for vessels (pans on the stove)
FOOD_GAP = 0.05            # between neighbouring spots for food: room for the fingers
PARKED = np.array([50.0, 50.0, -50.0])   # where merged ingredients wait, out of every check
FOOD = ("ingredient", "product")
MERGED = "merged"          # food that went into a product: no longer a thing of its own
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
    roles: dict[str, str]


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
                                                            obj.pose[2], size), TABLE, "on",
                           state=state))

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

    def populate(self, initial_places: dict[str, str],
                 containers: Collection[str] = ()) -> None:
        """Packages and loose table items into pantry slots (first-seen order), then each
        ingredient on its place. `containers` names the packages among the keys (a package
        that is only a place, or is named like "jar#2", needs no mention)."""
        standing = self._pantry_users(initial_places, set(containers))
        slots = self.kitchen.pantry_slots
        if len(standing) > len(slots):
            raise InvalidInputError(f"{len(standing)} packages and loose items but only "
                                    f"{len(slots)} pantry slots: {standing}")
        # Slots may outnumber what stands in them (checked above); the spare ones stay empty.
        for (name, role), slot in zip(standing.items(), slots, strict=False):
            size = np.array(PACKAGE_SIZES.get(package_category(name), DEFAULT_PACKAGE)
                            if role == "package" else INGREDIENT_SIZE)
            self._add(Body(name, role, size, _centre(slot[0], slot[1], slot[2], size),
                           support=TABLE, relation="on",
                           state="closed" if role == "package" else None))
        for obj in _support_order(initial_places):
            if obj not in self.bodies:
                self.create(obj, "ingredient", initial_places[obj], "on")

    def _pantry_users(self, initial_places: dict[str, str], containers: set[str]) -> dict[str, str]:
        """What stands in a pantry slot, name -> role, in first-seen order."""
        def package(name: str) -> bool:
            return name in containers or is_package(name)

        standing: dict[str, str] = {}
        for obj, place in initial_places.items():
            if not place or not obj:
                raise InvalidInputError(f"blank object or place in initial places: {obj!r}")
            if obj in self.bodies:
                raise InvalidInputError(f"initial place given for kitchen object {obj!r}")
            if place not in self.bodies and place not in initial_places:
                if not is_package(place):
                    raise UnknownNameError(f"unknown place {place!r} for {obj!r}")
                standing.setdefault(place, "package")
            if place == TABLE or package(obj):
                standing.setdefault(obj, "package" if package(obj) else "ingredient")
        return standing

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

    def rest_pose(self, size: np.ndarray, support: str, name: str | None = None) -> pin.SE3:
        """Where a body of this size (named `name`, if it exists) rests in or on `support`:
        at the spot farthest from what already rests there, on top of any pile there."""
        xy = self.free_spot(support, size, name)
        return _centre(xy[0], xy[1], self.surface_at(support, xy, size, name), size)

    def surface_at(self, support: str, xy: np.ndarray, size: np.ndarray,
                   name: str | None = None) -> float:
        """The height a body of this size lands at over xy on `support`: the support's top,
        or the top of the food piled on it there (a blender holds one pile)."""
        pile = self.pile_top(support, xy, size, name)
        return pile.top if pile is not None else self.get(support).top

    def pile_top(self, support: str, xy: np.ndarray, size: np.ndarray,
                 name: str | None = None) -> Body | None:
        """The highest food in or on `support` that a body of this size over xy would
        land on, or None when it lands on the support itself."""
        if support == TABLE:
            return None
        half = np.asarray(size[:2]) / 2
        pile = [self.bodies[n] for n in self.dependents(support) if n != name
                and self.bodies[n].role in FOOD and name not in self.dependents(n)]
        under = [b for b in pile
                 if np.all(np.abs(b.pose.translation[:2] - xy) < b.size[:2] / 2 + half)]
        return max(under, key=lambda b: b.top, default=None)

    def free_spot(self, support: str, size: np.ndarray, name: str | None = None) -> np.ndarray:
        """The xy on `support` farthest from the other bodies resting on it: a grid of
        spots a body width plus a gap apart; on ties the lowest pile (a full bowl fills
        evenly), then nearest the centre, then nearest where the body is now (a pan goes
        to the burner on its side)."""
        base = self.get(support)
        centre = base.pose.translation[:2]
        if base.role == TABLE:
            return np.asarray(self.get(name).pose.translation[:2] if name in self.bodies
                              else centre)
        others = [b.pose.translation[:2] for b in self.bodies.values()
                  if b.support == support and b.name != name]
        food = name not in self.bodies or self.bodies[name].role in FOOD
        spots = _grid(centre, base.size[:2], np.asarray(size[:2]), FOOD_GAP if food else SPOT_GAP)
        clearance = [min((np.linalg.norm(spot - o) for o in others), default=1.0)
                     for spot in spots]
        here = self.bodies[name].pose.translation[:2] if name in self.bodies else centre
        height = [self.surface_at(support, spot, size, name) for spot in spots]
        best = max(range(len(spots)),
                   key=lambda k: (round(clearance[k], 4), -round(height[k], 4),
                                  -round(np.linalg.norm(spots[k] - centre), 4),
                                  -np.linalg.norm(spots[k] - here)))
        return spots[best]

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
        """Put a body upright at rest in or on `support`, on top of the food piled at its
        spot there (it rests on that food, as a placed body would, and moves with it)."""
        body = self.get(name)
        pose = self.rest_pose(body.size, support, name)
        pile = self.pile_top(support, pose.translation[:2], body.size, name)
        self.move(name, pose)
        body.support, body.relation = (pile.name if pile else support), relation

    def merge(self, product: str, vessel: str) -> None:
        """The food resting in `vessel` becomes `product`: those bodies leave every check
        (parked far away, resting on the product) and the product takes the spot nearest
        the centre, so food put in later gets a spot clear of it for the fingers."""
        for body in list(self.bodies.values()):
            if body.support == vessel and body.role in FOOD and body.name != product:
                for name in [body.name, *self.dependents(body.name)]:
                    self._set_pose(self.bodies[name], pin.SE3(np.eye(3), PARKED.copy()))
                    self.bodies[name].role = MERGED
                body.support, body.relation = product, "in"
        self.move(product, self.rest_pose(self.get(product).size, vessel, product))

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
        if not base.covers(xy, tolerance):
            return False
        return (base.bottom - tolerance <= body.bottom <= base.top + tolerance
                or self.piled_on(body, target))

    def piled_on(self, body: Body, target: str) -> bool:
        """Whether `body` lies on a pile of food that stands in or on `target`, or that
        holds `target` (cheese on the butter spread on the bread is on the bread)."""
        support = body.support
        while support is not None and support in self.bodies \
                and self.bodies[support].role in FOOD:
            if support == target:
                return True
            support = self.bodies[support].support
        return support == target and body.support != target

    def contents_top(self, name: str) -> float:
        """The top of a body or of the highest food piled in or on it."""
        return max([self.get(name).top, *(self.bodies[n].top for n in self.dependents(name)
                                          if self.bodies[n].role in FOOD)])

    def highest_top(self, exclude: set[str]) -> float:
        return max(b.top for b in self.bodies.values() if b.name not in exclude)

    # -- undo -----------------------------------------------------------------------------
    def save(self) -> SceneState:
        return SceneState({n: b.pose.copy() for n, b in self.bodies.items()},
                          {n: (b.support, b.relation) for n, b in self.bodies.items()},
                          {n: b.state for n, b in self.bodies.items()}, tuple(self.bodies),
                          {n: b.role for n, b in self.bodies.items()})

    def restore(self, saved: SceneState) -> None:
        for name in [n for n in self.bodies if n not in saved.names]:
            self._hide(name)
        for name in saved.names:
            body = self.bodies[name]
            self._set_pose(body, saved.poses[name])
            body.support, body.relation = saved.supports[name]
            body.state = saved.states[name]
            body.role = saved.roles[name]

    def _hide(self, name: str) -> None:
        """Bodies made by an undone step leave the scene (the coal world keeps them far)."""
        body = self.bodies.pop(name)
        self.by_uid.pop(body.uid, None)
        p.removeBody(body.uid, physicsClientId=self.client)
        self.world.retire(name)


def _grid(centre: np.ndarray, area: np.ndarray, size: np.ndarray,
          gap: float) -> list[np.ndarray]:
    """Spots for bodies of `size`, `gap` apart, within a footprint `area` around `centre`."""
    step = float(size.max()) + gap
    axes = []
    for extent, width in zip(area, size, strict=True):
        count = max(1, int((extent - width) / step + 1e-9) + 1)
        axes.append((np.arange(count) - (count - 1) / 2) * step)
    return [centre + np.array([dx, dy]) for dx in axes[0] for dy in axes[1]]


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


def with_object(kitchen: Kitchen, name: str, **changes: Any) -> Kitchen:
    """A copy of `kitchen` with one object's fields changed (tests move objects out of reach)."""
    objects = tuple(replace(o, **changes) if o.name == name else o for o in kitchen.objects)
    return replace(kitchen, objects=objects)


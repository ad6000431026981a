"""One motion primitive per robot skill: Cartesian TCP waypoints and gripper commands.

A primitive is planned from what the step claims (the object is at its source), not from
where the object really is, so a wrong claim shows up in execution: the gripper closes on
nothing, or pours from a container that does not hold the object, and the effect check
fails. Grasps are predefined: a top grasp across the narrow side of small bodies, a rim
grasp on the edge nearest the robot for wide ones, and a side grasp for food with more food
piled on it (the bread under a sandwich), whose pile the palm of a top grasp would crush.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from verify.motion.robot import FINGERTIP_BELOW_TCP
from verify.motion.scene import FOOD, TABLE, Body, Scene

GRIPPER_SPAN = 0.075       # widest body the open 2F-85 closes across, with margin
APPROACH = 0.10            # pre-grasp and retreat distance from the grasp, along the tool
CLEARANCE = 0.05           # transit margin above the highest body
# Side grasp: the tool pitched this far below horizontal, pointing away from the base, so
# the palm stays beside the pile and the wrist above the neighbouring flat tools (measured
# on the club sandwich's bread: 0.3 to 0.5 rad put the gripper against the table or the
# peeler and fork; 0.8 and more put the knuckles of a centred grasp into the layer above).
SIDE_PITCH = 0.7
SIDE_BACK = 0.01           # the pads close on the body's near half: knuckles clear the pile
SIDE_LIFT = 0.025          # TCP above the body's bottom: the tilted fingertips clear its support
# Tilts (radians about the finger axis) tried in turn: the other way round, or less, where
# the wrist cannot tip the full angle toward the base over a far or high target.
POUR_TILTS = (1.5, -1.5, 1.2, -1.2)
SHAKE_TILTS = (1.2, -1.2, 0.9, -0.9)
SCOOP_TILTS = (1.2, -1.2, 0.9, -0.9)


@dataclass(frozen=True)
class Move:
    label: str
    pose: pin.SE3
    touch: frozenset[str] = frozenset()   # bodies the robot may touch on the way


@dataclass(frozen=True)
class Tilt:
    """Tip the held thing about the finger axis, from where the TCP is, by the first of
    `angles` that has IK and a path; then shake it up and down by `shake` metres."""
    label: str
    angles: tuple[float, ...]
    touch: frozenset[str] = frozenset()
    shake: float = 0.0


@dataclass(frozen=True)
class Choice:
    """Ways to do the same thing (a blade held along the arm's swing, or turned radial),
    tried in turn: the first that finds IK and paths throughout is kept."""
    label: str
    options: tuple[tuple[Op, ...], ...]


@dataclass(frozen=True)
class Grasp:
    label: str
    body: str


@dataclass(frozen=True)
class Release:
    label: str


@dataclass(frozen=True)
class Take:
    """`body` moves onto the held tool if it lies on the surface under the tool."""
    label: str
    body: str


@dataclass(frozen=True)
class Empty:
    """`body` leaves the held thing for the surface below, if tilted at least min_tilt;
    onto food below only when `onto_food` (butter spread on bread), else into the vessel
    under the food."""
    label: str
    body: str
    min_tilt: float
    onto_food: bool = False


@dataclass(frozen=True)
class SetState:
    """Pressing a switch or lifting a lid: `body` takes `state` if the TCP reaches `point`."""
    label: str
    body: str
    state: str
    point: np.ndarray


@dataclass(frozen=True)
class Stir:
    """A mix: `product` appears in the vessel under the tool when it is new."""
    label: str
    product: str


Op = Move | Tilt | Choice | Grasp | Release | Take | Empty | SetState | Stir


def down(xyz: np.ndarray, yaw: float) -> pin.SE3:
    """A TCP pose pointing down, fingers closing along (cos yaw, sin yaw)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return pin.SE3(np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]]), np.asarray(xyz))


def raised(pose: pin.SE3, height: float) -> pin.SE3:
    return pin.SE3(pose.rotation, pose.translation + np.array([0.0, 0.0, height]))


def backed(pose: pin.SE3, distance: float) -> pin.SE3:
    """The pose moved `distance` back along the tool axis: the way into and out of a
    grasp (straight up for a tool pointing down)."""
    return pose * pin.SE3(np.eye(3), np.array([0.0, 0.0, -distance]))


def at(pose: pin.SE3, xyz: np.ndarray) -> pin.SE3:
    return pin.SE3(pose.rotation, np.asarray(xyz, dtype=float))


def tilted(pose: pin.SE3, angle: float) -> pin.SE3:
    """The pose rotated about its own finger axis (x): tips a held container."""
    return pose * pin.SE3(pin.utils.rotate("x", angle), np.zeros(3))


@dataclass(frozen=True)
class Hold:
    """How the gripper holds a body: the grasp pose where it was picked up, the TCP's
    height above the body's bottom, and the body's centre (xy) at the grasp. Carried
    elsewhere, the hold swings round the base axis with the arm, so the wrist keeps its
    posture relative to the arm (a pantry bottle grasped radially is still held radially
    over the pot)."""

    grasp: pin.SE3
    hang: float
    centre: np.ndarray
    radial: bool = False     # a tool: its long axis (across the fingers) points at the base
    aim: float = 0.0         # a radial tool turned this much more (pi/2: across the radius)
    symmetry: float = 0.0    # a body turn that maps its footprint onto itself (0: none kept)

    def tcp_at(self, xy: np.ndarray, z: float) -> pin.SE3:
        """The TCP at xy, height z, with the grasp swung toward xy (a tool turned radial,
        so its ends stay clear of the vessels beside the one it works in)."""
        if self.radial:
            fingers = float(np.arctan2(self.grasp.rotation[1, 0], self.grasp.rotation[0, 0]))
            turn = _azimuth(xy) + np.pi / 2 + self.aim - fingers
        else:
            turn = _azimuth(xy) - _azimuth(self.grasp.translation)
        return pin.SE3(_turn(turn) @ self.grasp.rotation, np.array([xy[0], xy[1], z]))

    def body_at(self, xy: np.ndarray, z: float) -> pin.SE3:
        """The TCP that puts the body's centre at xy, the TCP at height z. A body with a
        `symmetry` turns by a whole number of it, the nearest to the arm's swing, so its
        footprint lands aligned as it was (a pan set beside a pot does not clip it)."""
        swing = _azimuth(xy) - _azimuth(self.centre)
        if self.symmetry:
            swing = self.symmetry * round(swing / self.symmetry)
        turn = _turn(swing)
        offset = turn[:2, :2] @ (self.grasp.translation[:2] - self.centre)
        return pin.SE3(turn @ self.grasp.rotation,
                       np.array([xy[0] + offset[0], xy[1] + offset[1], z]))


def _azimuth(xy: np.ndarray) -> float:
    return float(np.arctan2(xy[1], xy[0]))


def _turn(angle: float) -> np.ndarray:
    return pin.utils.rotate("z", angle)


def pitched(xyz: np.ndarray, heading: np.ndarray, pitch: float) -> pin.SE3:
    """A TCP pose at xyz, the tool pointing along the horizontal unit vector `heading`
    and `pitch` below it, fingers closing horizontally across the heading."""
    axis = np.array([*(np.cos(pitch) * heading), -np.sin(pitch)])
    fingers = np.array([-heading[1], heading[0], 0.0])
    return pin.SE3(np.column_stack([fingers, np.cross(axis, fingers), axis]), np.asarray(xyz))


def side_grasp(pose: pin.SE3, size: np.ndarray) -> pin.SE3:
    """The tool pitched down toward the body from the base's side, fingers closing
    across it horizontally, below what is piled on it."""
    centre = pose.translation
    radial = centre[:2] / max(float(np.linalg.norm(centre[:2])), 1e-9)
    xy = centre[:2] - SIDE_BACK * radial
    z = max(float(centre[2]), float(centre[2] - size[2] / 2) + SIDE_LIFT)
    return pitched(np.array([xy[0], xy[1], z]), radial, SIDE_PITCH)


def grasp_pose(pose: pin.SE3, size: np.ndarray, piled: bool = False) -> pin.SE3:
    """Top grasp across the narrow side (radial for square bodies, so that neighbours in
    a pantry arc stay clear of the fingers), a side grasp under a pile, or a rim grasp on
    the edge nearest the base."""
    centre = pose.translation
    bottom, top = centre[2] - size[2] / 2, centre[2] + size[2] / 2
    z = max(top - 0.015, bottom + FINGERTIP_BELOW_TCP + 0.003)  # fingertips clear the table
    if min(size[0], size[1]) <= GRIPPER_SPAN:
        if piled:
            return side_grasp(pose, size)
        if max(size[0], size[1]) < 1.3 * min(size[0], size[1]):
            yaw = float(np.arctan2(centre[1], centre[0]))  # near-square: fingers radial
        else:
            yaw = 0.0 if size[0] <= size[1] else np.pi / 2
        return down(np.array([centre[0], centre[1], z]), yaw)
    edges = [(np.array([centre[0] + sx * (size[0] / 2 - 0.01), centre[1]]), 0.0)
             for sx in (-1, 1)]
    edges += [(np.array([centre[0], centre[1] + sy * (size[1] / 2 - 0.01)]), np.pi / 2)
              for sy in (-1, 1)]
    xy, yaw = min(edges, key=lambda e: np.linalg.norm(e[0]))
    return down(np.array([xy[0], xy[1], z]), yaw)


def footprint_symmetry(size: np.ndarray) -> float:
    """For a body grasped by its rim (wider than the gripper), the turn that maps its box
    footprint onto itself: a quarter turn for a square, a half turn otherwise; 0 for a
    body small enough that its turn does not matter to its neighbours."""
    if min(size[0], size[1]) <= GRIPPER_SPAN:
        return 0.0
    return np.pi / 2 if np.isclose(size[0], size[1]) else np.pi


@dataclass
class Planner:
    """Builds the ops of each skill for one scene (read only here)."""

    scene: Scene

    def transit(self, hang: float, exclude: set[str]) -> float:
        return self.scene.highest_top(exclude) + hang + CLEARANCE

    def pick(self, name: str, expected: pin.SE3, label: str) -> tuple[list[Op], Hold]:
        """Pre-grasp, grasp, close, lift: the ops and the hold."""
        body = self.scene.get(name)
        grasp = grasp_pose(expected, body.size, self._piled(name))
        hang = grasp.translation[2] - (expected.translation[2] - body.size[2] / 2)
        held = {name, *self.scene.dependents(name)}
        lift = self.transit(hang, held)
        touch = frozenset({*held, body.support or TABLE})
        ops: list[Op] = [Move("pre-grasp", backed(grasp, APPROACH)),
                         Move("grasp", grasp, frozenset(held)),
                         Grasp(label, name),
                         Move("lift", raised(grasp, lift - grasp.translation[2]), touch)]
        return ops, Hold(grasp, hang, expected.translation[:2].copy(),
                         symmetry=footprint_symmetry(body.size))

    def _piled(self, name: str) -> bool:
        """Whether `name` is food with food piled on it."""
        return self.scene.get(name).role in FOOD and self.scene.contents_top(name) > \
            self.scene.get(name).top + 1e-6

    def put(self, hold: Hold, name: str, xy: np.ndarray, surface: float,
            target: str) -> list[Op]:
        """Transfer the held body's centre over xy, lower it onto height `surface`,
        release, retreat."""
        held = {name, *self.scene.dependents(name)}
        high = self.transit(hold.hang, held)
        place = hold.body_at(xy, surface + hold.hang + 0.003)
        touch = frozenset({target, *held})
        return [Move("transfer", raised(place, high - place.translation[2])),
                Move("place", place, touch), Release("release"),
                Move("retreat", backed(place, APPROACH), touch)]

    def over(self, hold: Hold, target: Body, above: float) -> pin.SE3:
        """The TCP (a held vessel's rim) over the target's centre, the held body's bottom
        `above` the target's top or the food piled in it."""
        top = self.scene.contents_top(target.name)
        return hold.tcp_at(target.pose.translation[:2], top + hold.hang + above)

    def use_tool(self, tool: str, middle: list[Op]) -> list[Op]:
        """Grasp the tool, do `middle` with it, put it back where it was."""
        body = self.scene.get(tool)
        ops, hold = self.pick(tool, body.pose, "grasp tool")
        xy = body.pose.translation[:2]
        surface = body.pose.translation[2] - body.size[2] / 2
        return ops + middle + self.put(hold, tool, xy, surface, body.support or TABLE)

    def tool_hold(self, tool: str) -> Hold:
        """How the gripper will hold `tool` (picked where it lies)."""
        body = self.scene.get(tool)
        grasp = grasp_pose(body.pose, body.size)
        return Hold(grasp, grasp.translation[2] - body.bottom, body.pose.translation[:2].copy(),
                    radial=True)


def expected_pose(scene: Scene, name: str, source: str | None) -> pin.SE3:
    """Where the step says the object is: resting on its source, or where it is now."""
    body = scene.get(name)
    if source is None or source in (body.support, name) or scene.piled_on(body, source):
        return body.pose
    return scene.rest_pose(body.size, source, name)

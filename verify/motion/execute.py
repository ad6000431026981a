"""Running ops: IK per waypoint, a joint path per move, pybullet playback with contact checks.

Planning trusts coal; playback asks pybullet independently whether the robot or what it
holds touched anything besides the bodies the move may touch. Gripper and tool events
change the scene only by what the robot really reached: a grasp takes the body between the
fingers, a pour moves the object only if the container holds it and is tipped over the
surface below.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from verify.motion.bullet import p
from verify.motion.collision import CollisionWorld, Held
from verify.motion.ik import IKOptions, solve_ik
from verify.motion.paths import PathOptions, densify, plan_path
from verify.motion.primitives import (
    Choice,
    Empty,
    Grasp,
    Move,
    Op,
    Release,
    SetState,
    Stir,
    Take,
    Tilt,
    raised,
    tilted,
)
from verify.motion.robot import BulletRobot, PinRobot
from verify.motion.scene import MERGED, Scene, SceneState
from verify.motion.step import COLLISION, NO_IK, NO_PATH, Failure

CONTACT_DEPTH = 0.003     # pybullet penetration (m) that counts as a collision
PLAYBACK_STRIDE = 2       # check contacts at every n-th configuration of a path
GRASP_REACH = 0.025       # how far from the TCP a body may be and still be grasped
PRESS_REACH = 0.03
LINEAR_MOVE = 0.3         # moves up to this long (m) go in a Cartesian straight line
LINEAR_STEP = 0.03


@dataclass
class Executor:
    robot: PinRobot
    world: CollisionWorld
    scene: Scene
    bullet: BulletRobot
    ik: IKOptions
    paths: PathOptions
    q: np.ndarray
    subject: str = ""          # the step's object, named in IK failures

    # -- moves ----------------------------------------------------------------------------
    def run(self, ops: list[Op]) -> Failure | None:
        for op in ops:
            if isinstance(op, Move):
                failure = self._move(op)
            elif isinstance(op, Tilt):
                failure = self._tilt(op)
            elif isinstance(op, Choice):
                failure = self._choose(op)
            else:
                failure = self._event(op)
            if failure is not None:
                return failure
        return None

    def _valid(self, touch: frozenset[str]) -> Callable[[np.ndarray], bool]:
        return lambda q: self.world.first_collision(q, touch) is None

    def _move(self, move: Move) -> Failure | None:
        valid = self._valid(move.touch)
        goal = solve_ik(self.robot, move.pose, self.q, valid, self.ik)
        if goal is None:
            return Failure(NO_IK, f"no IK solution for {move.label} of {self.subject}")
        path = self._linear(move.pose, valid)
        if path is None:
            path = plan_path(self.q, goal, valid, self.robot.lower, self.robot.upper,
                             self.paths)
        if path is None:
            return Failure(NO_PATH, self._no_path_reason(move))
        failure = self._play(path, move.touch)
        self.q = path[-1]
        return failure

    def _no_path_reason(self, move: Move) -> str:
        """Why the planner found nothing: the move starts touching a body it may not
        touch (the previous move left it there), or none was found within the bound."""
        hit = self.world.first_collision(self.q, move.touch)
        where = f"{move.label} of {self.subject}"
        if hit is not None:
            return f"no path for {where}: it starts touching {hit}"
        return f"no path in time for {where}"

    def save(self) -> tuple[SceneState, np.ndarray, Held | None]:
        return self.scene.save(), self.q.copy(), self.world.held

    def restore(self, saved: tuple[SceneState, np.ndarray, Held | None]) -> None:
        scene, self.q, self.world.held = saved
        self.scene.restore(scene)
        self.bullet.set_configuration(self.q)

    def _choose(self, choice: Choice) -> Failure | None:
        """Run the options in turn until one runs through; one that stopped for want of IK
        or a path is undone first. The first option's failure is the one reported."""
        saved = self.save()
        first: Failure | None = None
        for ops in choice.options:
            failure = self.run(list(ops))
            if failure is None:
                return None
            first = first or failure
            self.restore(saved)
            if failure.kind not in (NO_IK, NO_PATH):
                return failure
        return first

    def _tilt(self, tilt: Tilt) -> Failure | None:
        """Try each tilt angle in turn; a move that found no IK or path changed nothing, so
        the next angle starts from the same place."""
        start = self.robot.tcp_pose(self.q)
        failure: Failure | None = None
        for angle in tilt.angles:
            tip = tilted(start, angle)
            failure = self._move(Move(tilt.label, tip, tilt.touch))
            if failure is None:
                break
            if failure.kind not in (NO_IK, NO_PATH):
                return failure
        if failure is not None or not tilt.shake:
            return failure
        return self.run([Move("shake", raised(tip, tilt.shake), tilt.touch),
                         Move("shake", tip, tilt.touch)])

    def _linear(self, pose: pin.SE3, valid: Callable[[np.ndarray], bool]) -> list[np.ndarray] | None:
        """A short or vertical move as a Cartesian straight line (IK every few cm from the
        last solution), so approaches and lifts near a surface slide along it instead of
        leaving RRTConnect a narrow passage (a spoon lifted off the table to above a full
        blender is a long way straight up); None when the move is long and sideways, or
        this fails."""
        start = self.robot.tcp_pose(self.q)
        shift = pose.translation - start.translation
        length = float(np.linalg.norm(shift))
        if length > LINEAR_MOVE and float(np.linalg.norm(shift[:2])) > LINEAR_STEP:
            return None
        count = max(1, int(np.ceil(length / LINEAR_STEP)))
        configs = [self.q]
        along = replace(self.ik, limit_margin=0.0)   # continuity first along the line
        for t in np.linspace(0.0, 1.0, count + 1)[1:]:
            q = solve_ik(self.robot, pin.SE3.Interpolate(start, pose, float(t)), configs[-1], None,
                         along)
            if q is None or np.linalg.norm(q - configs[-1]) > 0.5:
                return None
            configs.append(q)
        path = densify(configs, self.paths.joint_step)
        return path if all(valid(c) for c in path[1:]) else None

    def _play(self, path: list[np.ndarray], touch: frozenset[str]) -> Failure | None:
        """Play the path back in pybullet, carrying the held body; the first bad contact."""
        for index in range(PLAYBACK_STRIDE, len(path) + PLAYBACK_STRIDE - 1, PLAYBACK_STRIDE):
            q = path[min(index, len(path) - 1)]
            self.bullet.set_configuration(q)
            self._carry(q)
            hit = self._contact(touch)
            if hit is not None:
                return Failure(COLLISION, f"collision during execution with {hit}")
        return None

    def _carry(self, q: np.ndarray) -> None:
        held = self.world.held
        if held is not None:
            self.scene.move(held.name, self.robot.tcp_pose(q) * held.tcp_to_body)

    def _contact(self, touch: frozenset[str]) -> str | None:
        client = self.scene.client
        p.performCollisionDetection(physicsClientId=client)
        allowed = set(touch)
        movers = list(self.bullet.bodies())
        if self.world.held is not None:
            carried = [self.world.held.name, *self.scene.dependents(self.world.held.name)]
            allowed.update(carried)
            movers.append(self.scene.bodies[self.world.held.name].uid)
        robot = set(self.bullet.bodies())
        for mover in movers:
            for point in p.getContactPoints(bodyA=mover, physicsClientId=client):
                other = point[2]
                name = self.scene.by_uid.get(other)
                if other in robot or name is None or name in allowed:
                    continue
                if mover == self.bullet.arm and point[3] < self.bullet.joints[0]:
                    continue  # the fixed base stands on the table
                if point[8] < -CONTACT_DEPTH:
                    return name
        return None

    # -- events ---------------------------------------------------------------------------
    def _event(self, op: Op) -> Failure | None:
        tcp = self.robot.tcp_pose(self.q)
        if isinstance(op, Grasp):
            self._grasp(op.body, tcp)
        elif isinstance(op, Release):
            self._release()
        elif isinstance(op, Take):
            self._take(op.body)
        elif isinstance(op, Empty):
            self._empty(op.body, op.min_tilt, tcp, op.onto_food)
        elif isinstance(op, SetState):
            if np.linalg.norm(tcp.translation[:2] - op.point[:2]) < PRESS_REACH:
                self.scene.get(op.body).state = op.state
        elif isinstance(op, Stir):
            self._stir(op.product)
        return None

    def _grasp(self, name: str, tcp: pin.SE3) -> None:
        """Hold `name` if it is really between the fingers."""
        body = self.scene.bodies.get(name)
        if body is None or not body.covers(tcp.translation, GRASP_REACH):
            return
        if not body.bottom - GRASP_REACH <= tcp.translation[2] <= body.top + GRASP_REACH:
            return
        self.world.held = Held(name, tcp.inverse() * body.pose,
                               frozenset(self.scene.dependents(name)))
        body.support, body.relation = None, None

    def _release(self) -> None:
        held = self.world.held
        if held is None:
            return
        self.world.held = None
        self._drop(held.name)

    def _drop(self, name: str) -> None:
        """Let a body fall upright onto whatever lies below its centre."""
        body = self.scene.get(name)
        exclude = {name, *self.scene.dependents(name)}
        surface = self.scene.surface_below(body.pose.translation, exclude, body.bottom + 0.01)
        xyz = body.pose.translation.copy()
        xyz[2] = self.scene.get(surface).top + body.size[2] / 2 if surface != "table" \
            else body.size[2] / 2
        self.scene.move(name, pin.SE3(np.eye(3), xyz))
        support = self.scene.get(surface)
        body.support = surface
        body.relation = "on" if support.role in ("table", "ingredient", "appliance") else "in"

    def _tool_surface(self) -> str | None:
        held = self.world.held
        if held is None:
            return None
        tool = self.scene.get(held.name)
        exclude = {held.name, *self.scene.dependents(held.name)}
        return self.scene.surface_below(tool.pose.translation, exclude, tool.bottom + 0.02,
                                        vessels_only=True)

    def _take(self, name: str) -> None:
        """The held tool picks up `name` when it lies in the body under the tool."""
        body = self.scene.bodies.get(name)
        surface = self._tool_surface()
        held = self.world.held
        if body is None or surface is None or held is None or body.support != surface:
            return
        tool = self.scene.get(held.name)
        self.scene.move(name, pin.SE3(np.eye(3), tool.pose.translation
                                      + [0.0, 0.0, (tool.size[2] + body.size[2]) / 2]))
        body.support, body.relation = tool.name, "on"
        self._refresh_carried()

    def _refresh_carried(self) -> None:
        held = self.world.held
        if held is not None:
            self.world.held = replace(held, carried=frozenset(self.scene.dependents(held.name)))

    def _empty(self, name: str, min_tilt: float, tcp: pin.SE3, onto_food: bool) -> None:
        """`name` leaves the held body for the surface under the TCP when tipped enough."""
        held = self.world.held
        body = self.scene.bodies.get(name)
        if held is None or body is None or body.role == MERGED \
                or name not in self.scene.dependents(held.name):
            return
        vessel = self.scene.get(held.name)
        tilt = float(np.arccos(np.clip(vessel.pose.rotation[2, 2], -1.0, 1.0)))
        if tilt < min_tilt:
            return
        exclude = {held.name, *self.scene.dependents(held.name)}
        surface = self.scene.surface_below(tcp.translation, exclude, tcp.translation[2],
                                           vessels_only=not onto_food)
        self.scene.settle(name, surface, "on" if onto_food else "in")
        self._refresh_carried()

    def _stir(self, product: str) -> None:
        """A new product appears in the vessel under the tool, made of what was in it."""
        surface = self._tool_surface()
        if product not in self.scene.bodies and surface is not None:
            self.scene.create(product, "product", surface, "in")
            self.scene.merge(product, surface)

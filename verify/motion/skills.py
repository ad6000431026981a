"""The ten skills as motion primitives, and the effect each must leave in the scene.

A skill is a list of phases; each phase builds its ops from the scene as the previous
phase left it (a pan carried to the stove has a new pose when the heat phase presses the
switch).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pinocchio as pin

from domains.errors import UnknownNameError
from domains.kinds import APPLIANCE, HEAT_SOURCE_FOR_CATEGORY, SKILL_TOOL_CATEGORIES, TOOL
from verify.motion.primitives import (
    APPROACH,
    POUR_TILTS,
    SCOOP_TILTS,
    SHAKE_TILTS,
    SIDE_PITCH,
    Choice,
    Empty,
    Move,
    Op,
    Planner,
    SetState,
    Stir,
    Take,
    Tilt,
    at,
    backed,
    down,
    expected_pose,
    pitched,
    raised,
)
from verify.motion.robot import FINGERTIP_BELOW_TCP
from verify.motion.scene import FOOD, Scene
from verify.motion.step import EFFECT, Failure, MotionStep

Phase = Callable[[], list[Op]]
FRONT_SWITCH = ("blender",)   # appliance categories with the switch on the front face
FRONT_SWITCH_HEIGHT = 0.05    # above the appliance's bottom: the tilted fingers clear the table
PRESS_DEPTH = 0.005           # how far the fingertips push into a front switch


def _around(plan: Planner, *names: str) -> frozenset[str]:
    """The named bodies and everything resting in or on them: what a tool may touch there."""
    return frozenset(n for name in names if name for n in (name, *plan.scene.dependents(name))
                     if n in plan.scene.bodies or n == name)


def default_tool(scene: Scene, skill: str) -> str | None:
    for category in SKILL_TOOL_CATEGORIES.get(skill, ()):
        for obj in scene.kitchen.objects:
            if obj.kind == TOOL and obj.category == category and obj.name in scene.bodies:
                return obj.name
    return None


def _tool(plan: Planner, step: MotionStep, skill: str) -> str:
    """The step's tool, else the scene's first tool of a category that does `skill`."""
    tool = step.tool or default_tool(plan.scene, skill)
    if tool is None:
        raise UnknownNameError(f"no tool in the scene to {skill} with")
    return tool


def pick_and_place(plan: Planner, step: MotionStep, shake: bool = False) -> list[Op]:
    """Pick the object, put it on a free spot of the target (shaking it over the target
    first for a pinch sprinkled from a board)."""
    ops, hold = plan.pick(step.object, expected_pose(plan.scene, step.object, step.source),
                          "grasp")
    scene = plan.scene
    size = scene.get(step.object).size
    spot = scene.free_spot(step.target, size, step.object)
    surface = scene.surface_at(step.target, spot, size, step.object)
    put = plan.put(hold, step.object, spot, surface, step.target)
    if shake:
        place = put[1]
        assert isinstance(place, Move)  # put is transfer, place, release, retreat
        over = raised(place.pose, 0.06)
        ops += [put[0], Move("over target", over), Move("shake", raised(over, 0.02)),
                Move("shake", over)]
    return ops + put


def _is_food(plan: Planner, name: str) -> bool:
    return plan.scene.get(name).role in FOOD


def _category(plan: Planner, name: str) -> str:
    """A kitchen object's category; "" for anything else (a package, food)."""
    return next((o.category for o in plan.scene.kitchen.objects if o.name == name), "")


def _pourable(plan: Planner, container: str) -> bool:
    """A container the gripper can tip: not a work surface (a board, a plate), nor food."""
    body = plan.scene.get(container)
    return body.role in ("container", "package") \
        and _category(plan, container) not in ("board", "plate")


def _container_of(plan: Planner, step: MotionStep) -> str:
    return step.source or plan.scene.get(step.object).support or step.object


def _clear_of_drop(plan: Planner, name: str, margin: float) -> float:
    """How high to hold a vessel or spoon over the target so that it is still clear once
    `name` lands there: the margin plus the food piled on `name`, which lands with it
    (chives sprinkled on the egg scooped onto bread)."""
    return margin + plan.scene.contents_top(name) - plan.scene.get(name).top


def pour(plan: Planner, step: MotionStep, shake: bool = False) -> list[Op]:
    """Grasp the container, hold it over the target, tip it (shake it), put it back."""
    scene = plan.scene
    if not _pourable(plan, _container_of(plan, step)):
        return pick_and_place(plan, step, shake=True) if shake else \
            pick_and_place(plan, step)
    vessel = scene.get(_container_of(plan, step))
    home, home_support = vessel.pose.copy(), vessel.support or "table"
    ops, hold = plan.pick(vessel.name, home, "grasp container")
    over = plan.over(hold, scene.get(step.target),
                     _clear_of_drop(plan, step.object, 0.08 if shake else 0.06))
    touch = _around(plan, step.target, step.object)
    ops += [Move("over target", over),
            Tilt("tilt", SHAKE_TILTS if shake else POUR_TILTS, touch, 0.02 if shake else 0.0),
            Empty("pour", step.object, 0.8 if shake else 1.0, _is_food(plan, step.target)),
            Move("untilt", over, touch)]
    return ops + plan.put(hold, vessel.name, home.translation[:2],
                          home.translation[2] - vessel.size[2] / 2, home_support)


def _tool_over(plan: Planner, tool: str, body_name: str, above: float,
               over_contents: bool = False) -> pin.SE3:
    """The TCP with the held tool's bottom `above` the body's top (or above the food
    piled in it, for a move that must pass over the contents)."""
    hold = plan.tool_hold(tool)
    body = plan.scene.get(body_name)
    top = plan.scene.contents_top(body_name) if over_contents else body.top
    return hold.tcp_at(body.pose.translation[:2], top + hold.hang + above)


def _clear_above(plan: Planner, pose: pin.SE3, name: str) -> pin.SE3:
    """`pose` raised by the approach height over the food piled in `name`."""
    return raised(pose, APPROACH + plan.scene.contents_top(name) - plan.scene.get(name).top)


def scoop(plan: Planner, step: MotionStep) -> list[Op]:
    tool = _tool(plan, step, "scoop")
    source = _container_of(plan, step)
    dip = _tool_over(plan, tool, source, 0.01)
    over = _tool_over(plan, tool, step.target, _clear_of_drop(plan, step.object, 0.06),
                      over_contents=True)
    middle: list[Op] = [Move("over source", _clear_above(plan, dip, source)),
                        Move("dip", dip, _around(plan, source, step.object)),
                        Take("scoop", step.object),
                        Move("lift", _clear_above(plan, dip, source),
                             _around(plan, source, step.object)),
                        Move("over target", over),
                        Tilt("tilt", SCOOP_TILTS, _around(plan, step.target)),
                        Empty("tip", step.object, 0.8, _is_food(plan, step.target)),
                        Move("untilt", over, _around(plan, step.target, step.object))]
    return plan.use_tool(tool, middle)


def _strokes(pose: pin.SE3, touch: frozenset[str], reach: float, count: int = 2) -> list[Op]:
    """Back-and-forth strokes `reach` either side along x, ending over the centre, so
    what the tool leaves lands on the target and not beside it."""
    ops: list[Op] = []
    for k in range(count):
        shift = reach if k % 2 == 0 else -reach
        ops.append(Move("stroke", at(pose, pose.translation + [shift, 0.0, 0.0]), touch))
    return ops + [Move("stroke", pose, touch)]


def _stroke_reach(plan: Planner, target: str) -> float:
    """How far a stroke may go from the target's centre and stay over it."""
    return float(min(0.03, max(0.005, plan.scene.get(target).size[0] / 2 - 0.005)))


def spread(plan: Planner, step: MotionStep) -> list[Op]:
    tool = _tool(plan, step, "spread")
    source = _container_of(plan, step)
    dip = _tool_over(plan, tool, source, 0.01)
    onto = _tool_over(plan, tool, step.target, 0.01)
    touch = _around(plan, step.target, step.object)
    middle: list[Op] = [Move("over source", raised(dip, APPROACH)),
                        Move("dip", dip, _around(plan, source, step.object)),
                        Take("load knife", step.object),
                        Move("lift", raised(dip, APPROACH), _around(plan, source, step.object)),
                        Move("over target", raised(onto, APPROACH)), Move("lower", onto, touch),
                        *_strokes(onto, touch, _stroke_reach(plan, step.target)),
                        Empty("spread", step.object, 0.0, _is_food(plan, step.target)),
                        Move("lift", raised(onto, APPROACH), touch)]
    return plan.use_tool(tool, middle)


def _cut_strokes(plan: Planner, step: MotionStep, tool: str, radial: bool,
                 aim: float) -> tuple[Op, ...]:
    hold = replace(plan.tool_hold(tool), radial=radial, aim=aim)
    food = expected_pose(plan.scene, step.object, step.source)
    top = food.translation[2] + plan.scene.get(step.object).size[2] / 2
    blade = hold.tcp_at(food.translation[:2], top + hold.hang + 0.005)
    touch = _around(plan, step.object, step.target)
    stacked = plan.scene.contents_top(step.object) - plan.scene.get(step.object).top
    ops: list[Op] = [Move("over food", raised(blade, APPROACH + stacked))]  # over a sandwich
    for k in range(3):
        stroke = at(blade, blade.translation + [0.0, 0.015 * (k - 1), 0.0])
        ops += [Move("stroke", stroke, touch), Move("raise", raised(stroke, 0.03), touch)]
    return tuple(ops + [Move("lift", raised(blade, APPROACH + stacked), touch)])


def cut(plan: Planner, step: MotionStep) -> list[Op]:
    """Three strokes across the food: the blade as it swings with the arm, or, where
    that clips a neighbour of the board, turned to point at the base, across, or aslant."""
    tool = _tool(plan, step, "cut")
    options = tuple(_cut_strokes(plan, step, tool, radial, aim)
                    for radial, aim in ((False, 0.0), (True, 0.0), (True, np.pi / 2),
                                        (True, np.pi / 4), (True, -np.pi / 4)))
    return plan.use_tool(tool, [Choice("cut", options)])


def mix(plan: Planner, step: MotionStep) -> list[Op]:
    tool = _tool(plan, step, "mix")
    vessel = plan.scene.get(step.target)
    inside = _tool_over(plan, tool, step.target, 0.01)
    radius = min(0.03, float(vessel.size[:2].min()) / 4)
    touch = _around(plan, step.target, step.object)
    middle: list[Op] = [Move("over vessel", _clear_above(plan, inside, step.target)),
                        Move("into vessel", inside, touch)]
    for angle in np.linspace(0.0, 2 * np.pi, 7)[1:]:
        offset = radius * np.array([np.cos(angle) - 1.0, np.sin(angle), 0.0])
        middle.append(Move("stir", at(inside, inside.translation + offset), touch))
    middle += [Stir("stir", step.object),
               Move("out of vessel", _clear_above(plan, inside, step.target), touch)]
    return plan.use_tool(tool, middle)


def switch_point(plan: Planner, name: str) -> np.ndarray:
    """An appliance's switch: on its top, at the edge nearest the robot; on a blender, low
    on the face nearest the robot (its jar fills the top, and the food in it with it)."""
    body = plan.scene.get(name)
    centre = body.pose.translation
    front = _category(plan, name) in FRONT_SWITCH
    inset = body.size[:2] / 2 - (0.0 if front else 0.03)
    candidates = [centre[:2] + np.array([sx * inset[0], 0.0]) for sx in (-1, 1)]
    candidates += [centre[:2] + np.array([0.0, sy * inset[1]]) for sy in (-1, 1)]
    xy = min(candidates, key=np.linalg.norm)
    return np.array([xy[0], xy[1], body.bottom + FRONT_SWITCH_HEIGHT if front else body.top])


def _press_pose(plan: Planner, name: str, point: np.ndarray) -> pin.SE3:
    """On the top: pointing down, the open fingers lying along the edge. On the front:
    pitched down into the face, the fingertips pressing it."""
    inward = plan.scene.get(name).pose.translation[:2] - point[:2]
    if _category(plan, name) not in FRONT_SWITCH:
        return down(point + [0.0, 0.0, 0.01], float(np.arctan2(inward[1], inward[0])) + np.pi / 2)
    inward /= np.linalg.norm(inward)
    press = pitched(point, inward, SIDE_PITCH)
    return backed(press, FINGERTIP_BELOW_TCP - PRESS_DEPTH)


def switch(plan: Planner, name: str, state: str) -> list[Op]:
    """Press the switch, clear of what stands on the appliance."""
    point = switch_point(plan, name)
    press = _press_pose(plan, name, point)
    touch = frozenset({name})
    return [Move("over switch", backed(press, APPROACH)), Move("switch", press, touch),
            SetState("press", name, state, point),
            Move("release switch", backed(press, APPROACH), touch)]


def open_lid(plan: Planner, step: MotionStep) -> list[Op]:
    body = plan.scene.get(step.object)
    top = body.pose.translation + [0.0, 0.0, body.size[2] / 2]
    grip = down(top - [0.0, 0.0, min(0.01, body.size[2] / 3)], float(np.arctan2(top[1], top[0])))
    touch = frozenset({step.object})
    return [Move("over lid", raised(grip, APPROACH)), Move("lid", grip, touch),
            SetState("lift lid", step.object, step.relation, top),
            Move("lift lid", raised(grip, 0.05), touch), Move("retreat", raised(grip, APPROACH),
                                                               touch)]


def heat_source(plan: Planner, vessel: str) -> str | None:
    """The appliance that heats `vessel`: itself, the one it stands on, or one that fits."""
    scene = plan.scene
    body = scene.get(vessel)
    if body.role == APPLIANCE:
        return vessel
    if body.support and scene.get(body.support).role == APPLIANCE:
        return body.support
    wanted = HEAT_SOURCE_FOR_CATEGORY.get(_category(plan, vessel), "stove")
    sources = [o for o in scene.kitchen.objects if o.is_heat_source and o.name in scene.bodies]
    chosen = next((o for o in sources if o.category == wanted), sources[0] if sources else None)
    return chosen.name if chosen else None


def bring(plan: Planner, step: MotionStep) -> list[Op]:
    """Move the object into the target first: pour it out of a container, or carry it."""
    body = plan.scene.get(step.object)
    if plan.scene.rests(step.object, step.relation, step.target, 0.02):
        return []
    support = step.source or body.support
    if support and plan.scene.get(support).role in ("container", "package"):
        return pour(plan, MotionStep(("pour",), step.object, support, step.target, "in"))
    return pick_and_place(plan, step)


def heat_phases(plan: Planner, step: MotionStep) -> list[Phase]:
    def onto_source() -> list[Op]:
        source = heat_source(plan, step.target)
        vessel = plan.scene.get(step.target)
        if source is None or source == step.target or vessel.support == source:
            return []
        return pick_and_place(plan, MotionStep(("pick-and-place",), step.target, None, source,
                                               "on"))

    def turn_on() -> list[Op]:
        source = heat_source(plan, step.target)
        if source is None or plan.scene.get(source).state == "on":
            return []
        return switch(plan, source, "on")

    return [lambda: bring(plan, step), onto_source, turn_on]


def phases(plan: Planner, step: MotionStep) -> list[Phase]:
    """The phases of a step, skill after skill in the order of SKILLS."""
    table: dict[str, Callable[[], list[Phase]]] = {
        "pick-and-place": lambda: [lambda: pick_and_place(plan, step)],
        "pour": lambda: [lambda: pour(plan, step)],
        "sprinkle": lambda: [lambda: pour(plan, step, shake=True)],
        "scoop": lambda: [lambda: scoop(plan, step)],
        "spread": lambda: [lambda: spread(plan, step)],
        "cut": lambda: [lambda: cut(plan, step)],
        "mix": lambda: [lambda: mix(plan, step)],
        "heat": lambda: heat_phases(plan, step),
        "switch": lambda: [lambda: switch(plan, step.object, step.relation)],
        "open": lambda: [lambda: open_lid(plan, step)],
    }
    order = ("pour", "sprinkle", "scoop", "pick-and-place", "spread", "cut", "heat", "mix",
             "switch", "open")
    return [phase for skill in order if skill in step.skills for phase in table[skill]()]


def effect_failure(scene: Scene, step: MotionStep, tolerance: float) -> Failure | None:
    """None when the scene shows the step's effect; else why not."""
    def fail(what: str, relation: str, target: str) -> Failure:
        return Failure(EFFECT, f"effect not reached: {what} not {relation} {target}".rstrip())

    if "switch" in step.skills or "open" in step.skills:
        if scene.get(step.object).state != step.relation:
            return fail(step.object, step.relation, "")
        return None
    if step.object not in scene.bodies or not scene.rests(step.object, step.relation,
                                                          step.target, tolerance):
        return fail(step.object, step.relation, step.target)
    if "heat" in step.skills:
        source = heat_source(Planner(scene), step.target)
        if source is None or scene.get(source).state != "on":
            return fail(step.target, "on", source or "a heat source")
        if source != step.target and not scene.rests(step.target, "on", source, tolerance):
            return fail(step.target, "on", source)
    return None

"""A recipe written back as step lines: the inverse of `domains.cooking.lift`.

The lines are read off the recipe's own derivation (`domains.foon.subgoals`): each subgoal
becomes the line a cook would write for it, in the words of the unit it came from ("slice
| bread | on | cutting board", "turn on | stove | on | stove"), and a subgoal that makes a
product names what it is made of ("mix | flour, sugar, egg | in | mixing bowl => batter").
A work step on several things of one unit is one line ("boil | water, salt | in | pot").
Converters are shown such lines as worked examples; lifting them again gives back the
recipe's gold subgoals (`tests/test_lift.py` measures how closely).
"""

from __future__ import annotations

from domains.core import Subgoal
from domains.foon.implicit import implicit_steps, misplaced_inputs
from domains.foon.model import FunctionalUnit
from domains.foon.reading import Reading
from domains.foon.rules import unit_subgoals
from domains.foon.scene import Scene, initial_scene
from domains.motions import read_motion, unit_skills
from domains.recipe import Recipe
from domains.skills import MOVING_SKILLS
from domains.steps import StepLine, normal_name

# The words for a skill when no unit's motion says it.
SKILL_VERBS = {"pick-and-place": "pick-and-place", "pour": "pour", "scoop": "scoop",
               "sprinkle": "sprinkle", "mix": "mix", "cut": "cut", "spread": "spread",
               "heat": "heat", "open": "open"}


def steps_of(recipe: Recipe) -> tuple[StepLine, ...]:
    """`recipe`'s method as step lines, in the order of its gold subgoals."""
    reading = recipe.reading
    scene = initial_scene(reading)
    lines: list[StepLine] = []
    for index, unit in enumerate(reading.subgraph.units):
        skills = unit_skills(unit, f"{reading.name}, unit {index + 1}")
        unit_lines: list[StepLine] = []
        for subgoal in misplaced_inputs(unit, reading.kinds, scene):
            unit_lines.append(_line(subgoal, None, reading, scene))
        for subgoal in unit_subgoals(unit, skills, reading.kinds, scene.where):
            if scene.already(subgoal):
                continue
            for implicit in implicit_steps(subgoal, unit, reading.kinds, scene):
                unit_lines.append(_line(implicit, None, reading, scene))
                scene.apply(implicit)
            _append(unit_lines, _line(subgoal, unit, reading, scene))
            scene.apply(subgoal)
        lines += unit_lines
    return tuple(lines)


def _verb(subgoal: Subgoal, unit: FunctionalUnit | None) -> str:
    """The unit's own motion where it means the subgoal's skills, else the skill's word."""
    if unit is not None:
        motion = normal_name(unit.motion_name)
        reading = read_motion(motion)
        if reading is not None and set(reading.skills) == set(subgoal.actions):
            return motion
        if reading is not None and "add" == motion:
            return motion
    if "switch" in subgoal.actions:
        return "turn off" if subgoal.relation == "off" else "turn on"
    if "open" in subgoal.actions:
        return "close" if subgoal.relation == "closed" else "open"
    return SKILL_VERBS.get(subgoal.actions[0], subgoal.actions[0])


def _line(subgoal: Subgoal, unit: FunctionalUnit | None, reading: Reading, scene: Scene) -> StepLine:
    verb = _verb(subgoal, unit)
    thing = subgoal.object
    if "switch" in subgoal.actions:
        if (subgoal.relation == "off") != ("off" in verb.split()):
            verb = "turn off" if subgoal.relation == "off" else "turn on"
        return StepLine(verb, (thing,), "on", thing)
    if "open" in subgoal.actions:
        return StepLine(verb, _held(thing, unit, reading) or (thing,), "in", thing)
    if thing in scene.components and thing not in scene.made:
        made = {c for product in scene.made for c in scene.components[product]}
        parts = tuple(c for c in _ordered(scene.components[thing], unit) if c not in made)
        return StepLine(verb, parts or (thing,), subgoal.relation, subgoal.target, thing)
    return StepLine(verb, (thing,), subgoal.relation, subgoal.target)


def _held(container: str, unit: FunctionalUnit | None, reading: Reading) -> tuple[str, ...]:
    """The food a container holds as the unit shows it (FOON names every package of one
    kind alike, so the scene's places cannot tell two jars apart)."""
    for node in unit.inputs if unit is not None else ():
        if node.label == container:
            return tuple(c for c in node.contents if reading.kinds.is_item(c))
    return ()


def _ordered(parts: frozenset[str], unit: FunctionalUnit | None) -> list[str]:
    """A product's parts in the order its unit names them."""
    order: list[str] = []
    for node in unit.inputs if unit is not None else ():
        for label in (node.label, *node.contents):
            if label in parts and label not in order:
                order.append(label)
    return order + sorted(parts - set(order))


def _append(lines: list[StepLine], line: StepLine) -> None:
    """A line joins the one before when both work things in one place with one verb
    (the pot's water and salt boiled together); a product placed into being joins the
    move that made it (the patty laid on the bun => hamburger)."""
    if lines:
        last = lines[-1]
        reading = read_motion(line.verb)
        skills = set(reading.skills) if reading is not None else set()
        same = (last.verb, last.relation, last.target) == (line.verb, line.relation, line.target)
        if same and not line.product and not last.product and not skills & MOVING_SKILLS \
                and skills:
            lines[-1] = StepLine(last.verb, last.objects + line.objects, last.relation,
                                 last.target)
            return
        if line.product and skills <= MOVING_SKILLS and not last.product \
                and set(last.objects) <= set(line.objects):
            lines[-1] = StepLine(last.verb, last.objects, last.relation, last.target,
                                 line.product)
            return
    lines.append(line)

"""From a recipe's functional units to its ordered subgoal sequence: the gold plan.

Each unit becomes its subgoals by the first rule that applies (`domains.foon.rules`), and
the steps a cook takes without annotating them come before them (`domains.foon.implicit`),
over a simulated kitchen (`domains.foon.scene`), so that the sequence reaches every state
the subgraph shows. A switch to the setting an appliance already has is no step.
"""

from __future__ import annotations

from domains.core import Subgoal
from domains.foon.implicit import implicit_steps, misplaced_inputs
from domains.foon.reading import Reading
from domains.foon.rules import unit_subgoals
from domains.foon.scene import initial_scene
from domains.motions import unit_skills


def derive_subgoals(reading: Reading) -> list[Subgoal]:
    """The recipe's gold subgoal sequence. The project's own recipes need no implicit
    step. Raises UnsupportedMotionError for a motion that no skill covers, naming the
    recipe."""
    return [subgoal for subgoal, _ in derive_annotated_subgoals(reading)]


def derive_annotated_subgoals(reading: Reading) -> list[tuple[Subgoal, bool]]:
    """Like `derive_subgoals`, each subgoal paired with whether it is implicit: a step
    FOON leaves unsaid that the robot must still take."""
    kinds = reading.kinds
    scene = initial_scene(reading)
    subgoals: list[tuple[Subgoal, bool]] = []

    def add(subgoal: Subgoal, implicit: bool) -> None:
        subgoals.append((subgoal, implicit))
        scene.apply(subgoal)

    for index, unit in enumerate(reading.subgraph.units):
        skills = unit_skills(unit, f"{reading.name}, unit {index + 1}")
        for subgoal in misplaced_inputs(unit, kinds, scene):
            add(subgoal, True)
        for subgoal in unit_subgoals(unit, skills, kinds, scene.where):
            if scene.already(subgoal):
                continue
            for implicit in implicit_steps(subgoal, unit, kinds, scene):
                add(implicit, True)
            add(subgoal, False)
    return subgoals

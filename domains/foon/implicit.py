"""The steps a cook takes that FOON leaves unannotated, added before a unit's subgoal so
that the sequence reaches every state the subgraph shows: an ingredient is first moved
where a unit finds it, a product's components gathered where it is made, a thing put where
it is cut, a closed container opened before anything is poured out of it, a vessel put on
a heat source and the source switched on before heating."""

from __future__ import annotations

from domains.core import Subgoal
from domains.foon.model import FunctionalUnit
from domains.foon.scene import Scene
from domains.kinds import Kinds, heat_relation, is_heat_source_label
from domains.skills import MOVING_SKILLS


def misplaced_inputs(unit: FunctionalUnit, kinds: Kinds, scene: Scene) -> list[Subgoal]:
    """An ingredient a unit finds somewhere the sequence did not put it (an annotation
    that skipped a move) is first picked and placed there."""
    moves = []
    for node in unit.inputs:
        if kinds.is_item(node.label) and node.location is not None \
                and scene.where.get(node.label, node.location) != node.location:
            moves.append(Subgoal(("pick-and-place",), node.label, *node.location))
            scene.where[node.label] = node.location
    return moves


def implicit_steps(subgoal: Subgoal, unit: FunctionalUnit, kinds: Kinds,
                    scene: Scene) -> list[Subgoal]:
    """What a cook does before `subgoal` without FOON annotating it: gathers a product's
    components where it is made, puts a thing where it is cut, opens the closed container
    something is poured out of, puts the vessel to be heated on a heat source and
    switches the source on."""
    return [*_gathered(subgoal, scene), *_to_the_board(subgoal, scene),
            *_opened(subgoal, scene), *_heated(subgoal, unit, kinds, scene)]


def _opened(subgoal: Subgoal, scene: Scene) -> list[Subgoal]:
    if not {"pour", "scoop", "sprinkle"} & set(subgoal.actions) or "switch" in subgoal.actions:
        return []
    container = scene.where.get(subgoal.object, ("", ""))[1]
    return [Subgoal(("open",), container, "open", container)] if container in scene.closed else []


def _heated(subgoal: Subgoal, unit: FunctionalUnit, kinds: Kinds, scene: Scene) -> list[Subgoal]:
    return _heat_on(subgoal.target, unit, kinds, scene) if "heat" in subgoal.actions else []


def _to_the_board(subgoal: Subgoal, scene: Scene) -> list[Subgoal]:
    """A thing is cut where the unit leaves it ("tear the lettuce apart onto the board"):
    it is put there first, since a knife works only what lies on a work surface."""
    if "cut" not in subgoal.actions or MOVING_SKILLS & set(subgoal.actions) \
            or subgoal.object in scene.components and subgoal.object not in scene.made \
            or subgoal.object not in scene.where \
            or scene.where[subgoal.object] == (subgoal.relation, subgoal.target):
        return []
    return [Subgoal(("pick-and-place",), subgoal.object, subgoal.relation, subgoal.target)]


def _gathered(subgoal: Subgoal, scene: Scene) -> list[Subgoal]:
    """A product mixed, cut or cooked where it lies is made of what lies there: a
    component the unit's holder lists but the sequence left elsewhere (FOON skipped the
    pour) is first put there. A component already made into another product cannot be
    taken out of it, and a product not made yet cannot be moved: those stay."""
    if subgoal.object not in scene.components or subgoal.object in scene.made \
            or MOVING_SKILLS & set(subgoal.actions):
        return []
    consumed = {c for product in scene.made for c in scene.components[product]}
    movable = [c for c in sorted(scene.components[subgoal.object]) if c != subgoal.target
               and c not in consumed and (c not in scene.components or c in scene.made)]
    return [Subgoal(("pick-and-place",), c, subgoal.relation, subgoal.target) for c in movable
            if scene.where.get(c, ("", ""))[1] != subgoal.target]


def _heat_on(vessel: str, unit: FunctionalUnit, kinds: Kinds, scene: Scene) -> list[Subgoal]:
    """A vessel to heat on a heat source that is on: itself (bread in the toaster), the
    one it lies on, else the one the unit names, as an object or as where something lies
    ("the pan on the stove"), or, naming none, the recipe's first; it is first put
    there."""
    steps = []
    source = vessel if vessel in scene.appliances else scene.where.get(vessel, ("", ""))[1]
    if not is_heat_source_label(source):
        nodes = (*unit.inputs, *unit.outputs)
        named = [n.label for n in nodes] + [n.location[1] for n in nodes if n.location]
        sources = [label for label in named if is_heat_source_label(label)] \
            or sorted(scene.appliances & scene.heat_sources)
        if not sources or kinds.is_item(vessel):
            return []
        source = sources[0]
        steps.append(Subgoal(("pick-and-place",), vessel, heat_relation(source), source))
    if source in scene.appliances and source not in scene.powered:
        steps.append(Subgoal(("switch",), source, "on", source))
    return steps


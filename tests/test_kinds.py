"""One classifier: every label of the project's 28 recipes and of the shared FOON-111 data is
what it was before `domains.kinds` took over from four separate classifiers.

`data/kinds_pinned.json` was written from the code before the change: per label, its kind
in the planning world and its flags (I item, V vessel, E equipment, T tool label,
A appliance label, F food of the raw graph, L followed by a progress line). The project's
recipes are pinned label by label; FOON-111's by a digest, so that none of its text is
copied here. Two FOON digests were rewritten since, on purpose: 0029 and 0082 end in a wait
("sit", "ferment"), which the reading now drops (`domains.foon.waits`), so their worlds
exist and the wait's product is the food that went in.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import load_recipes
from domains.errors import UnsupportedMotionError
from domains.foon.format import read_subgraph
from domains.foon.model import Subgraph
from domains.foon.progress import SKIPPED
from domains.foon.reading import read
from domains.kinds import (
    APPLIANCE,
    CONTAINER,
    TOOL,
    classify,
    is_appliance_label,
    is_heat_source,
    is_heat_source_label,
    is_tool_label,
    tool_skills,
)
from domains.pddl.world import build_world

PINNED = json.loads((Path(__file__).parent / "data" / "kinds_pinned.json").read_text())
FOON = Path(__file__).resolve().parents[2] / "shared" / "foon" / "subgraphs"


def _labels(subgraph: Subgraph) -> set[str]:
    labels = set()
    for unit in subgraph.units:
        for node in (*unit.inputs, *unit.outputs):
            labels |= {node.label, *node.contents}
            labels |= {s.relative for s in node.states if s.relative}
    return labels


def signature(subgraph: Subgraph) -> dict[str, str]:
    raw, reading = classify(subgraph), read(subgraph)
    try:
        world = dict(build_world(reading, DEFAULT_KITCHEN).kinds)
    except UnsupportedMotionError:
        world = {}
    traced = raw.traced_food() - SKIPPED
    kinds = reading.kinds
    signature = {}
    for label in _labels(reading.subgraph):
        flags = (kinds.is_item(label), kinds.is_vessel(label), kinds.is_equipment(label),
                 is_tool_label(label), is_appliance_label(label), raw.is_food(label),
                 label in traced)
        signature[label] = world.get(label, "-") + ":" + "".join(
            letter for letter, on in zip("IVETAFL", flags, strict=True) if on)
    for name, kind in world.items():
        signature.setdefault(name, f"{kind}:")
    return dict(sorted(signature.items()))


@pytest.mark.parametrize("recipe", load_recipes(), ids=lambda r: r.name)
def test_project_recipe_kinds_are_pinned(recipe):
    assert signature(recipe.subgraph) == PINNED["recipes"][recipe.name]


@pytest.mark.foon
def test_foon_kinds_are_pinned():
    if not FOON.is_dir():
        pytest.skip(f"FOON-111 data not found at {FOON}")
    changed = []
    for path in sorted(FOON.glob("*.txt")):
        digest = hashlib.sha256(json.dumps(signature(read_subgraph(path)), sort_keys=True)
                                .encode()).hexdigest()[:16]
        if PINNED["foon_digests"].get(path.name) != digest:
            changed.append(path.name)
    assert not changed


@pytest.mark.parametrize("label, kind", [
    ("mixing bowl", CONTAINER), ("bread knife", TOOL), ("blender lid", CONTAINER),
    ("waffle iron", APPLIANCE), ("hot plate", APPLIANCE), ("grill pan", CONTAINER)])
def test_words_decide_what_the_recipe_does_not(label, kind):
    """A label the kitchen lacks, named once as an input that lies nowhere, is typed by its
    words: a part named after its machine is no machine."""
    kinds = classify(Subgraph("words", ()))
    assert kinds.world_kind(label, DEFAULT_KITCHEN, {}) == kind
    assert is_appliance_label(label) == (kind == APPLIANCE)
    assert bool(tool_skills(label)) == (kind == TOOL)


def test_heat_sources_by_kitchen_category_then_by_words():
    assert is_heat_source("stove", DEFAULT_KITCHEN) and not is_heat_source("pot", DEFAULT_KITCHEN)
    assert is_heat_source("griddle", DEFAULT_KITCHEN)          # not in the kitchen: its word
    assert is_heat_source_label("toaster oven") and not is_heat_source_label("grill pan")

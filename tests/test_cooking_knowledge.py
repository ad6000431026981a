"""The project's own cooking knowledge: recipes, catalogue, substitutions, and the physical
rules (R1-R12) every recipe must obey, checked unit by unit by a small simulator."""

from __future__ import annotations

import statistics
from dataclasses import dataclass, field

import pytest

from domains.cooking.catalogue import (
    CATALOGUE,
    KINDS,
    PACKAGES,
    get_ingredient,
    ingredient_names,
)
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import RECIPE_DIR, get_recipe, load_recipes
from domains.cooking.substitutions import (
    HELD_OUT,
    ROLES,
    all_alternatives,
    required_affordances,
    substitute,
)
from domains.errors import InvalidInputError, UnknownNameError
from domains.foon.model import FunctionalUnit, ObjectNode
from domains.motions import MOTION_SKILLS, skills_for
from domains.recipe import Recipe

RECIPES = load_recipes()
BY_NAME = {r.name: r for r in RECIPES}
KITCHEN = set(DEFAULT_KITCHEN.names())
APPLIANCES = set(DEFAULT_KITCHEN.names("appliance"))
VESSELS = {"frying pan", "saucepan", "pot", "baking pan", "baking dish"}
SERVING = {"plate", "serving plate", "glass", "mug", "salad bowl", "small bowl", "large bowl"}
CUT_STATES = {"chop": "chopped", "slice": "sliced", "dice": "diced", "mince": "minced",
              "peel": "peeled", "grate": "grated", "halve": "halved"}
COOKED = {"fried", "boiled", "baked", "toasted", "cooked", "melted"}
MIX_TOOLS = {"spoon", "whisk", "spatula", "fork"}
TRAINING = ("club sandwich", "banana pudding", "chocolate brownie")


def recipe_ids() -> list[str]:
    return [r.name for r in RECIPES]


# ----------------------------------------------------------------------------- counts


def test_recipe_counts_and_splits():
    splits = [r.split for r in RECIPES]
    assert len(RECIPES) >= 25
    assert splits.count("train") >= 20 and splits.count("unseen") >= 5
    for name in TRAINING:
        assert BY_NAME[name].split == "train"
    unseen_categories = {r.category for r in RECIPES if r.split == "unseen"}
    assert len(unseen_categories) >= 5
    assert [r.name for r in RECIPES] == sorted(BY_NAME)


def test_every_file_has_the_header_and_is_named_after_its_recipe():
    files = sorted(RECIPE_DIR.glob("*.txt"))
    assert len(files) == len(RECIPES)
    for path in files:
        head = path.read_text().splitlines()[:3]
        assert [line.split(":")[0] for line in head] == ["# recipe", "# split", "# category"]
        name = head[0].split(":", 1)[1].strip()
        assert path.stem == name.replace(" ", "_")


@pytest.mark.parametrize("name", recipe_ids())
def test_units_per_recipe(name):
    assert 10 <= len(BY_NAME[name].subgraph.units) <= 40


def test_catalogue_size_and_records():
    assert len(CATALOGUE) >= 160
    assert ingredient_names() == tuple(sorted(CATALOGUE))
    for ingredient in CATALOGUE.values():
        assert ingredient.kind in KINDS and ingredient.package in PACKAGES
        assert ingredient.affordances
    with pytest.raises(TypeError):
        CATALOGUE["x"] = CATALOGUE["salt"]  # type: ignore[index]


def test_ingredients_counting_substitutes_reach_160():
    used = {i for r in RECIPES for i in r.ingredients}
    assert len(used | all_alternatives()) >= 160


@pytest.mark.parametrize("name", recipe_ids())
def test_every_recipe_ingredient_is_catalogued_in_its_package(name):
    recipe = BY_NAME[name]
    assert recipe.ingredients
    for ingredient in recipe.ingredients:
        assert ingredient in CATALOGUE, ingredient
    first = _first_places(recipe)
    for ingredient in recipe.ingredients:
        assert first[ingredient] == ("in", CATALOGUE[ingredient].package), ingredient


def _first_places(recipe: Recipe) -> dict[str, tuple[str, str] | None]:
    places: dict[str, tuple[str, str] | None] = {}
    for unit in recipe.subgraph.units:
        for node in unit.inputs:
            places.setdefault(node.label, node.location)
    return places


# ----------------------------------------------------------------------------- substitutions


def test_roles_cover_every_recipe_with_enough_alternatives():
    assert set(ROLES) == set(BY_NAME)
    assert statistics.mean(len(roles) for roles in ROLES.values()) >= 5
    assert statistics.mean(len(alts) for roles in ROLES.values() for alts in roles.values()) >= 3


@pytest.mark.parametrize("name", recipe_ids())
def test_roles_are_ingredients_and_alternatives_stand_in_physically(name):
    recipe = BY_NAME[name]
    for role, alternatives in ROLES[name].items():
        assert role in recipe.ingredients, role
        needs = required_affordances(recipe, role)
        for alternative in alternatives:
            assert alternative in CATALOGUE, alternative
            assert alternative not in recipe.ingredients, f"{alternative} clashes"
            missing = needs - CATALOGUE[alternative].affordances
            assert not missing, f"{role} -> {alternative} lacks {sorted(missing)}"


def test_required_affordances_follow_the_motions():
    brownie = BY_NAME["chocolate brownie"]
    assert {"cuttable", "mixable"} <= required_affordances(brownie, "walnut")
    assert "crackable" in required_affordances(BY_NAME["pancakes"], "egg")
    assert "peelable" in required_affordances(BY_NAME["banana pudding"], "banana")
    # ham is stacked on turkey, so turkey must bear it
    assert "stackable" in required_affordances(BY_NAME["club sandwich"], "turkey")


def test_held_out_alternatives():
    alternatives = all_alternatives()
    assert len(HELD_OUT) >= 25 and HELD_OUT <= alternatives
    assert 0.15 <= len(HELD_OUT) / len(alternatives) <= 0.3
    assert "lemon" in HELD_OUT
    assert "lemon" in {a for alts in ROLES["chocolate brownie"].values() for a in alts}
    trained = {i for r in RECIPES if r.split == "train" for i in r.ingredients}
    assert not HELD_OUT & trained
    for name, roles in ROLES.items():
        held = [role for role, alts in roles.items() if set(alts) & HELD_OUT]
        assert len(held) >= 2, name


def test_substitute_renames_everywhere():
    club = get_recipe("club sandwich")
    swapped = substitute(club, {"ham": "salami", "mayonnaise": "mustard"})
    labels = swapped.subgraph.labels()
    assert "ham" not in labels and "mayonnaise" not in labels
    assert {"salami", "mustard"} <= labels
    assert "salami" in swapped.ingredients and "ham" not in swapped.ingredients
    assert any(s.object == "cheddar cheese" and s.target == "salami" for s in swapped.subgoals)
    assert len(swapped.subgoals) == len(club.subgoals)
    assert "ham" in club.subgraph.labels()  # the original is untouched
    assert (swapped.name, swapped.split, swapped.category) == (club.name, club.split,
                                                               club.category)


def test_substitute_refuses_clashes_and_strangers():
    club = get_recipe("club sandwich")
    with pytest.raises(InvalidInputError, match="bacon"):
        substitute(club, {"ham": "bacon"})
    with pytest.raises(InvalidInputError, match="plate"):
        substitute(club, {"plate": "bowl"})
    with pytest.raises(InvalidInputError):
        substitute(club, {"ham": "salami", "turkey": "salami"})
    with pytest.raises(UnknownNameError, match="unicorn steak"):
        substitute(club, {"ham": "unicorn steak"})


def test_unknown_names_are_named_with_the_closest():
    with pytest.raises(UnknownNameError, match="chocolate browny.*chocolate brownie"):
        get_recipe("chocolate browny")
    with pytest.raises(UnknownNameError, match="tomatoe"):
        get_ingredient("tomatoe")
    assert get_ingredient("lemon").kind == "fruit"


def test_load_recipes_returns_a_fresh_list():
    recipes = load_recipes()
    recipes.clear()
    assert len(load_recipes()) == len(RECIPES)


# ----------------------------------------------------------------------------- physical rules


@dataclass
class _World:
    """What the checker knows between units: last states per label, where vessels stand,
    which appliances are on."""

    states: dict[tuple, frozenset] = field(default_factory=dict)
    stands_on: dict[str, str] = field(default_factory=dict)
    powered: set[str] = field(default_factory=set)
    place: dict[str, tuple[str, str]] = field(default_factory=dict)


def instance(node: ObjectNode, unit: FunctionalUnit) -> tuple[str, tuple[str, ...]]:
    """Packages share generic labels (R1): one is told apart by what it holds on entering."""
    if node.label not in PACKAGES:
        return node.label, ()
    entering = _node(unit.inputs, node.label)
    return node.label, (entering or node).contents


def _mover(unit: FunctionalUnit) -> tuple[ObjectNode | None, ObjectNode | None]:
    before = next((n for n in unit.inputs if n.moves), None)
    after = next((n for n in unit.outputs if n.moves), None)
    return before, after


def _node(nodes: tuple[ObjectNode, ...], label: str) -> ObjectNode | None:
    return next((n for n in nodes if n.label == label), None)


def check_unit(unit: FunctionalUnit, world: _World, foods: set[str]) -> list[str]:
    """Every rule one unit breaks, as messages."""
    problems: list[str] = []
    motion = unit.motion_name
    if motion not in MOTION_SKILLS:
        return [f"motion {motion!r} not in MOTION_SKILLS"]
    skills = set(skills_for(motion))
    flagged = {n.label for n in unit.inputs + unit.outputs if n.moves}
    if len(flagged) != 1:
        problems.append(f"{len(flagged)} moving objects: {sorted(flagged)}")
    for node in unit.inputs:
        last = world.states.get(instance(node, unit))
        if last is not None and last != frozenset(node.states):
            problems.append(f"{node.label} enters in states it was not left in")
        if last is None and node.label in PACKAGES and "open" in node.state_names():
            problems.append(f"{node.label} of {node.contents} is open but was never opened")
        if sum(s.name in ("in", "on") and bool(s.relative) for s in node.states) > 1:
            problems.append(f"{node.label} is in two places")
    for node in unit.inputs + unit.outputs:
        if node.label not in KITCHEN | set(PACKAGES) | foods:
            problems.append(f"unknown object {node.label!r}")
        place = node.location
        if place and place[1] not in KITCHEN | set(PACKAGES) | foods:
            problems.append(f"{node.label} placed on unknown {place[1]!r}")
    before, after = _mover(unit)
    if "switch" in skills:
        problems += _check_switch(after, before, world)
    elif "open" in skills:
        if not (before and before.label in PACKAGES and "closed" in before.state_names()
                and after and "open" in after.state_names()):
            problems.append("open: a closed package should end open")
    else:
        problems += _check_moving(unit, skills, before, after, world, foods)
    return problems


def _check_switch(after, before, world: _World) -> list[str]:
    if after is None or after.label not in APPLIANCES:
        return ["switch: the moving object must be an appliance"]
    if "on" in after.state_names() and "off" in (before.state_names() if before else ()):
        world.powered.add(after.label)
        return []
    if "off" in after.state_names() and before and "on" in before.state_names():
        world.powered.discard(after.label)
        return []
    return ["switch: the appliance should go off -> on or on -> off"]


def _check_moving(unit, skills, before, after, world, foods) -> list[str]:
    if after is None or after.location is None:
        return ["the moving object's output must say where it is"]
    labels = {n.label for n in unit.inputs}
    problems: list[str] = []
    if before is not None and before.location:
        source = before.location[1]
        src = _node(unit.inputs, source)
        if source in PACKAGES and (src is None or before.label not in src.contents):
            problems.append(f"{before.label} leaves a {source} that is not an input holding it")
        elif source in PACKAGES and "closed" in src.state_names():
            problems.append(f"{before.label} taken out of a closed {source}")
    if "cut" in skills:
        tool = {"peel": "peeler", "grate": "grater"}.get(unit.motion_name)
        tools = {tool} if tool else {"knife", "bread knife"}
        if not (before and before.location == ("on", "cutting board") and labels & tools):
            problems.append("cut: needs the ingredient on the cutting board and a knife")
        if CUT_STATES.get(unit.motion_name) not in after.state_names():
            problems.append("cut: the output lacks the cut state")
    if "heat" in skills:
        problems += _check_heat(before, after, world)
    if "mix" in skills:
        problems += _check_mix(unit, before, after)
    if "scoop" in skills and not labels & {"spoon", "ladle"}:
        problems.append("scoop: needs a spoon or a ladle")
    if "spread" in skills and not (labels & {"knife", "spatula"} and after.location[1] in foods):
        problems.append("spread: needs a knife and an ingredient to spread on")
    if "sprinkle" in skills and after.label in CATALOGUE:
        if not CATALOGUE[after.label].affords("sprinklable"):
            problems.append(f"sprinkle: {after.label} is not sprinklable")
    if "pick-and-place" in skills and before is not None and before.label in VESSELS:
        if after.location[1] in APPLIANCES:
            world.stands_on[before.label] = after.location[1]
        else:
            world.stands_on.pop(before.label, None)
    return problems


def _check_heat(before, after, world) -> list[str]:
    if before is None or before.location is None:
        return ["heat: the ingredient must lie in a vessel"]
    vessel = before.location[1]
    appliance = vessel if vessel == "toaster" else world.stands_on.get(vessel)
    if appliance is None:
        return [f"heat: {vessel} was never placed on a heat source"]
    if appliance not in world.powered:
        return [f"heat: {appliance} is not switched on"]
    if not COOKED & set(after.state_names()) or after.location != before.location:
        return ["heat: the output must be cooked and stay in its vessel"]
    return []


def _check_mix(unit, before, after) -> list[str]:
    labels = {n.label for n in unit.inputs}
    vessel = after.location[1]
    if not labels & MIX_TOOLS and vessel != "blender":
        return ["mix: needs a spoon, whisk, spatula, fork or the blender"]
    if before is None:  # a new product from what the vessel held
        held = _node(unit.outputs, vessel)
        if held is None or held.contents != (after.label,):
            return ["mix: the vessel must end holding the product"]
        parts = [n for n in unit.inputs if n.location is not None and n.label != vessel]
        if not parts or any(n.location[1] != vessel for n in parts):
            return ["mix: every component must be in the same vessel"]
    elif "mixed" not in after.state_names():
        return ["mix: the ingredient should end mixed"]
    return []


def _finished(recipe: Recipe, world: _World) -> bool:
    """R12: the last unit's moving object rests, directly or stacked, on a serving vessel."""
    _, after = _mover(recipe.subgraph.units[-1])
    place = after.location if after else None
    for _ in range(10):
        if place is None:
            return False
        if place[1] in SERVING:
            return True
        place = world.place.get(place[1])
    return False


@pytest.mark.parametrize("name", recipe_ids())
def test_recipe_obeys_the_physical_rules(name):
    recipe = BY_NAME[name]
    products = {n.label for u in recipe.subgraph.units for n in u.outputs
                if n.label not in {i.label for i in u.inputs}}
    foods = set(recipe.ingredients) | products
    world = _World()
    problems = []
    for index, unit in enumerate(recipe.subgraph.units, 1):
        problems += [f"unit {index} ({unit.motion}): {p}" for p in check_unit(unit, world, foods)]
        for node in unit.inputs + unit.outputs:
            world.states[instance(node, unit)] = frozenset(node.states)
            if node.location:
                world.place[node.label] = node.location
    assert not problems, "\n".join(problems)
    assert _finished(recipe, world), "the last unit does not serve the dish"
    assert not products & set(CATALOGUE), "products must not be named like ingredients"


def test_checker_catches_broken_units():
    """The checker is not vacuous: a cut off the board and a heat with the stove off fail."""
    units = get_recipe("chocolate brownie").subgraph.units
    cut = next(u for u in units if u.motion_name == "chop")
    moved = tuple(ObjectNode(n.label, tuple(s for s in n.states if s.name != "on"), n.moves)
                  if n.moves else n for n in cut.inputs)
    broken = FunctionalUnit(moved, cut.motion, cut.outputs)
    assert any("cut" in p for p in check_unit(broken, _World(), {"walnut"}))
    melt = next(u for u in units if u.motion_name == "melt")
    world = _World(stands_on={"saucepan": "stove"})
    assert any("not switched on" in p for p in check_unit(melt, world, {"butter"}))
    world.powered.add("stove")
    assert check_unit(melt, world, {"butter"}) == []

"""Several dishes in one kitchen: the worlds of their recipes composed into one world.

A meal's dishes share the kitchen's tools and appliances (one knife, one stove, one oven)
and the table; everything else of a dish (its ingredients, products, packages and the
vessels it cooks and serves in) is its own, renamed with the dish's index so that two
dishes never clash, even two of the same recipe. A renamed thing keeps its label
(`domains.kinds.label_of`: "onion#d2" is an onion, "bag#1.d2" a bag), so what the label
says about it (cookware, a work surface) still holds. Every dish's goal is kept.

The dishes are cooked one after the other. The shared appliances carry state from one
dish to the next: a dish that leaves the stove on hands it on, and the next dish, written
for a kitchen whose stove starts off, would switch on a stove that is on. `join` puts a
switch step between two dishes for each shared appliance whose setting differs from the
one the next dish starts from (a cook resetting the kitchen), so the gold plans of the
dishes, joined, are the meal's gold plan.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from domains.cooking.kitchen import Kitchen
from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.kinds import APPLIANCE, TABLE, TOOL
from domains.pddl.world import World

SWITCH = ("switch",)


def shared_names(kitchen: Kitchen) -> frozenset[str]:
    """What every dish of a meal shares: the kitchen's tools and appliances, and the table."""
    return frozenset(kitchen.names(TOOL)) | frozenset(kitchen.names(APPLIANCE)) | {TABLE}


def dish_name(name: str, dish: int, shared: frozenset[str]) -> str:
    """`name` as dish number `dish` (from 1) names it in the meal: shared names stay."""
    if name in shared:
        return name
    return f"{name}.d{dish}" if "#" in name else f"{name}#d{dish}"


def rename_plan(plan: Iterable[Subgoal], dish: int, shared: frozenset[str]) -> tuple[Subgoal, ...]:
    """A dish's subgoals with its names as the meal has them."""
    return tuple(Subgoal(s.actions, dish_name(s.object, dish, shared), s.relation,
                         dish_name(s.target, dish, shared)) for s in plan)


def compose_worlds(worlds: Sequence[World], kitchen: Kitchen, name: str) -> World:
    """One world holding every dish of `worlds` (dish i + 1 is `worlds[i]`), renamed apart.
    A shared appliance starts as the first dish that has it starts it."""
    if not worlds:
        raise InvalidInputError("a meal needs at least one dish")
    shared = shared_names(kitchen)
    kinds: dict[str, str] = {}
    products: dict[str, frozenset[str]] = {}
    locations: dict = {}
    states: set[tuple[str, str]] = set()
    closed: set[str] = set()
    heat_sources: set[str] = set()
    work_surfaces: set[str] = set()
    tools: dict[str, frozenset[str]] = {}
    affordances: dict[str, frozenset[str]] = {}
    goal_locations: dict = {}
    goal_states: set[tuple[str, str]] = set()
    aliases: dict[str, str] = {}
    settings: dict[str, bool] = {}  # shared appliance -> on at the start
    for dish, world in enumerate(worlds, start=1):
        def rn(n: str, dish: int = dish) -> str:
            return dish_name(n, dish, shared)

        kinds |= {rn(n): k for n, k in world.kinds.items()}
        products |= {rn(p): frozenset(rn(c) for c in cs) for p, cs in world.products.items()}
        locations |= {rn(n): (rel, rn(place)) for n, (rel, place) in world.locations.items()}
        states |= {(rn(n), s) for n, s in world.states}
        closed |= {rn(n) for n in world.closed}
        heat_sources |= {rn(n) for n in world.heat_sources}
        work_surfaces |= {rn(n) for n in world.work_surfaces}
        tools |= {rn(n): skills for n, skills in world.tools.items()}
        affordances |= {rn(n): a for n, a in world.affordances.items()}
        goal_locations |= {rn(n): (rel, rn(place)) for n, (rel, place) in world.goal_locations.items()}
        goal_states |= {(rn(n), s) for n, s in world.goal_states}
        aliases |= {rn(label): rn(instance) for label, instance in world.aliases.items()}
        for appliance in _appliances(world, shared):
            settings.setdefault(appliance, appliance in world.powered)
    return World(name=name, kinds=kinds, products=products, locations=locations,
                 states=frozenset(states), powered=frozenset(a for a, on in settings.items() if on),
                 closed=frozenset(closed), heat_sources=frozenset(heat_sources),
                 work_surfaces=frozenset(work_surfaces), tools=tools, affordances=affordances,
                 goal_locations=goal_locations, goal_states=frozenset(goal_states), aliases=aliases)


def _appliances(world: World, shared: frozenset[str]) -> list[str]:
    return sorted(n for n, k in world.kinds.items() if k == APPLIANCE and n in shared)


def join(worlds: Sequence[World], plans: Sequence[Sequence[Subgoal]],
         kitchen: Kitchen) -> tuple[Subgoal, ...]:
    """The meal's plan: each dish's plan (in its own names) renamed and run in turn, with a
    switch step before a dish for each shared appliance set otherwise than that dish's
    world starts it. The setting a plan leaves is read off its own switch steps."""
    if len(worlds) != len(plans):
        raise InvalidInputError(f"{len(worlds)} dishes but {len(plans)} plans")
    shared = shared_names(kitchen)
    setting: dict[str, bool] = {}
    meal: list[Subgoal] = []
    for dish, (world, plan) in enumerate(zip(worlds, plans, strict=True), start=1):
        for appliance in _appliances(world, shared):
            wanted = appliance in world.powered
            if setting.setdefault(appliance, wanted) != wanted:
                meal.append(Subgoal(SWITCH, appliance, "on" if wanted else "off", appliance))
                setting[appliance] = wanted
        meal += rename_plan(plan, dish, shared)
        setting |= _left_set(plan, shared)
    return tuple(meal)


def _left_set(plan: Sequence[Subgoal], shared: frozenset[str]) -> Mapping[str, bool]:
    """Each shared appliance's setting after `plan`, where the plan switches it."""
    return {s.object: s.relation == "on" for s in plan
            if "switch" in s.actions and s.object in shared}

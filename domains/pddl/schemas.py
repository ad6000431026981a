"""One unified-planning action schema per robot skill, with real preconditions and effects.

Every schema takes the subgoal's three arguments: the object `x`, the target `t` and the
relation `r`, so a subgoal grounds to exactly one action without knowing where `x` was.
The physics the schemas enforce:

- a thing is in one place at a time: moving it deletes every place it had;
- nothing is poured, scooped or sprinkled out of a closed container, nor out of one it is
  not in (so not out of an empty one);
- nothing is cut unless it lies on a work surface (a cutting board) and a cutting tool is
  in the kitchen; nothing is mixed, scooped or spread without a tool that does it;
- what is mixed or heated may be stirred into its vessel on the way (FOON's "stir the
  onion into the pan"), but a product is mixed only where all its components lie;
- nothing is heated unless it lies in or on a vessel that is on or in a switched-on heat
  source (or in the switched-on source itself, as bread in a toaster);
- a product (batter) comes into being only once all its components exist, and, for the
  skills that do not move things (mix, cut, heat), only where its components lie;
- an appliance is switched on only when off, and off only when on; only a container or a
  lid is opened or closed.

A compound skill ("cook and stir" is heat + mix) takes the preconditions of its primary
skill (the one that moves or acts first, by `PRIMARY_ORDER`), the tool requirements of the
others, and the effects of all.
"""

from __future__ import annotations

from dataclasses import dataclass

from unified_planning.model import Fluent, InstantaneousAction, Object, Variable
from unified_planning.shortcuts import (And, BoolType, Equals, Exists, Forall, Implies, Not, Or,
                                        UserType)

PRIMARY_ORDER = ("switch", "open", "pour", "scoop", "sprinkle", "pick-and-place", "spread",
                 "heat", "mix", "cut")
MOVING_SKILLS = frozenset({"pick-and-place", "pour", "scoop", "sprinkle", "spread"})
TOOL_SKILLS = ("cut", "mix", "scoop", "spread")
STATES = ("cut", "cooked", "mixed")
SKILL_STATE = {"cut": "cut", "heat": "cooked", "mix": "mixed"}
AFFORDANCE_OF = {"pour": "pourable", "sprinkle": "sprinklable", "cut": "cuttable",
                 "spread": "spreadable", "scoop": "scoopable"}
AFFORDANCES = tuple(sorted(set(AFFORDANCE_OF.values())))


@dataclass(frozen=True)
class Vocabulary:
    """The types, fluents and constant objects every compiled problem shares."""

    thing: UserType
    relation: UserType          # every relation a subgoal names
    spatial: UserType           # in, on: where a thing lies
    power: UserType             # power_on, power_off: switch settings
    lid: UserType               # open, closed: lid settings
    state: UserType
    at: Fluent                 # at(x, p, r): x lies r (in/on) p
    exists: Fluent             # a product has been made; raw things always exist
    has: Fluent                # has(x, s): x is cut, cooked or mixed
    powered: Fluent
    closed: Fluent
    item: Fluent               # static: an ingredient or product
    container: Fluent          # static
    appliance: Fluent          # static
    product: Fluent            # static
    component: Fluent          # static: component(c, p)
    heat_source: Fluent        # static
    work_surface: Fluent       # static
    can: dict[str, Fluent]     # static, per tool skill: can_cut(k), ...
    affords: dict[str, Fluent]  # static, per affordance: pourable(x), ...
    relations: dict[str, Object]  # "in", "on", "power_on", "power_off", "open", "closed"
    states: dict[str, Object]


def make_vocabulary() -> Vocabulary:
    thing = UserType("thing")
    relation = UserType("relation")
    spatial = UserType("spatial", relation)
    power = UserType("power", relation)
    lid = UserType("lid", relation)
    state = UserType("state")
    relation_types = {"in": spatial, "on": spatial, "power_on": power, "power_off": power,
                      "open": lid, "closed": lid}
    boolean = BoolType()

    def unary(name: str) -> Fluent:
        return Fluent(name, boolean, x=thing)

    return Vocabulary(
        thing=thing, relation=relation, spatial=spatial, power=power, lid=lid, state=state,
        at=Fluent("at", boolean, x=thing, p=thing, r=spatial),
        exists=unary("exists"),
        has=Fluent("has", boolean, x=thing, s=state),
        powered=unary("powered"), closed=unary("closed"), item=unary("item"),
        container=unary("container"), appliance=unary("appliance"), product=unary("product"),
        component=Fluent("component", boolean, c=thing, p=thing),
        heat_source=unary("heat_source"), work_surface=unary("work_surface"),
        can={skill: unary(f"can_{skill}") for skill in TOOL_SKILLS},
        affords={a: unary(a) for a in AFFORDANCES},
        relations={name: Object(f"rel_{name}", kind) for name, kind in relation_types.items()},
        states={name: Object(f"state_{name}", state) for name in STATES},
    )


def primary_skill(skills: tuple[str, ...]) -> str:
    return min(skills, key=PRIMARY_ORDER.index)


def action_name(skills: tuple[str, ...]) -> str:
    return "_and_".join(s.replace("-", "_") for s in sorted(skills, key=PRIMARY_ORDER.index))


def make_action(skills: tuple[str, ...], v: Vocabulary) -> InstantaneousAction:
    """The schema for one skill or a compound of skills."""
    primary = primary_skill(skills)
    relation = {"switch": v.power, "open": v.lid}.get(primary, v.spatial)
    action = InstantaneousAction(action_name(skills), x=v.thing, t=v.thing, r=relation)
    x, t, r = action.parameters
    action.add_precondition(_precondition(primary, x, t, r, v))
    for skill in skills:
        if skill in v.can:
            k = Variable("k", v.thing)
            action.add_precondition(Exists(v.can[skill](k), k))
        if skill in AFFORDANCE_OF:
            action.add_precondition(Or(Not(v.item(x)), v.product(x),
                                       v.affords[AFFORDANCE_OF[skill]](x)))
    _add_effects(action, skills, primary, x, t, r, v)
    return action


def _precondition(skill: str, x, t, r, v: Vocabulary):
    target_ready = And(Not(Equals(x, t)), Implies(v.item(t), v.exists(t)))
    if skill == "switch":
        return And(v.appliance(x), Equals(x, t),
                   Or(And(Equals(r, v.relations["power_on"]), Not(v.powered(x))),
                      And(Equals(r, v.relations["power_off"]), v.powered(x))))
    if skill == "open":
        return And(Not(v.item(x)), Not(v.appliance(x)), Equals(x, t))
    if skill == "pick-and-place":
        return And(target_ready,
                   Or(And(v.exists(x), _lies_somewhere(x, v)), _creatable(x, v)))
    if skill in ("pour", "scoop", "sprinkle"):
        return And(target_ready, v.item(x),
                   Or(And(v.exists(x), _out_of_open_container(x, t, v)), _creatable(x, v)))
    if skill == "spread":
        return And(target_ready, v.item(x),
                   Or(And(v.exists(x), _lies_somewhere(x, v)), _creatable(x, v)))
    if skill == "cut":
        return And(v.item(x),
                   Or(And(v.exists(x), _lies_on_work_surface(x, v)), _creatable_at(x, t, v)))
    in_place = Or(And(v.exists(x), _lies_somewhere(x, v)), _creatable_at(x, t, v))
    if skill == "mix":
        return And(v.item(x), in_place)
    if skill == "heat":
        return And(v.item(x), in_place, _hot(t, v))
    raise ValueError(f"no schema for skill {skill!r}")


def _lies_somewhere(x, v: Vocabulary):
    p, q = Variable("p", v.thing), Variable("q", v.spatial)
    return Exists(v.at(x, p, q), p, q)


def _lies_on_work_surface(x, v: Vocabulary):
    p, q = Variable("p", v.thing), Variable("q", v.spatial)
    return Exists(And(v.at(x, p, q), v.work_surface(p)), p, q)


def _out_of_open_container(x, t, v: Vocabulary):
    p, q = Variable("p", v.thing), Variable("q", v.spatial)
    return Exists(And(v.at(x, p, q), Not(v.closed(p))), p, q)


def _creatable(x, v: Vocabulary):
    c = Variable("c", v.thing)
    return And(v.product(x), Not(v.exists(x)),
               Forall(Implies(v.component(c, x), v.exists(c)), c))


def _creatable_at(x, t, v: Vocabulary):
    c, q = Variable("c", v.thing), Variable("q", v.spatial)
    return And(_creatable(x, v),
               Forall(Implies(v.component(c, x), Exists(v.at(c, t, q), q)), c))


def _hot(t, v: Vocabulary):
    a, q = Variable("a", v.thing), Variable("q", v.spatial)
    in_source = And(v.heat_source(t), v.powered(t))
    on_source = Exists(And(v.at(t, a, q), v.heat_source(a), v.powered(a)), a, q)
    return Or(in_source, on_source)


def _add_effects(action: InstantaneousAction, skills: tuple[str, ...], primary: str,
                 x, t, r, v: Vocabulary) -> None:
    if primary == "switch":
        action.add_effect(v.powered(x), True, condition=Equals(r, v.relations["power_on"]))
        action.add_effect(v.powered(x), False, condition=Equals(r, v.relations["power_off"]))
        return
    if primary == "open":
        action.add_effect(v.closed(x), True, condition=Equals(r, v.relations["closed"]))
        action.add_effect(v.closed(x), False, condition=Equals(r, v.relations["open"]))
        return
    p, q = Variable("p", v.thing), Variable("q", v.spatial)
    elsewhere = And(v.at(x, p, q), Not(And(Equals(p, t), Equals(q, r))))
    action.add_effect(v.at(x, p, q), False, condition=elsewhere, forall=[p, q])
    action.add_effect(v.at(x, t, r), True)
    action.add_effect(v.exists(x), True)
    for skill in skills:
        state = SKILL_STATE.get(skill)
        if state is None:
            continue
        action.add_effect(v.has(x, v.states[state]), True)
        if skill in ("heat", "mix"):
            # Heating or stirring a vessel acts on everything in it.
            y, s = Variable("y", v.thing), Variable("s", v.spatial)
            action.add_effect(v.has(y, v.states[state]), True,
                              condition=Exists(v.at(y, t, s), s), forall=[y])

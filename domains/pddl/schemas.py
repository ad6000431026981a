"""One unified-planning action schema per robot skill, with real preconditions and effects.

Every schema takes the subgoal's three arguments: the object `x`, the target `t` and the
relation `r`, so a subgoal grounds to exactly one action without knowing where `x` was.
The physics the schemas enforce:

- a thing is in one place at a time: moving it deletes every place it had;
- nothing is poured, scooped or sprinkled out of a closed container, nor out of one it is
  not in (so not out of an empty one);
- nothing is cut unless it lies on a work surface (a cutting board) and a cutting tool is
  in the kitchen; nothing is mixed, scooped or spread without a tool that does it;
- what is mixed may be stirred into its vessel on the way (FOON's "stir the onion into the
  pan"), but a product is mixed only where all its components lie; what is heated alone
  must already lie in its vessel;
- nothing is heated unless it lies in or on a vessel that is on or in a switched-on heat
  source (or in the switched-on source itself, as bread in a toaster);
- a product (batter) comes into being only once all its components exist, and, for the
  skills that do not move things (mix, cut, heat), only where its components lie;
- nothing is mixed in an appliance that is off (a blender blends only when on);
- an appliance is switched on only when off, and off only when on; only a container or an
  appliance with a lid (a grill) is opened or closed, never food.

A compound skill ("cook and stir" is heat + mix) takes the preconditions of its primary
skill (the one that moves or acts first, by `PRIMARY_ORDER`), the tool requirements of the
others, and the effects of all.

The formulation is shaped for a classical planner's grounder (Fast Downward's took minutes
on nested quantifiers over untyped parameters) and for unified-planning's simulator, which
expands a universal effect object by object every time it applies it: parameters are typed
(food, vessel, machine, utensil under body and thing), so a schema grounds only over what
it can act on; no precondition quantifies: where a thing lies is `at`, how it lies there
(in, on) `lies`, beside fluents that every move updates (`placed`, `sealed`,
`on_work_surface`); a product's components are spelt out per product, a tool is a nullary
fact of the kitchen, and "over the heat" is a disjunction over the world's one or two heat
sources (a fluent kept up instead would cost every switch a universal effect). Only three
effects quantify: a move deletes every place of the thing moved (one plain delete, the
cheapest to expand), and heating, mixing and closing reach the foods in a vessel.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

from unified_planning.model import Fluent, InstantaneousAction, Object, Variable
from unified_planning.shortcuts import (
    FALSE,
    And,
    BoolType,
    Equals,
    Implies,
    Not,
    Or,
    UserType,
)

from domains.core import Subgoal
from domains.skills import MOVING_SKILLS, TOOL_SKILLS

PRIMARY_ORDER = ("switch", "open", "pour", "scoop", "sprinkle", "pick-and-place", "spread",
                 "mix", "heat", "cut")
STATES = ("cut", "cooked", "mixed")
SKILL_STATE = {"cut": "cut", "heat": "cooked", "mix": "mixed"}
AFFORDANCE_OF = {"pour": "pourable", "sprinkle": "sprinklable", "cut": "cuttable",
                 "spread": "spreadable", "scoop": "scoopable"}
AFFORDANCES = tuple(sorted({*AFFORDANCE_OF.values(), "crackable"}))
# skill -> (affordances, states) that take it without its own affordance: a cracked egg
# pours, and a heated solid (melted butter or chocolate) pours and scoops
ANYWAY = {"pour": (("crackable",), ("cooked",)), "scoop": ((), ("cooked",))}


@dataclass(frozen=True)
class Vocabulary:
    """The types, fluents and constant objects every compiled problem shares."""

    thing: UserType
    body: UserType              # what lies somewhere or holds things: food, vessel, machine
    food: UserType              # an ingredient or product
    vessel: UserType            # a container
    machine: UserType           # an appliance
    utensil: UserType           # a tool: held, never a place
    relation: UserType          # every relation a subgoal names
    spatial: UserType           # in, on: where a thing lies
    power: UserType             # power_on, power_off: switch settings
    lid: UserType               # open, closed: lid settings
    state: UserType
    at: Fluent                 # at(x, p): x lies in or on p
    lies: Fluent               # lies(x, r): x lies r (in, on) where it is at
    placed: Fluent             # x lies somewhere (tools and appliances lie nowhere)
    sealed: Fluent             # x lies in a closed container
    on_work_surface: Fluent    # x lies on or in a work surface
    exists: Fluent             # a product has been made; raw things always exist
    has: Fluent                # has(x, s): x is cut, cooked or mixed
    powered: Fluent
    closed: Fluent
    item: Fluent               # static: an ingredient or product
    product: Fluent            # static
    heat_source: Fluent        # static
    cookware: Fluent           # static: a vessel that goes over the heat (a pan, a pot)
    tableware: Fluent          # static: a vessel food is mixed or served in (a bowl, a plate)
    work_surface: Fluent       # static
    equipped: dict[str, Fluent]  # static, nullary, per tool skill: the kitchen can cut, ...
    affords: dict[str, Fluent]  # static, per affordance: pourable(x), ...
    relations: dict[str, Object]  # "in", "on", "power_on", "power_off", "open", "closed"
    states: dict[str, Object]


@dataclass(frozen=True)
class Facts:
    """What of one world the schemas spell out rather than quantify over: each product with
    its components, and the heat sources. A quantified condition costs the planner's
    grounder a variable per quantifier; written out over these few constants it costs
    nothing."""

    products: dict[Object, tuple[Object, ...]]
    heat_sources: tuple[Object, ...]
    granted_when: tuple[tuple[Object, str, str], ...] = ()  # (item, affordance, state): World's
    machines: tuple[Object, ...] = ()  # the appliances: what mixes in one needs it on


def make_vocabulary() -> Vocabulary:
    thing = UserType("thing")
    body = UserType("body", thing)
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
        thing=thing, body=body, food=UserType("food", body), vessel=UserType("vessel", body),
        machine=UserType("machine", body), utensil=UserType("utensil", thing),
        relation=relation, spatial=spatial, power=power, lid=lid, state=state,
        at=Fluent("at", boolean, x=thing, p=thing),
        lies=Fluent("lies", boolean, x=thing, r=spatial),
        placed=unary("placed"), sealed=unary("sealed"), on_work_surface=unary("on_work_surface"),
        exists=unary("exists"),
        has=Fluent("has", boolean, x=thing, s=state),
        powered=unary("powered"), closed=unary("closed"), item=unary("item"),
        product=unary("product"),
        heat_source=unary("heat_source"), work_surface=unary("work_surface"),
        cookware=unary("cookware"), tableware=unary("tableware"),
        equipped={skill: Fluent(f"tool_to_{skill}", boolean) for skill in TOOL_SKILLS},
        affords={a: unary(a) for a in AFFORDANCES},
        relations={name: Object(f"rel_{name}", kind) for name, kind in relation_types.items()},
        states={name: Object(f"state_{name}", state) for name in STATES},
    )


def primary_skill(skills: tuple[str, ...]) -> str:
    return min(skills, key=PRIMARY_ORDER.index)


def action_name(skills: tuple[str, ...]) -> str:
    return "_and_".join(s.replace("-", "_") for s in sorted(skills, key=PRIMARY_ORDER.index))


def make_action(skills: tuple[str, ...], v: Vocabulary, facts: Facts) -> InstantaneousAction:
    """The schema for one skill or a compound of skills."""
    primary = primary_skill(skills)
    relation = {"switch": v.power, "open": v.lid}.get(primary, v.spatial)
    # Food may be put into a tool ("scoop the sugar into the spoon"); it is mixed, cut or
    # heated only in or on a body.
    # A lid is opened on a container or on an appliance that has one (a grill, a blender).
    kinds = {"switch": (v.machine, v.machine), "open": (v.body, v.body),
             "pick-and-place": (v.body, v.thing), "mix": (v.food, v.body),
             "cut": (v.food, v.body), "heat": (v.food, v.body)}.get(primary, (v.food, v.thing))
    action = InstantaneousAction(action_name(skills), x=kinds[0], t=kinds[1], r=relation)
    x, t, r = action.parameters
    action.add_precondition(_precondition(primary, x, t, r, v, facts))
    if set(skills) <= MOVING_SKILLS:
        # A move changes where the thing is: moving it where it already lies is no step.
        action.add_precondition(Not(And(v.at(x, t), v.lies(x, r))))
    if "heat" in skills and primary != "heat":
        action.add_precondition(_hot(t, v, facts))  # "cook and stir": stirred in, over the heat
    for skill in skills:
        if skill in v.equipped:
            action.add_precondition(v.equipped[skill]())
        if skill in AFFORDANCE_OF:
            action.add_precondition(Or(v.product(x), v.affords[AFFORDANCE_OF[skill]](x),
                                       *_pours_anyway(skill, x, v), *_granted_when(skill, x, v, facts)))
    _add_effects(action, skills, primary, x, t, r, v)
    return action


def _precondition(skill: str, x, t, r, v: Vocabulary, facts: Facts):
    if skill == "switch":
        return And(Equals(x, t),
                   Or(And(Equals(r, v.relations["power_on"]), Not(v.powered(x))),
                      And(Equals(r, v.relations["power_off"]), v.powered(x))))
    if skill == "open":
        # Like a switch: only what is closed is opened, only what is open is closed.
        return And(Equals(x, t), Not(v.item(x)),
                   Or(And(Equals(r, v.relations["open"]), v.closed(x)),
                      And(Equals(r, v.relations["closed"]), Not(v.closed(x)))))
    target_ready = And(Not(Equals(x, t)), Implies(v.item(t), v.exists(t)))
    if skill == "pick-and-place":
        # Food goes on food (the ham on the bread); a pan, a tool or a machine never does,
        # and cookware never goes into or onto tableware (a frying pan in a mixing bowl).
        return And(target_ready, Implies(v.item(t), v.item(x)),
                   Not(And(v.cookware(x), v.tableware(t))),
                   Or(And(v.exists(x), _lies_somewhere(x, v)), _creatable(x, None, v, facts)))
    if skill in ("pour", "scoop", "sprinkle"):
        return And(target_ready,
                   Or(And(v.exists(x), _out_of_open_container(x, v)),
                      _creatable(x, None, v, facts)))
    if skill == "spread":
        return And(target_ready,
                   Or(And(v.exists(x), _lies_somewhere(x, v)), _creatable(x, None, v, facts)))
    if skill == "cut":
        return Or(And(v.exists(x), _lies_on_work_surface(x, v)), _creatable(x, t, v, facts))
    if skill == "mix":
        # a blender blends only when it is on
        running = [Implies(Equals(t, machine), v.powered(machine)) for machine in facts.machines]
        return And(Or(And(v.exists(x), _lies_somewhere(x, v)), _creatable(x, t, v, facts)), *running)
    if skill == "heat":
        return And(Or(And(v.exists(x), v.at(x, t)), _creatable(x, t, v, facts)),
                   _hot(t, v, facts))
    raise ValueError(f"no schema for skill {skill!r}")


def _lies_somewhere(x, v: Vocabulary):
    return v.placed(x)


def _lies_on_work_surface(x, v: Vocabulary):
    return v.on_work_surface(x)


def _out_of_open_container(x, v: Vocabulary):
    return And(v.placed(x), Not(v.sealed(x)))


def _creatable(x, t, v: Vocabulary, facts: Facts):
    """`x` is one of the world's products not made yet whose components all exist and lie
    in `t` (the skills that make things where they are: mix, cut, heat), or, with no `t`
    (poured or placed into being: an egg cracked into a bowl), a product of one component:
    one disjunct per product, its components spelled out."""
    cases = []
    for product, components in facts.products.items():
        ready = [v.exists(c) for c in components]
        if t is not None:
            ready += [v.at(c, t) for c in components]
        elif len(components) > 1:
            continue  # a mixture is made where its parts lie, never poured into being
        cases.append(And(Equals(x, product), Not(v.exists(product)), *ready))
    return Or(*cases) if cases else FALSE()


def asked_affordances(plan: Sequence[Subgoal], items: Collection[str],
                      affords: Callable[[str], frozenset[str] | None]
                      ) -> dict[str, frozenset[tuple[str, str | None]]]:
    """What `plan` does to each of `items` that neither its affordances (`affords`; None:
    unrestricted) nor its state grants (ANYWAY), each with the state
    the item was last brought to before (None: as it started). FOON pours whole potatoes
    (pourable, None) and sprinkles the lemon it sliced (sprinklable, cut), which the
    catalogue grants neither; pouring the butter it melted asks nothing more."""
    asked: dict[str, set[tuple[str, str | None]]] = {}
    states: dict[str, list[str]] = {}  # an item's states in the order it gained them
    for subgoal in plan:
        x = subgoal.object
        granted = affords(x) if x in items else None
        had = states.get(x, [])
        for skill in subgoal.actions:
            need = AFFORDANCE_OF.get(skill)
            if granted is None or need is None or need in granted:
                continue
            affords_anyway, states_anyway = ANYWAY.get(skill, ((), ()))
            if not granted & set(affords_anyway) and not set(had) & set(states_anyway):
                asked.setdefault(x, set()).add((need, had[-1] if had else None))
        states.setdefault(x, []).extend(SKILL_STATE[a] for a in subgoal.actions
                                        if a in SKILL_STATE and SKILL_STATE[a] not in had)
    return {x: frozenset(needs) for x, needs in asked.items()}


def _granted_when(skill: str, x, v: Vocabulary, facts: Facts) -> tuple:
    """The items the recipe grants the skill's affordance in a state, each in that state."""
    need = AFFORDANCE_OF[skill]
    return tuple(And(Equals(x, item), v.has(x, v.states[state]))
                 for item, affordance, state in facts.granted_when if affordance == need)


def _pours_anyway(skill: str, x, v: Vocabulary) -> tuple:
    """What takes the skill without its affordance (ANYWAY)."""
    affords, states = ANYWAY.get(skill, ((), ()))
    return (*(v.affords[a](x) for a in affords), *(v.has(x, v.states[s]) for s in states))


def _hot(t, v: Vocabulary, facts: Facts):
    """`t` is a switched-on heat source, or lies in or on one. A world has one or two heat
    sources, so the planner splits a schema that heats into as few variants; a fluent kept
    up instead would cost every switch an effect per thing that may lie on the source."""
    over = [And(v.at(t, source), v.powered(source)) for source in facts.heat_sources]
    return Or(And(v.heat_source(t), v.powered(t)), *over)


def _add_effects(action: InstantaneousAction, skills: tuple[str, ...], primary: str,
                 x, t, r, v: Vocabulary) -> None:
    if primary == "switch":
        for setting, on in (("power_on", True), ("power_off", False)):
            action.add_effect(v.powered(x), on, condition=Equals(r, v.relations[setting]))
        return
    if primary == "open":
        y = Variable("y", v.food)
        for setting, closed in (("closed", True), ("open", False)):
            shut = Equals(r, v.relations[setting])
            action.add_effect(v.closed(x), closed, condition=shut)
            action.add_effect(v.sealed(y), closed, condition=And(shut, v.at(y, x)), forall=[y])
        return
    _move(action, x, t, r, v)
    action.add_effect(v.exists(x), True)
    for skill in skills:
        state = SKILL_STATE.get(skill)
        if state is None:
            continue
        action.add_effect(v.has(x, v.states[state]), True)
        if skill in ("heat", "mix"):
            # Heating or stirring a vessel acts on everything in it.
            y = Variable("y", v.food)
            action.add_effect(v.has(y, v.states[state]), True, condition=v.at(y, t), forall=[y])


def _move(action: InstantaneousAction, x, t, r, v: Vocabulary) -> None:
    """`x` ends `r` `t` and nowhere else. It leaves every place, unconditionally, and arrives
    at `t`: an add wins over a delete of the same fact (PDDL's semantics, and the
    simulator's), and the simulator expands an unconditional delete most cheaply."""
    p = Variable("p", v.thing)
    action.add_effect(v.at(x, p), False, forall=[p])
    for relation in (v.relations["in"], v.relations["on"]):
        action.add_effect(v.lies(x, relation), False)
    action.add_effect(v.at(x, t), True)
    action.add_effect(v.lies(x, r), True)
    action.add_effect(v.placed(x), True)
    action.add_effect(v.sealed(x), True, condition=v.closed(t))
    action.add_effect(v.sealed(x), False, condition=Not(v.closed(t)))
    action.add_effect(v.on_work_surface(x), True, condition=v.work_surface(t))
    action.add_effect(v.on_work_surface(x), False, condition=Not(v.work_surface(t)))

"""An independent sense check: would a cook accept this plan, step by step?

A second, deliberately simple kitchen model in plain Python that shares no code with the
validator's schemas: it reads only the compiled world's plain data (what each thing is,
where it starts, what is on or closed, what each product is made of) and replays a plan
of subgoals, listing per step what a cook would object to:

- NO_OP, a step that changes nothing: moving a thing to where it already lies (pouring
  what is already in the vessel), switching an appliance to the setting it has, opening
  what is open, stirring again what was just stirred with nothing added since, heating
  what is already cooked;
- REPEATED_PRODUCT, a product made twice: the first step that acts on a product makes it
  (the world's products are made once, of their components); a product acted on where
  its spent components were brought back is being made again;
- USED_AFTER_CONSUMED: an ingredient that went into a product is gone as a separate
  thing: it is not poured, cut or moved again;
- UNKNOWN_OBJECT, a name that neither the request, the kitchen nor the recipe's products
  and equipment account for: an omitted ingredient, say;
- WRONG_KIND: a vessel, tool or appliance poured, cut, mixed, heated or put onto food,
  food switched or opened, cookware put into a bowl;
- WRONG_FOOD, what no food of its kind undergoes: a toaster toasts bread, not butter,
  nothing lies on a liquid (cheese sprinkled onto the oil), and a liquid is not carried by
  hand onto a board or a plate. (Chicken laid on the cornstarch is dredged in it: what is
  granular may carry a thing.)

An appliance switched on and off again, or left on at the end, with nothing heated, mixed
or worked in or on it since was switched on for nothing: its switching on is a NO_OP, named
once the switching off (or the end) shows it. (A thing carried away and brought back with
nothing done to it is no such thing: meat set aside to rest goes back to the pan.)

The recipe's own sequence (`gold`) is the cook's reference for what the dish repeats: a
step the recipe takes n times is no no-op the first n times the plan takes it (a recipe
that heats twice; FOON's coarse places, where two bowls are one), and an ingredient the
recipe itself adds again after its product is made (flour worked into a dough in parts)
may be added again as often.

Each step gets at most one finding, the first that applies in the order unknown, wrong
kind, wrong food, consumed, repeated, no-op: a gone or unknown thing has no place to compare. The
validator (`verify.symbolic`) decides whether a plan can run, this whether it makes sense.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from domains.cooking.catalogue import CATALOGUE, Ingredient
from domains.core import Subgoal
from domains.kinds import APPLIANCE, CONTAINER, ITEM, TOOL, is_cookware, is_tableware, label_of
from domains.pddl.world import World
from domains.skills import MOVING_SKILLS

NO_OP = "no-op"
REPEATED_PRODUCT = "repeated product"
USED_AFTER_CONSUMED = "used after consumed"
UNKNOWN_OBJECT = "unknown object"
WRONG_KIND = "wrong kind"
WRONG_FOOD = "wrong food"
FINDING_KINDS = (NO_OP, REPEATED_PRODUCT, USED_AFTER_CONSUMED, UNKNOWN_OBJECT, WRONG_KIND, WRONG_FOOD)
# How far `_rests_on` follows where a thing lies (butter in the pan, the pan on the stove).
MAX_STACK = 4

# Skills that only food undergoes: nobody pours a bowl or heats a knife.
FOOD_SKILLS = frozenset({"pour", "scoop", "sprinkle", "cut", "spread", "mix", "heat"})

Found = tuple[str, str] | None  # a finding's kind and message, or none
Step = tuple[tuple[str, ...], str, str, str]  # a subgoal with its names resolved


@dataclass(frozen=True)
class Finding:
    """What a cook would object to at `step` (0-based, as `Verdict.failing_step`)."""

    step: int
    kind: str
    message: str

    def to_dict(self) -> dict[str, object]:
        return {"step": self.step, "kind": self.kind, "message": self.message}


@dataclass(frozen=True)
class SenseReport:
    findings: tuple[Finding, ...] = ()

    @property
    def ok(self) -> bool:
        return not self.findings

    def to_dict(self) -> dict[str, object]:
        return {"ok": self.ok, "findings": [f.to_dict() for f in self.findings]}


@dataclass
class _Kitchen:
    """The replayed state: where things lie, settings, what is cooked, made and gone, and
    what of the recipe's own repeats the plan has used up."""

    where: dict[str, str]
    powered: set[str]
    closed: set[str]
    cooked: set[str]
    repeats: Counter[Step]                  # recipe steps the plan may still take
    refills: Counter[str]                   # spent ingredients the plan may still add
    made: dict[str, int] = field(default_factory=dict)         # product -> step that made it
    consumed: dict[str, str] = field(default_factory=dict)     # component -> its product
    regathered: dict[str, set[str]] = field(default_factory=dict)  # product -> places
    stirred: dict[str, int] = field(default_factory=dict)      # thing -> step last mixed
    arrived: dict[str, int] = field(default_factory=dict)      # place -> step last added to
    moved: dict[str, int] = field(default_factory=dict)        # thing -> step last moved
    heated: dict[str, int] = field(default_factory=dict)       # thing -> step last heated
    switched_on: dict[str, int] = field(default_factory=dict)  # appliance -> step it went on
    worked: dict[str, int] = field(default_factory=dict)       # appliance -> step last used
    idle_allowed: Counter[str] = field(default_factory=Counter)  # idle switch-ons the recipe makes


def check_sense(world: World, plan: Sequence[Subgoal], allowed: Iterable[str],
                gold: Sequence[Subgoal] | None = None) -> SenseReport:
    """Replay `plan` in `world` and list what a cook would object to. `allowed` are the
    names the request accounts for (the ingredients given and the kitchen's objects); the
    recipe's products and equipment (the bag the flour comes in) need not be among them.
    `gold` is the recipe's own sequence, for what the recipe itself repeats; without it,
    nothing is known to be repeated."""
    names = set(allowed)
    findings, _ = _replay(world, plan, names, gold, _idle_switches(world, gold, names))
    return SenseReport(tuple(findings[i] for i in sorted(findings)))


def _replay(world: World, plan: Sequence[Subgoal], names: set[str], gold: Sequence[Subgoal] | None,
            idle_allowed: Counter[str]) -> tuple[dict[int, Finding], list[int]]:
    """The findings of `plan` by step, and the steps among them that switched an appliance
    on for nothing (`idle_allowed` of them per appliance are the recipe's own and stand)."""
    gold_steps = [_resolved(world, s) for s in gold or ()]
    kitchen = _Kitchen({thing: place for thing, (_, place) in world.locations.items()},
                       set(world.powered), set(world.closed),
                       {thing for thing, state in world.states if state == "cooked"},
                       Counter(gold_steps), _refills(world, gold_steps), idle_allowed=idle_allowed)
    findings: dict[int, Finding] = {}
    idle_ons: list[int] = []
    for index, subgoal in enumerate(plan):
        step = _resolved(world, subgoal)
        found = _unknown(world, names, subgoal, step) or _wrong_kind(world, subgoal, step)
        if found is None:
            found = _wrong_food(kitchen, world, subgoal, step) or _gone(kitchen, subgoal, step) \
                or _repeated(kitchen, step) or _no_op(kitchen, subgoal, step)
            idle = _idle_since(kitchen, step)
            if idle is not None:
                idle_ons.append(idle)
                then = f"is switched off at step {index}"
                findings.setdefault(idle, _switched_on_for_nothing(plan, idle, then))
            _apply(kitchen, world, index, step)
        if found is not None:
            kind, message = found
            findings[index] = Finding(index, kind, f"step {index} {subgoal}: {message}")
    for on in _left_on_idle(kitchen):
        idle_ons.append(on)
        findings.setdefault(on, _switched_on_for_nothing(plan, on, "is left on at the end"))
    return findings, idle_ons


def _switched_on_for_nothing(plan: Sequence[Subgoal], on: int, then: str) -> Finding:
    """The NO_OP of the switching on at step `on`, which `then` shows was for nothing."""
    return Finding(on, NO_OP, f"step {on} {plan[on]}: {plan[on].object!r} {then} "
                              "with nothing worked in or on it")


def _resolved(world: World, subgoal: Subgoal) -> Step:
    """The subgoal with the world's instance names ("bag" is "bag#1")."""
    return (subgoal.actions, world.resolve(subgoal.object) or subgoal.object, subgoal.relation,
            world.resolve(subgoal.target) or subgoal.target)


def _refills(world: World, gold: Sequence[Step]) -> Counter[str]:
    """How often the recipe itself acts on an ingredient after a product took it in."""
    spent: set[str] = set()
    made: set[str] = set()
    refills: Counter[str] = Counter()
    for _, x, _, _ in gold:
        if x in spent:
            refills[x] += 1
        elif x in world.products and x not in made:
            made.add(x)
            spent |= {world.resolve(c) or c for c in world.products[x]}
    return refills


# ----------------------------------------------------------------------------- the rules


def _unknown(world: World, allowed: set[str], subgoal: Subgoal, step: Step) -> Found:
    for name, instance in ((subgoal.object, step[1]), (subgoal.target, step[3])):
        if not _known(world, allowed, name, instance):
            return UNKNOWN_OBJECT, f"{name!r} is neither in the request, the kitchen nor the recipe"
    return None


def _known(world: World, allowed: set[str], name: str, instance: str) -> bool:
    """Given, a product, or the recipe's own equipment (the bag the flour comes in, a
    faucet): a thing of the world that is no food, unless it is an ingredient the
    request leaves out and the recipe still names as a place (ham on the turkey)."""
    if {name, instance, label_of(instance)} & allowed or instance in world.products:
        return True
    kind = world.kinds.get(instance)
    return kind is not None and kind != ITEM and label_of(instance) not in CATALOGUE


def _wrong_kind(world: World, subgoal: Subgoal, step: Step) -> Found:
    actions, x, _, t = step
    kx, kt = world.kinds.get(x), world.kinds.get(t)
    what = f"{subgoal.object!r}, a {kx},"
    food_skills = FOOD_SKILLS & set(actions)
    if food_skills and kx not in (ITEM, None):
        return WRONG_KIND, f"{what} is not food to {'+'.join(sorted(food_skills))}"
    if "switch" in actions and kx not in (APPLIANCE, None):
        return WRONG_KIND, f"{what} is not an appliance to switch"
    if "open" in actions and kx == ITEM:
        return WRONG_KIND, f"{subgoal.object!r} is food, not a thing to open or close"
    if "pick-and-place" in actions and kx in (CONTAINER, TOOL, APPLIANCE) and kt == ITEM:
        return WRONG_KIND, f"{what} does not go {subgoal.relation} food ({subgoal.target!r})"
    if kx == CONTAINER and kt == CONTAINER and is_cookware(x) and is_tableware(t):
        return WRONG_KIND, f"cookware does not go {subgoal.relation} {subgoal.target!r}"
    return None


def _wrong_food(kitchen: _Kitchen, world: World, subgoal: Subgoal, step: Step) -> Found:
    """A catalogue food put in or heated in a toaster that is no bread, anything laid on a
    liquid, a liquid carried by hand onto a surface; where the recipe takes the step, it stands."""
    if kitchen.repeats[step] > 0:
        return None
    _, x, relation, t = step
    food, base = _food(world, x), _food(world, t)
    if food is not None and label_of(t).split()[-1:] == ["toaster"] and food.kind != "bread":
        return WRONG_FOOD, f"a toaster toasts bread, not {subgoal.object!r}"
    if relation == "on" and base is not None and "liquid" in base.affordances:
        return WRONG_FOOD, f"{subgoal.target!r} is a liquid: nothing lies on it"
    if "pick-and-place" in step[0] and relation == "on" and food is not None \
            and "liquid" in food.affordances and world.kinds.get(t) != ITEM:
        return WRONG_FOOD, f"{subgoal.object!r} is a liquid, not carried by hand onto {subgoal.target!r}"
    return None


def _food(world: World, name: str) -> Ingredient | None:
    """The catalogue's entry for an ingredient of the world (None for a product, a typed
    name, a vessel)."""
    if world.kinds.get(name) != ITEM or name in world.products:
        return None
    return CATALOGUE.get(label_of(name))


def _idle_switches(world: World, gold: Sequence[Subgoal] | None, names: set[str]) -> Counter[str]:
    """How often the recipe itself switches each appliance on and off with nothing worked in
    or on it between (FOON turns the faucet on and off to wash what it names nowhere)."""
    if not gold:
        return Counter()
    _, idle_ons = _replay(world, gold, names, None, Counter())
    return Counter(_resolved(world, gold[on])[1] for on in idle_ons)


def _idle_since(kitchen: _Kitchen, step: Step) -> int | None:
    """The step that switched on the appliance `step` switches off, where nothing was worked
    in or on it since, beyond the times the recipe itself does so; None otherwise."""
    actions, x, relation, _ = step
    if "switch" not in actions or relation != "off" or x not in kitchen.switched_on:
        return None
    on = kitchen.switched_on[x]
    if kitchen.worked.get(x, -1) > on:
        return None
    if kitchen.idle_allowed[x] > 0:
        kitchen.idle_allowed[x] -= 1
        return None
    return on


def _left_on_idle(kitchen: _Kitchen) -> list[int]:
    """The steps that switched on an appliance the plan leaves on, nothing worked in or on it
    since, beyond the times the recipe itself does so (the oven of a garlic toast the
    toaster made instead)."""
    idle = []
    for appliance, on in kitchen.switched_on.items():
        if appliance not in kitchen.powered or kitchen.worked.get(appliance, -1) > on:
            continue
        if kitchen.idle_allowed[appliance] > 0:
            kitchen.idle_allowed[appliance] -= 1
        else:
            idle.append(on)
    return idle


def _mark_worked(kitchen: _Kitchen, world: World, index: int, places: Iterable[str]) -> None:
    """Each appliance among `places` (where a step's thing came from and went), or whose part
    one is (the food processor's bowl), was worked at step `index`."""
    for place in places:
        if world.kinds.get(place) == APPLIANCE:
            kitchen.worked[place] = index
        for appliance in kitchen.switched_on:
            if label_of(place).startswith(label_of(appliance) + " "):
                kitchen.worked[appliance] = index


def _rests_on(kitchen: _Kitchen, place: str) -> list[str]:
    """`place` and what it lies in or on, in turn: the pan, then the stove."""
    chain = [place]
    while len(chain) < MAX_STACK and (below := kitchen.where.get(chain[-1])) and below not in chain:
        chain.append(below)
    return chain


def _gone(kitchen: _Kitchen, subgoal: Subgoal, step: Step) -> Found:
    x = step[1]
    product = kitchen.consumed.get(x)
    if product is None or kitchen.refills[x] > 0:
        return None
    return USED_AFTER_CONSUMED, \
        f"{subgoal.object!r} went into the {product!r} at step {kitchen.made[product]}"


def _repeated(kitchen: _Kitchen, step: Step) -> Found:
    """A product acted on where its spent components were brought back after it was made:
    the recipe is being run again."""
    _, x, _, t = step
    if x in kitchen.made and t in kitchen.regathered.get(x, ()):
        return REPEATED_PRODUCT, f"makes the {x!r} again (first made at step {kitchen.made[x]})"
    return None


def _no_op(kitchen: _Kitchen, subgoal: Subgoal, step: Step) -> Found:
    if kitchen.repeats[step] > 0:
        return None  # the recipe itself takes this step (this often)
    actions, x, relation, t = step
    if "switch" in actions:
        on = x in kitchen.powered
        return (NO_OP, f"{subgoal.object!r} is already {relation}") \
            if (relation == "on") == on else None
    if "open" in actions:
        shut = x in kitchen.closed
        return (NO_OP, f"{subgoal.object!r} is already {relation}") \
            if (relation == "closed") == shut else None
    if "heat" in actions:
        return _reheated(kitchen, subgoal, x, t)
    here = kitchen.where.get(x) == t
    if set(actions) <= MOVING_SKILLS and here:
        return NO_OP, f"{subgoal.object!r} already lies {relation} {subgoal.target!r}"
    if "mix" in actions and here and x in kitchen.stirred \
            and kitchen.arrived.get(t, -1) <= kitchen.stirred[x]:  # nothing arrived after the stir
        return NO_OP, f"{subgoal.object!r} was stirred at step {kitchen.stirred[x]}, nothing added since"
    return None


def _reheated(kitchen: _Kitchen, subgoal: Subgoal, x: str, t: str) -> Found:
    """Heating what is cooked changes nothing, unless something went into its vessel or onto
    it, or the vessel moved (onto another heat source), since it was last heated: the
    onions cooked on with the garlic added, the omelette warmed under its cheese, the
    frittata finished in the oven."""
    if x not in kitchen.cooked:
        return None
    last = kitchen.heated.get(x)
    if last is not None and max(kitchen.arrived.get(t, -1), kitchen.arrived.get(x, -1),
                                kitchen.moved.get(t, -1)) > last:
        return None
    since = f" and nothing was added or moved since step {last}" if last is not None else ""
    return NO_OP, f"{subgoal.object!r} is already cooked{since}"


# ----------------------------------------------------------------------------- the effects


def _apply(kitchen: _Kitchen, world: World, index: int, step: Step) -> None:
    actions, x, relation, t = step
    kitchen.repeats[step] -= 1
    if "switch" in actions:
        (kitchen.powered.add if relation == "on" else kitchen.powered.discard)(x)
        if relation == "on":
            kitchen.switched_on[x] = index
        return
    came_from = kitchen.where.get(x, t)
    _mark_worked(kitchen, world, index, [*_rests_on(kitchen, came_from), *_rests_on(kitchen, t)])
    if "open" in actions:
        (kitchen.closed.add if relation == "closed" else kitchen.closed.discard)(x)
        return
    if x in kitchen.consumed:
        kitchen.refills[x] -= 1
        if kitchen.refills[x] < 0:
            # A spent ingredient brought back marks where its product is being made again.
            kitchen.regathered.setdefault(kitchen.consumed[x], set()).add(t)
            return
    if x in world.products and x not in kitchen.made:
        kitchen.made[x] = index
        for component in world.products[x]:
            kitchen.consumed.setdefault(world.resolve(component) or component, x)
    if kitchen.where.get(x) != t:
        kitchen.where[x] = t
        kitchen.arrived[t] = index
        kitchen.moved[x] = index
    if "mix" in actions:
        kitchen.stirred[x] = index
    if "heat" in actions:
        kitchen.cooked.add(x)
        kitchen.heated[x] = index

"""Step lines lifted into a FOON recipe: what a converter writes becomes a Recipe.

A recipe given as text reaches the planner as step lines (`domains.steps`), one action a
cook would name each. `lift_recipe` turns them into functional units written as the
project's own recipes are (`domains/cooking/recipes/*.txt`), over a simulated kitchen that
knows where each thing lies, what each vessel holds, which packages are closed, which
appliances are on and which products exist, so that the units chain as FOON requires:

- a move (place, pour, crack, sprinkle, scoop, spread, serve, ...) takes each object out
  of where it lies (an ingredient starts in its package, `domains.cooking.pantry`, in the
  form the project's recipes give it) to the target: one unit per object, since the robot
  moves one thing at a time, named as those recipes name it (`move_name`);
- a work step (cut, mix, heat, ...) works its objects at the target; an object lying
  elsewhere is first put there, a vessel to be heated is first put on (or in) its heat
  source and the source switched on; the objects take the verb's participle as a state,
  or, with `=> product`, become the product (a mixture is made of all its vessel holds);
- a switch (turn on, preheat, turn off) names an appliance as object and target; an open
  or close names what the container holds (or the container) as object, the container
  as target; a wait (rest, cool, chill) lets time pass;
- tools come with the verb (a whisk to whisk, a peeler to peel, a knife to cut, a spoon
  to scoop) from the kitchen; a heat source the steps leave on is switched off after
  its last use; the food of the last unit that has any is the dish (FOON's goal mark).

Every line that cannot be done raises `LiftError`, naming the line and why (`Why`): these
are the checks by which a converter's output is discarded, so none of them is lenient.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

from domains.cooking.catalogue import Ingredient
from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.cooking.pantry import Typing, catalogue_typing, start_state
from domains.cooking.recipes import motion_vocabulary, starting_forms
from domains.errors import InvalidInputError
from domains.foon.model import FunctionalUnit, ObjectNode, State, Subgraph
from domains.foon.reading import Place
from domains.kinds import (
    APPLIANCE,
    APPLIANCE_WORDS,
    CONTAINER,
    HEAT_SOURCE_FOR_CATEGORY,
    ITEM,
    SKILL_TOOL_CATEGORIES,
    TABLE,
    TOOL,
    TOOL_WORDS,
    VESSEL_WORDS,
    heat_relation,
    tool_skills,
)
from domains.motions import MotionReading, lemma, read_motion
from domains.pddl.goal import CANONICAL_STATES
from domains.recipe import Recipe
from domains.skills import MOVING_SKILLS, TOOL_SKILLS
from domains.steps import StepLine

ASSUMED = ("Assumed",)
SURFACE = "surface"  # the table: things lie on it, it lists nothing
DISH_MARK = 1  # FOON-111's goal mark on the finished dish's node
WORK_SKILLS = frozenset({"cut", "mix", "heat"})
# Verbs that say which way a switch or a lid goes; any other switch turns on, any other
# lid verb opens.
OFF_WORDS = frozenset({"off"})
CLOSE_VERBS = frozenset({"close", "cover", "seal", "wrap", "screw", "tuck"})
# Moves that change the form of what they move: an egg is cracked into the bowl.
FORMING_MOVES = frozenset({"crack", "squeeze"})
# FOON reads "chill" as a move into the refrigerator; this kitchen has none, so chilling
# is letting time pass, the wait FOON calls "refrigerate".
WAIT_SPELLINGS = {"chill": "refrigerate"}
# The forms a skill ends: a cut ends a whole (a whole banana is peeled, a block of cheese
# grated), heat ends raw (the bacon fried is no longer raw, the butter melted no stick).
ENDED_FORMS = {"cut": frozenset({"whole", "block", "leaf", "clove"}),
               "heat": frozenset({"raw", "uncooked", "frozen", "stick", "solid"})}
# The canonical state of each skill's work (`domains.pddl.goal`): what a verb whose own
# participle the world does not know leaves ("heat" leaves it cooked), and what any mixing
# leaves, as FOON writes it.
SKILL_STATES = {"cut": "cut", "heat": "cooked", "mix": "mixed"}
PEELED = "peeled"  # a peel takes the skin, not the shape: a later cut keeps it
# Tools a verb names, by the words of the kitchen tool's name or category, best first.
VERB_TOOLS: dict[str, tuple[str, ...]] = {
    "peel": ("peeler",), "grate": ("grater",), "zest": ("zester", "grater"),
    "whisk": ("whisk",), "beat": ("whisk",), "whip": ("whisk",), "ladle": ("ladle",),
    "mash": ("masher", "fork"), "fold": ("spatula",), "toss": ("spoon", "fork"),
    "brush": ("brush",), "spread": ("knife", "spatula"), "stir": ("spoon",),
    "scoop": ("spoon",), "spoon": ("spoon",)}
_IRREGULAR = {"cut": "cut", "beat": "beaten", "grind": "ground", "shred": "shredded",
              "split": "split", "tear": "torn", "fry": "fried", "dry": "dried"}


class LiftError(InvalidInputError):
    """A step line that cannot be lifted; the message names the line and the reason."""

    def __init__(self, where: str, reason: str) -> None:
        super().__init__(f"{where}: {reason}")
        self.reason = reason


class Why:
    """The reasons a lift fails, as the start of each message (tests match on them)."""

    UNKNOWN = "names"                 # ... 'x', which is no ingredient, kitchen object or product
    NOT_IN_KITCHEN = "needs"          # ... 'x', a kitchen object this kitchen lacks
    MADE_TWICE = "makes"              # ... 'x' a second time / a name already taken
    NO_CHANGE = "changes nothing"
    GONE = "uses"                     # ... 'x' after it went into 'y'
    UNUSED = "never uses"
    NO_SKILL = "no robot skill does"
    WRONG_KIND = "cannot"


def participle(verb: str) -> str:
    """The state a verb leaves ("slice" -> "sliced", "chop" -> "chopped", "fry" ->
    "fried", "beat" -> "beaten"), from the verb's first word."""
    word = lemma(verb.split()[0])
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    if word.endswith("e"):
        return word + "d"
    if word.endswith("y") and len(word) > 2 and word[-2] not in "aeiou":
        return word[:-1] + "ied"
    vowels = "aeiou"
    if len(word) <= 4 and len(word) >= 3 and word[-1] not in vowels + "wxy" \
            and word[-2] in vowels and word[-3] not in vowels:
        return word + word[-1] + "ed"
    return word + "ed"


def move_name(verb: str, reading: MotionReading) -> str:
    """The knowledge base's name for a move: the verb itself where the project's recipes
    use it as a motion (pour, sprinkle, crack, drizzle, serve, ladle) or where it changes
    the form of what it moves (squeeze), else the name of its one moving skill ("place",
    "put", "transfer" are pick-and-place, "spoon" is scoop), as those recipes write it."""
    skills = set(reading.skills)
    if verb in motion_vocabulary() or lemma(verb.split()[0]) in FORMING_MOVES \
            or len(skills) != 1 or not skills <= MOVING_SKILLS:
        return verb
    return skills.pop()


def work_state(verb: str, skills: set[str]) -> str:
    """The state a work step leaves: "mixed" for any mixing, else the verb's participle
    where the world knows it as a state ("fried", "sliced"), else its skill's ("cooked")."""
    if skills == {"mix"}:
        return SKILL_STATES["mix"]
    word = participle(verb)
    if word in CANONICAL_STATES:
        return word
    return next(SKILL_STATES[s] for s in ("heat", "cut", "mix") if s in skills)


@dataclass
class _Kitchen:
    """The kitchen as the units so far leave it. Names are ingredients, products, kitchen
    objects and package keys (`pkg:` and the ingredient it holds: every ingredient has
    its own package, though FOON names two bags both "bag")."""

    kitchen: Kitchen
    form: dict[str, list[str]] = field(default_factory=dict)      # item -> its states
    where: dict[str, Place] = field(default_factory=dict)         # thing -> where it lies
    holds: dict[str, list[str]] = field(default_factory=dict)     # holder -> what is in it
    closed: set[str] = field(default_factory=set)
    powered: set[str] = field(default_factory=set)
    gone: dict[str, str] = field(default_factory=dict)            # item -> product it went into
    products: list[str] = field(default_factory=list)
    labels: dict[str, str] = field(default_factory=dict)          # package key -> its label

    def kind(self, name: str) -> str | None:
        """ITEM for food (ingredients and products), the kitchen's kind for its objects,
        CONTAINER for packages; None for a name the kitchen has nothing of."""
        if name in self.form:
            return "item"
        if name in self.labels:
            return CONTAINER
        if name == TABLE:
            return SURFACE
        if name in self.kitchen:
            return self.kitchen.get(name).kind
        return None

    def is_holder(self, name: str) -> bool:
        """What lists its contents in FOON: vessels, packages, a spoon that measured
        something out, the appliances that are no heat source (a blender) and a heat
        source that food lies in itself (bread in the toaster); a stove under a pan or an
        oven around a tray does not."""
        kind = self.kind(name)
        if kind == CONTAINER:
            return True
        if kind == TOOL:
            return name in self.holds
        return kind == APPLIANCE and (not self.kitchen.get(name).is_heat_source
                                      or any(self.kind(c) == "item" for c in self.holds.get(name, ())))

    def label(self, name: str) -> str:
        return self.labels.get(name, name)

    def lies(self, name: str) -> Place | None:
        """Where a thing lies; a kitchen vessel no step has moved stands on the table."""
        if name in self.where:
            return self.where[name]
        return ("on", TABLE) if self.kind(name) == CONTAINER else None

    def put(self, name: str, place: Place) -> None:
        before = self.where.get(name)
        if before is not None and name in self.holds.get(before[1], []):
            self.holds[before[1]].remove(name)
        self.where[name] = place
        if self.kind(place[1]) in (TOOL, APPLIANCE):  # a spoon measures out, a toaster toasts
            self.holds.setdefault(place[1], []).append(name)
        elif self.is_holder(place[1]):
            self.holds.setdefault(place[1], []).append(name)

    def node(self, name: str, moves: bool = False) -> ObjectNode:
        """`name` as an object node in its current states: food's form, a lid or power
        setting, where it lies, and what it holds (or that it is empty)."""
        states = [State(s) for s in self.form.get(name, ())]
        kind = self.kind(name)
        if name in self.closed:
            states.append(State("closed"))
        if kind == APPLIANCE:
            states.insert(0, State("on" if name in self.powered else "off"))
        if name in self.where:
            relation, place = self.where[name]
            states.append(State(relation, self.label(place)))
        if self.is_holder(name):
            inside = tuple(self.label(c) for c in self.holds.get(name, ()))
            states.append(State("contains", contents=inside) if inside else State("empty"))
        return ObjectNode(self.label(name), tuple(states), moves)


class _Lifter:
    """Lifts one recipe's step lines, one at a time, into `units`."""

    def __init__(self, ingredients: Sequence[str], kitchen: Kitchen, typing: Typing,
                 sealed: Iterable[str] = ()) -> None:
        self.state = _Kitchen(kitchen)
        self.kitchen = kitchen
        self.ingredients = tuple(ingredients)
        self.used: set[str] = set()
        self.units: list[FunctionalUnit] = []
        self.mentioned: dict[str, int] = {}   # appliance -> the last unit that shows it
        self.renamed: dict[str, str] = {}     # a waited-on item -> its later name
        self.where = ""
        typed = {name: typing(name) for name in self.ingredients}
        self.kinds = {name: entry.kind for name, entry in typed.items()}
        # What pours out of its package: liquids and granules (a lemon is pourable for its
        # juice, but it is picked up whole).
        self.pourable = {name for name, entry in typed.items()
                         if entry.affordances & {"liquid", "granular"}}
        for name in self.ingredients:
            self._stock(name, typed[name])
        self.state.closed |= {f"pkg:{name}" for name in sealed}

    def _stock(self, name: str, ingredient: Ingredient) -> None:
        """An ingredient in its package, in the form its typing gives it."""
        state = self.state
        key = f"pkg:{name}"
        state.labels[key] = ingredient.package
        state.form[name] = list(starting_forms().get(name) or (start_state(ingredient),))
        state.put(name, ("in", key))

    # --------------------------------------------------------------- checks and names

    def fail(self, reason: str) -> LiftError:
        return LiftError(self.where, reason)

    def known(self, name: str) -> str:
        """The thing a step's name stands for; LiftError when nothing of the recipe, the
        kitchen or the products made so far has the name, or it went into a product."""
        name = self.renamed.get(name, name)
        state = self.state
        if name in state.gone:
            raise self.fail(f"{Why.GONE} {name!r} after it went into {state.gone[name]!r}")
        if name in state.form:
            if name in self.ingredients:
                self.used.add(name)
            return name
        if name in self.kitchen or name == TABLE:
            return name
        words = set(name.split())
        if words & (VESSEL_WORDS | TOOL_WORDS) or any(w in name for w in APPLIANCE_WORDS):
            raise self.fail(f"{Why.NOT_IN_KITCHEN} {name!r}, a kitchen object this kitchen "
                            f"lacks (it has {', '.join(self.kitchen.names())})")
        raise self.fail(f"{Why.UNKNOWN} {name!r}, which is no ingredient, kitchen object or "
                        "product made earlier")

    def food(self, name: str) -> str:
        thing = self.known(name)
        if self.state.kind(thing) != "item":
            raise self.fail(f"{Why.WRONG_KIND} work {name!r} as food: it is a "
                            f"{self.state.kind(thing)}")
        return thing

    def movable(self, name: str) -> str:
        thing = self.known(name)
        if self.state.kind(thing) in (TOOL, APPLIANCE):
            raise self.fail(f"{Why.WRONG_KIND} move {name!r}: a {self.state.kind(thing)} "
                            "is held or stands, it is never put somewhere")
        return thing

    def place(self, name: str) -> str:
        thing = self.known(name)
        if self.state.kind(thing) == TOOL and "scoop" not in tool_skills(thing):
            raise self.fail(f"{Why.WRONG_KIND} put anything in or on {name!r}: it is a tool "
                            "that holds nothing")
        return thing

    def new_product(self, name: str) -> str:
        state = self.state
        if name in state.products:
            raise self.fail(f"{Why.MADE_TWICE} {name!r} a second time")
        if name in state.form or name in state.gone or name in self.kitchen or name == TABLE:
            raise self.fail(f"{Why.MADE_TWICE} {name!r}, a name the recipe already has")
        return name

    # --------------------------------------------------------------- units

    def add(self, inputs: Iterable[ObjectNode], motion: str, outputs: Iterable[ObjectNode]) -> None:
        unit = FunctionalUnit(tuple(inputs), motion, tuple(outputs), ASSUMED)
        for label in self.in_use(unit):
            self.mentioned[label] = len(self.units)
        self.units.append(unit)

    def in_use(self, unit: FunctionalUnit) -> set[str]:
        """The appliances `unit` uses: one a working unit names or works food in or under
        (the smoothie blended in the blender, the milk stirred in the pot on the stove), one
        a move puts something in or on (the pan into the oven). Pouring the smoothie out of
        the blender is no use of the blender."""
        reading = read_motion(unit.motion)
        if reading is not None and set(reading.skills) <= MOVING_SKILLS:
            places = {node.location[1] for node in unit.outputs if node.moves and node.location}
        else:
            nodes = (*unit.inputs, *unit.outputs)
            vessels = {node.location[1] for node in nodes
                       if node.location and self.state.kind(node.label) == ITEM}
            under = {lies[1] for vessel in vessels if (lies := self.state.lies(vessel))}
            places = {node.label for node in nodes} | vessels | under
        return {label for label in places if self.state.kind(label) == APPLIANCE}

    def tool(self, verb: str, skills: Iterable[str], food: str | None) -> list[ObjectNode]:
        """The kitchen tool the verb works with, if its skills need one: the one the verb
        names (a whisk to whisk), else the first of the skill's categories; for a cut, a
        knife named after the food's kind where the kitchen has one (a bread knife)."""
        needed = [s for s in skills if s in TOOL_SKILLS]
        if not needed:
            return []
        tools = [o for o in self.kitchen.objects if o.kind == TOOL]
        wanted = VERB_TOOLS.get(lemma(verb.split()[0]), ()) \
            + SKILL_TOOL_CATEGORIES.get(needed[0], ())
        for word in wanted:
            found = [o for o in tools if o.category == word or word in o.name.split()]
            if found:
                kind_word = self.kinds.get(food) if food else None
                named = [o for o in found if kind_word and kind_word in o.name.split()]
                plain = [o for o in found if o.name == word]
                return [ObjectNode((named or plain or found)[0].name)]
        raise self.fail(f"{Why.NO_SKILL} {verb!r} here: the kitchen has no tool to {needed[0]}")

    def heat_source(self, verb: str, target: str) -> str:
        """Where a vessel is heated: the heat source it lies on or in, else the one the
        verb names (bake in the oven, toast in the toaster), else the one for the vessel's
        category (a pan on the stove, a tray in the oven)."""
        state, kitchen = self.state, self.kitchen
        if state.kind(target) == APPLIANCE:
            if not kitchen.get(target).is_heat_source:
                raise self.fail(f"{Why.WRONG_KIND} heat in {target!r}: it is no heat source")
            return target
        lies = state.where.get(target)
        if lies is not None and lies[1] in kitchen and kitchen.get(lies[1]).is_heat_source:
            return lies[1]
        verb_word = lemma(verb.split()[0])
        category = _VERB_HEAT_SOURCES.get(verb_word)
        if category is None and target in kitchen:
            category = HEAT_SOURCE_FOR_CATEGORY.get(kitchen.get(target).category)
        sources = [o.name for o in kitchen.objects if o.category == category]
        if not sources:
            raise self.fail(f"{Why.WRONG_KIND} heat {target!r}: no heat source of this "
                            "kitchen takes it")
        return sources[0]

    def switch(self, appliance: str, on: bool, motion: str | None = None) -> None:
        state = self.state
        before = state.node(appliance, moves=True)
        (state.powered.add if on else state.powered.discard)(appliance)
        self.add([before], motion or ("turn on" if on else "turn off"),
                 [state.node(appliance, moves=True)])

    def move(self, thing: str, relation: str, target: str, motion: str,
             tools: Sequence[ObjectNode] = ()) -> None:
        """One unit: `thing` out of where it lies to `relation` `target`, with `tools`."""
        state = self.state
        source = state.where.get(thing, (None, None))[1]
        inputs = [state.node(thing, moves=True)]
        if source is not None and state.is_holder(source):
            inputs.append(state.node(source))
        if target != source and state.kind(target) in (CONTAINER, APPLIANCE, "item"):
            inputs.append(state.node(target))
        state.put(thing, (relation, target))
        if lemma(motion.split()[0]) in FORMING_MOVES:
            self.state.form[thing] = [participle(motion)]
        inputs += tools
        outputs = [state.node(thing, moves=True)]
        if source is not None and state.is_holder(source):
            outputs.append(state.node(source))
        if state.is_holder(target) and state.kind(target) == CONTAINER \
                or state.kind(target) == APPLIANCE and state.is_holder(target):
            outputs.append(state.node(target))
        self.add(inputs, motion, outputs)

    def take_state(self, item: str, word: str, skills: set[str]) -> None:
        """`item` in the state a work step leaves: a cut's state comes first and ends the
        item's whole form and an earlier cut's shape (sliced bread halved is halved); a
        heat's or a mix's comes last, and heat ends a raw form."""
        ended = set().union(*(ENDED_FORMS.get(s, ()) for s in skills))
        if "cut" in skills and word != PEELED:
            ended |= {s for s in self.state.form[item] if CANONICAL_STATES.get(s) == "cut"
                      and s != PEELED}
        form = [s for s in self.state.form[item] if s not in ended and s != word]
        self.state.form[item] = [word, *form] if "cut" in skills else [*form, word]

    # --------------------------------------------------------------- step lines

    def lift(self, number: int, step: StepLine) -> None:
        self.where = f"step {number} ({step})"
        verb = step.verb
        spelled = WAIT_SPELLINGS.get(lemma(verb.split()[0]))
        reading = read_motion(verb, self.pours(step))
        if reading is None:
            raise self.fail(f"{Why.NO_SKILL} {verb!r}: it is no cooking verb the robot knows")
        if spelled is not None or reading.wait:
            return self.wait(step, spelled or verb)
        skills = set(reading.skills)
        if "switch" in skills:
            return self.switch_step(step, reading)
        if "open" in skills:
            return self.open_step(step)
        if skills & MOVING_SKILLS and self.moves_anything(step):
            return self.move_step(step, skills, move_name(verb, reading))
        if skills & MOVING_SKILLS and step.product:
            return self.assemble(step, skills, move_name(verb, reading))
        if skills & WORK_SKILLS:
            return self.work_step(step, skills)
        raise self.fail(f"{Why.NO_CHANGE}: {step.objects[0]!r} already lies {step.relation} "
                        f"{step.target!r}")

    def pours(self, step: StepLine) -> bool:
        """Whether the step's first object comes out of a vessel (what "add" pours)."""
        name = self.renamed.get(step.objects[0], step.objects[0])
        lies = self.state.where.get(name)
        return lies is not None and lies[0] == "in"

    def moves_anything(self, step: StepLine) -> bool:
        target = self.renamed.get(step.target, step.target)
        return any(self.state.lies(self.renamed.get(o, o)) != (step.relation, target)
                   for o in step.objects)

    def switch_step(self, step: StepLine, reading: MotionReading) -> None:
        on = not OFF_WORDS & set(step.verb.split())
        for name in step.objects:
            thing = self.known(name)
            if self.state.kind(thing) != APPLIANCE:
                raise self.fail(f"{Why.WRONG_KIND} switch {name!r}: it is no appliance")
            if step.target != thing:
                raise self.fail(f"{Why.WRONG_KIND} switch {name!r} by {step.target!r}: a switch "
                                "names the appliance as its target")
            if (thing in self.state.powered) == on:
                raise self.fail(f"{Why.NO_CHANGE}: {name!r} is already {'on' if on else 'off'}")
            self.switch(thing, on, step.verb)
        if step.product:
            raise self.fail(f"{Why.WRONG_KIND} make {step.product!r} by a switch")

    def open_step(self, step: StepLine) -> None:
        state = self.state
        close = lemma(step.verb.split()[0]) in CLOSE_VERBS
        holders = set()
        for name in step.objects:
            thing = self.package(name) or self.known(name)
            holder = thing if state.is_holder(thing) else state.where.get(thing, (None, None))[1]
            # A package is the lifter's own word: "the tin" of tuna is the can it is in.
            named = state.label(holder) == step.target if holder is not None else False
            if holder is None or not named and not (
                    holder in state.labels and step.target not in self.kitchen
                    and set(step.target.split()) & VESSEL_WORDS):
                raise self.fail(f"{Why.WRONG_KIND} {step.verb} {step.target!r} for {name!r}: "
                                f"{name!r} does not lie in it")
            holders.add(holder)
        for holder in sorted(holders):
            if (holder in state.closed) == close:
                raise self.fail(f"{Why.NO_CHANGE}: {step.target!r} is already "
                                f"{'closed' if close else 'open'}")
            before = state.node(holder, moves=True)
            (state.closed.add if close else state.closed.discard)(holder)
            after = state.node(holder, moves=True)
            if not close:
                after = replace(after, states=(State("open"), *after.states))
            self.add([before], step.verb, [after])
        if step.product:
            raise self.fail(f"{Why.WRONG_KIND} make {step.product!r} by opening or closing")

    def package(self, name: str) -> str | None:
        """The one package labelled `name` that still holds its ingredient, if one does."""
        state = self.state
        found = [key for key, label in state.labels.items() if label == name and state.holds.get(key)]
        return found[0] if len(found) == 1 and name not in self.kitchen else None

    def wait(self, step: StepLine, motion: str) -> None:
        """Time passes: the objects are where they were; a product named is the one food
        that waited, under its new name from here on."""
        things = [self.food(name) for name in step.objects]
        before = [self.state.node(t, moves=True) for t in things]
        after = before
        if step.product:
            if len(things) != 1:
                raise self.fail(f"{Why.WRONG_KIND} make {step.product!r} by waiting on "
                                "several things")
            product = self.new_product(step.product)
            self.rename(things[0], product)
            after = [self.state.node(product, moves=True)]
        self.add(before, motion, after)

    def rename(self, old: str, new: str) -> None:
        state = self.state
        state.form[new] = state.form.pop(old)
        place = state.where.pop(old, None)
        if place is not None:
            holder = state.holds.get(place[1], [])
            holder[holder.index(old)] = new
            state.where[new] = place
        state.products.append(new)
        state.gone[old] = new
        self.renamed = {k: (new if v == old else v) for k, v in self.renamed.items()}

    def move_step(self, step: StepLine, skills: set[str], motion: str) -> None:
        """Each object moved to the target, as one unit named `motion`."""
        target = self.place(step.target)
        things = [self.movable(name) for name in step.objects]
        for thing in things:
            if thing == target:
                raise self.fail(f"{Why.WRONG_KIND} put {thing!r} {step.relation} itself")
            if self.state.lies(thing) == (step.relation, target):
                raise self.fail(f"{Why.NO_CHANGE}: {thing!r} already lies {step.relation} "
                                f"{step.target!r}")
            if self.state.kind(thing) == "item" and self.state.kind(target) == CONTAINER \
                    and target in self.state.labels:
                raise self.fail(f"{Why.WRONG_KIND} put {thing!r} into a package")
            self.move(thing, step.relation, target, motion, self.tool(step.verb, skills, thing))
        if step.product:
            self.make(step, things, target, skills, motion=motion)

    def assemble(self, step: StepLine, skills: set[str], motion: str) -> None:
        """A product put together where its parts already lie (the bread with its
        filling, on the plate, is a sandwich)."""
        target = self.place(step.target)
        things = [self.movable(name) for name in step.objects]
        inputs = [self.state.node(t, moves=True) for t in things]
        if self.state.kind(target) not in ("item", SURFACE):
            inputs.append(self.state.node(target))
        self.make(step, things, target, skills, inputs, motion)

    def work_step(self, step: StepLine, skills: set[str]) -> None:
        state = self.state
        target = self.place(step.target)
        things = [self.food(name) for name in step.objects]
        for thing in things:
            if state.where.get(thing) != (step.relation, target):
                self.move(thing, step.relation, target, self.reach_motion(thing))
        source = None
        if "heat" in skills:
            source = self.heat_source(step.verb, target)
            if source != target and state.where.get(target, (None, None))[1] != source:
                self.move(target, heat_relation(source), source, "pick-and-place")
            if source not in state.powered:
                self.switch(source, True)
        elif state.kind(target) == APPLIANCE and target not in state.powered:
            self.switch(target, True)  # a blender blends once it is on
        word = work_state(step.verb, skills)
        inputs = [state.node(t, moves=True) for t in things]
        if state.kind(target) not in ("item", SURFACE) and target != source:
            inputs.append(state.node(target))
        if source is not None:
            inputs.append(state.node(source))
        inputs += self.tool(step.verb, skills, things[0])
        if step.product:
            return self.make(step, things, target, skills, inputs)
        for thing in things:
            self.take_state(thing, word, skills)
        self.add(inputs, step.verb, [state.node(t, moves=True) for t in things])

    def reach_motion(self, thing: str) -> str:
        """How a thing is brought where a step works it: poured out of what it lies in
        where it pours, else picked and placed."""
        lies = self.state.where.get(thing)
        pours = thing in self.pourable and lies is not None and lies[0] == "in"
        return "pour" if pours else "pick-and-place"

    def make(self, step: StepLine, things: list[str], target: str, skills: set[str],
             inputs: list[ObjectNode] | None = None, motion: str | None = None) -> None:
        """The step's product, where its parts lie; they are gone into it from here on.
        Its parts are its objects, with, for a mixture, all the vessel holds (a bowl is
        mixed whole) and, for things laid on food, that food (the topping spooned onto
        the bread makes the bruschetta where the bread lies). Made by a move (`inputs`
        None), the product takes the place of the move's unit and lists its parts."""
        state = self.state
        assert step.product is not None
        product = self.new_product(step.product)
        onto_food = state.kind(target) == "item"
        if onto_food:
            parts, place = [target, *things], state.lies(target) or ("on", TABLE)
        else:
            inside = state.holds.get(target, []) if "mix" in skills else []
            parts = [c for c in inside if state.kind(c) == "item"]
            parts += [t for t in things if t not in parts]
            place = (step.relation, target)
        moved = inputs is None
        if inputs is None:
            last = self.units.pop()
            inputs = list(last.inputs)
            outputs = [n for n in last.outputs if n.label != state.label(place[1])]
        else:
            outputs = []
            inputs += [state.node(c) for c in parts if c not in things]
        for part in parts:
            state.gone[part] = product
            lies = state.where.pop(part, None)
            if lies is not None and part in state.holds.get(lies[1], []):
                state.holds[lies[1]].remove(part)
        state.form[product] = [work_state(step.verb, skills)] if skills & WORK_SKILLS else []
        state.products.append(product)
        state.put(product, place)
        node = state.node(product, moves=True)
        if moved or not state.is_holder(place[1]):
            contents = State("contains", contents=tuple(state.label(p) for p in parts))
            node = replace(node, states=node.states + (contents,))
        outputs = [node, *outputs]
        if state.is_holder(place[1]):
            outputs.append(state.node(place[1]))
        self.add(inputs, motion or step.verb, outputs)

    # --------------------------------------------------------------- the end

    def finish(self, unused: Iterable[str]) -> tuple[FunctionalUnit, ...]:
        said_unused = set(unused)
        for name in said_unused:
            if name not in self.ingredients:
                raise LiftError("the recipe", f"{Why.UNKNOWN} {name!r} as unused, which is no "
                                              "ingredient of it")
            if name in self.used:
                raise LiftError("the recipe", f"says {name!r} is unused, yet a step uses it")
        missing = [n for n in self.ingredients if n not in self.used and n not in said_unused]
        if missing:
            raise LiftError("the recipe", f"{Why.UNUSED} {', '.join(map(repr, missing))} "
                                          "(name it unused if the recipe does not need it)")
        if not self.units:
            raise LiftError("the recipe", "has no step that does anything")
        self.switch_off_left_on()
        return tuple(_marked_dish(self.units, self.state))

    def switch_off_left_on(self) -> None:
        """What the steps switched on and left on is switched off after its last use,
        latest first so that earlier positions stay put."""
        left_on = sorted(self.state.powered, key=lambda a: -self.mentioned.get(a, -1))
        for appliance in left_on:
            at = self.mentioned.get(appliance, len(self.units) - 1) + 1
            before = self.state.node(appliance, moves=True)
            self.state.powered.discard(appliance)
            unit = FunctionalUnit((before,), "turn off", (self.state.node(appliance, moves=True),),
                                  ASSUMED)
            self.units.insert(at, unit)


_VERB_HEAT_SOURCES = {"bake": "oven", "roast": "oven", "broil": "oven", "toast": "toaster",
                      "microwave": "microwave"}


def _marked_dish(units: list[FunctionalUnit], state: _Kitchen) -> list[FunctionalUnit]:
    """The units with FOON's goal mark on the finished dish, whatever switch-off follows:
    the food outputs of the last unit that has any, the product where it makes one."""
    for index in range(len(units) - 1, -1, -1):
        unit = units[index]
        food = {n.label for n in unit.outputs if state.kind(n.label) == "item"}
        made = food - {n.label for n in unit.inputs}
        if food:
            dish = made or food
            marked = tuple(replace(n, goal_mark=DISH_MARK) if n.label in dish else n
                           for n in unit.outputs)
            units[index] = replace(units[index], outputs=marked)
            break
    return units


def _opened_first(steps: Sequence[StepLine], ingredients: Sequence[str]) -> set[str]:
    """The ingredients whose first step opens their package: it starts closed."""
    first: dict[str, StepLine] = {}
    for step in steps:
        for name in step.objects:
            first.setdefault(name, step)
    return {name for name in ingredients if name in first
            and read_motion(first[name].verb) is not None
            and read_motion(first[name].verb).skills == ("open",)  # type: ignore[union-attr]
            and lemma(first[name].verb.split()[0]) not in CLOSE_VERBS}


def lift_recipe(title: str, ingredients: Sequence[str], steps: Sequence[StepLine],
                kitchen: Kitchen = DEFAULT_KITCHEN, *, typing: Typing = catalogue_typing,
                unused: Iterable[str] = ()) -> Recipe:
    """The recipe `title` whose method is `steps`, as FOON units (see the module's
    docstring). `typing` says what an ingredient is (the catalogue's entry, else one by
    its name's words); `unused` names ingredients the recipe says it does not need.
    Raises LiftError naming the first step line that cannot be done, and why."""
    names = [str(n) for n in ingredients]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise LiftError("the ingredients", f"{Why.MADE_TWICE.replace('makes', 'name')} "
                                           f"{twice[0]!r} twice")
    clash = [n for n in names if n in kitchen]
    if clash:
        raise LiftError("the ingredients", f"{Why.WRONG_KIND} name {clash[0]!r} as an "
                                           "ingredient: it is a kitchen object")
    if not steps:
        raise LiftError("the recipe", "has no step lines")
    lifter = _Lifter(names, kitchen, typing, _opened_first(steps, names))
    for number, step in enumerate(steps, start=1):
        lifter.lift(number, step)
    units = lifter.finish(unused)
    comments = (f"# recipe: {title}", "# lifted from step lines")
    return Recipe(title, Subgraph(title, units, comments))

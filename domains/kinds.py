"""What a thing in a recipe is: the one answer every layer reads.

A label of a FOON subgraph is food (an ingredient or a product), a vessel (something that
holds food: a bowl, a pan, a sheet of foil), a tool (held while the robot works: a knife, a
spoon) or an appliance (switched on or off: a stove, a blender). Two kinds of evidence
decide it, in this order:

- the kitchen, where it names the thing (its objects have a kind and a category);
- the words of the label ("mixing bowl" is a vessel, "bread knife" a tool, "blender lid" a
  part of a blender, not the blender), from the word lists below;
- how the recipe uses the label (`classify`): what holds things, what is held or lies
  somewhere, what a unit makes, what is ever switched.

Each question a caller asks is one predicate of `Kinds` or one function here, so that the
derivation of subgoals, the planning world, the progress lines and the motion checker
agree on what a thing is.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from domains.foon.model import ObjectNode, Subgraph

if TYPE_CHECKING:
    from domains.cooking.kitchen import Kitchen

# The four kinds of thing the planning world has.
ITEM = "item"             # an ingredient or a product
CONTAINER = "container"   # holds ingredients: bowls, pans, pots, plates, cups, boards
TOOL = "tool"             # held to act on an ingredient: knives, spoons, whisks
APPLIANCE = "appliance"   # switched on or off; some heat what is on or in them

TABLE = "table"  # where something lies that FOON never places

# States that say whether an appliance is switched on; "on" with no [x] is power, not place.
POWER_ON = frozenset({"on", "preheated", "turned on", "lit"})
POWER_OFF = frozenset({"off", "off (ready)", "turned off"})
LID_OPEN = frozenset({"open", "opened", "uncovered", "unwrapped", "unsealed"})
LID_CLOSED = frozenset({"closed", "covered", "wrapped", "sealed"})

HEAT_SOURCE_WORDS = ("stove", "oven", "microwave", "toaster", "grill", "griddle", "burner",
                     "cooker", "fryer", "waffle", "stovetop", "hot plate", "kettle", "broiler")
APPLIANCE_WORDS = (*HEAT_SOURCE_WORDS, "blender", "mixer", "processor")
# Things go into these heat sources and onto the others (a stove, a grill).
HEAT_SOURCE_INSIDE_WORDS = ("oven", "microwave", "toaster", "fryer")
TOOL_WORDS = frozenset("knife cleaver grater peeler zester slicer scissors grinder spoon ladle "
                       "scoop whisk fork spatula masher chopsticks tongs brush".split())
# Words that make a label a vessel even when it lies somewhere (a pan on the stove);
# anything else that is held is food, even when it holds food (bread with mayonnaise).
VESSEL_WORDS = frozenset(
    "bowl pan pot tray plate cup jar board dish skillet glass mug bottle can bag box carton "
    "container packet package shaker sheet wok saucepan colander strainer jug pitcher ramekin "
    "mold mould tin basket lid foil paper wrap spoon ladle cooker blender processor oven stove "
    "microwave toaster grill griddle sink tub kettle measuring hand surface table counter "
    "rack steamer sieve casserole platter tumbler cutter mat bin squeezer juicer".split())
# Last words that make a label a part of the appliance it is named after (a blender lid, a
# food processor bowl): a lid or a vessel, never the machine itself.
PART_WORDS = frozenset("lid cover cup bowl jar pan pot rack tray plate door blade basket dish "
                       "sheet".split())
WORK_SURFACE_WORDS = ("board",)
# Cookware goes over the heat; tableware holds what is mixed or served. The first never goes
# into or onto the second (a frying pan in a mixing bowl, a pot on a plate).
COOKWARE_WORDS = ("pan", "pot", "skillet", "wok", "saucepan", "tray", "casserole")
TABLEWARE_WORDS = ("bowl", "cup", "glass", "mug", "jar", "plate")

# The skills a tool serves, by a word of its name.
TOOL_WORD_SKILLS: dict[str, tuple[str, ...]] = {
    "knife": ("cut", "spread"), "cleaver": ("cut",), "grater": ("cut",), "peeler": ("cut",),
    "zester": ("cut",), "slicer": ("cut",), "scissors": ("cut",), "grinder": ("cut",),
    "spoon": ("scoop", "mix"), "ladle": ("scoop",), "scoop": ("scoop",),
    "whisk": ("mix",), "fork": ("mix",), "spatula": ("mix", "spread"), "masher": ("mix",),
    "mixer": ("mix",), "blender": ("mix",), "chopsticks": ("mix",), "tongs": ("mix",),
    "brush": ("spread",),
}
# The kitchen tool categories the robot picks up for a skill, the first one it has.
SKILL_TOOL_CATEGORIES: dict[str, tuple[str, ...]] = {
    "cut": ("knife",), "spread": ("knife", "spatula"), "scoop": ("spoon",),
    "mix": ("spoon", "whisk", "spatula")}
# The kitchen's heat-source categories, and the one that heats a vessel of a category.
HEAT_SOURCE_CATEGORIES = frozenset({"stove", "oven", "toaster", "microwave", "grill"})
HEAT_SOURCE_FOR_CATEGORY = {"tray": "oven", "pan": "stove", "pot": "stove"}
WORK_SURFACE_CATEGORIES = frozenset({"board"})


# ----------------------------------------------------------------------------- by the words


def has_word(label: str, word: str) -> bool:
    """`word` is whole words of `label` ("grill" is in "grill pan", not "grilled shrimp")."""
    return f" {word} " in f" {label} "


def is_appliance_label(label: str) -> bool:
    """An appliance's name: ends with an appliance word ("hot plate", "toaster oven"), or
    holds one that no part word follows ("blender lid" is a lid, "waffle iron" a machine)."""
    if any(label == word or label.endswith(" " + word) for word in APPLIANCE_WORDS):
        return True
    return any(has_word(label, word) for word in APPLIANCE_WORDS) \
        and label.split()[-1] not in PART_WORDS


def is_tool_label(label: str) -> bool:
    """A utensil the robot holds while it works and never sets down as a step: a grater
    placed over a bowl, a spoon dipped in oil."""
    return bool(TOOL_WORDS & set(label.split())) and not is_appliance_label(label)


def is_heat_source_label(label: str) -> bool:
    """An appliance that heats, by its name (a stove, a toaster oven; not a grill pan)."""
    return is_appliance_label(label) and any(word in label for word in HEAT_SOURCE_WORDS)


def heat_relation(source: str) -> str:
    """Things go into an oven, a microwave or a toaster and onto a stove or a grill."""
    return "in" if any(word in source for word in HEAT_SOURCE_INSIDE_WORDS) else "on"


def label_of(instance: str) -> str:
    """The label an instance name stands for ("shaker#2" is a shaker)."""
    return instance.split("#", 1)[0]


def is_cookware(name: str) -> bool:
    return any(has_word(label_of(name), word) for word in COOKWARE_WORDS)


def is_tableware(name: str) -> bool:
    return any(has_word(label_of(name), word) for word in TABLEWARE_WORDS)


def tool_skills(name: str) -> frozenset[str]:
    """The skills a tool serves, by the words of its name; none for a part named after its
    machine (a blender lid, a mixer bowl)."""
    words = label_of(name).split()
    if words[-1] in PART_WORDS:
        return frozenset()
    return frozenset(skill for word, skills in TOOL_WORD_SKILLS.items() if word in words
                     for skill in skills)


# ----------------------------------------------------------------------------- by the kitchen


def is_heat_source(name: str, kitchen: Kitchen) -> bool:
    """A heat source of the planning world: the kitchen's category where the kitchen has the
    thing, else the words of its name."""
    label = label_of(name)
    if label in kitchen:
        return kitchen.get(label).is_heat_source
    return any(word in label for word in HEAT_SOURCE_WORDS)


def is_work_surface(name: str, kitchen: Kitchen) -> bool:
    """Where a knife may work: a board, by the kitchen's category or by its name."""
    label = label_of(name)
    if label in kitchen:
        return kitchen.get(label).category in WORK_SURFACE_CATEGORIES
    return any(word in label for word in WORK_SURFACE_WORDS)


# ----------------------------------------------------------------------------- by the recipe


def setting_names(node: ObjectNode) -> set[str]:
    """The state names that can be a power or lid setting: all but a place (`on [x]` is
    where a thing lies, `on` alone is power) and contents; `covered [lid]` counts."""
    return {s.name for s in node.states
            if not s.contents and not (s.relative and s.name in ("in", "on"))}


def says_off(node: ObjectNode) -> bool:
    return bool(setting_names(node) & POWER_OFF)


def _names_power(node: ObjectNode) -> bool:
    return bool(setting_names(node) & (POWER_ON | POWER_OFF))


@dataclass(frozen=True)
class Kinds:
    """How each label of one subgraph is used, gathered in one pass (`classify`), and what
    that makes it. The sets are the evidence; the predicates the answers."""

    labels: frozenset[str]      # every object node's label
    holders: frozenset[str]     # labels whose `contains {...}` lists something
    contained: frozenset[str]   # labels some `contains {...}` lists
    placed: frozenset[str]      # labels some node places `in [x]` or `on [x]`
    produced: frozenset[str]    # labels first seen as the output of a unit that lacks them
    switched: frozenset[str]    # labels some node gives a power setting
    braced: frozenset[str]      # labels any `{...}` lists (`contains`, `greased {oil}`, ...)
    brace_holders: frozenset[str]  # labels with any `{...}` state
    emptied: frozenset[str]     # labels some node calls `empty`

    @property
    def held(self) -> frozenset[str]:
        """What lies in or on something at some point."""
        return self.contained | self.placed

    def is_item(self, label: str) -> bool:
        """An ingredient or product: something that lies in or on a place at some point
        and is not named as a vessel or a tool (a grater set over a bowl is still a
        tool)."""
        return label in self.held and not VESSEL_WORDS & set(label.split()) \
            and not is_tool_label(label)

    def is_vessel(self, label: str) -> bool:
        """Holds food and is not food itself."""
        return label in self.holders and not self.is_item(label)

    def is_equipment(self, label: str) -> bool:
        """A vessel or a surface (a pan, a sheet of foil): something that holds things or
        lies somewhere and is neither food nor a tool."""
        return (label in self.holders or label in self.held) and not self.is_item(label) \
            and not is_tool_label(label)

    def is_food(self, label: str) -> bool:
        """Named inside some `contains {...}`: the recipe's raw ingredients and the
        intermediate products it puts somewhere. The proposer's ingredients and the dish
        are read by this, which needs no word list."""
        return label in self.contained

    def is_appliance(self, label: str) -> bool:
        """Switched somewhere in the recipe, or named as an appliance and never food."""
        return label in self.switched or (is_appliance_label(label) and not self.is_item(label))

    def heats_inside(self, label: str) -> bool:
        """A heat source that holds what it heats and lies in nothing (water in a kettle)
        is an appliance, as bread in a toaster is; a Dutch oven on the stove is a pot."""
        return label.endswith(HEAT_SOURCE_WORDS) and label not in self.held

    def traced_food(self, known: Iterable[str] = ()) -> frozenset[str]:
        """The labels a progress line follows: what any `{...}` lists or a unit makes,
        less vessels (ever `empty`, or holding while nothing holds or places them), and
        the labels among `known` food (an egg that is cracked, never held)."""
        vessels = self.emptied | (self.brace_holders - self.braced - self.placed)
        return frozenset(((self.braced | self.produced) - vessels) | (self.labels & set(known)))

    def world_kind(self, label: str, kitchen: Kitchen, products: Mapping[str, object]) -> str:
        """What the planning world makes of a label: the kitchen's kind where it has the
        thing; an appliance if it is ever switched; food if the recipe makes or holds it as
        food; a vessel; an appliance or tool by its words; else a surface FOON names only
        as a place."""
        if label in kitchen:
            return kitchen.get(label).kind
        if label in self.switched:
            return APPLIANCE
        if label in products or self.is_item(label):
            return ITEM
        if self.is_vessel(label) and not self.heats_inside(label):
            return CONTAINER
        if is_appliance_label(label):
            return APPLIANCE
        if tool_skills(label):
            return TOOL
        return CONTAINER


def _nodes(subgraph: Subgraph) -> Iterable[ObjectNode]:
    for unit in subgraph.units:
        yield from unit.inputs
        yield from unit.outputs


def classify(subgraph: Subgraph) -> Kinds:
    """The evidence of how `subgraph` uses each label."""
    labels: set[str] = set()
    holders: set[str] = set()
    contained: set[str] = set()
    placed: set[str] = set()
    switched: set[str] = set()
    braced: set[str] = set()
    brace_holders: set[str] = set()
    emptied: set[str] = set()
    for node in _nodes(subgraph):
        labels.add(node.label)
        if node.contents:
            holders.add(node.label)
            contained.update(node.contents)
        if node.location is not None:
            placed.add(node.label)
        if _names_power(node):
            switched.add(node.label)
        if node.state("empty"):
            emptied.add(node.label)
        inside = [label for s in node.states for label in s.contents]
        if inside:
            brace_holders.add(node.label)
            braced.update(inside)
    return Kinds(frozenset(labels), frozenset(holders), frozenset(contained),
                 frozenset(placed), _produced(subgraph), frozenset(switched),
                 frozenset(braced), frozenset(brace_holders), frozenset(emptied))


def _produced(subgraph: Subgraph) -> frozenset[str]:
    seen: set[str] = set()
    produced: set[str] = set()
    for unit in subgraph.units:
        inputs = {node.label for node in unit.inputs}
        produced |= {node.label for node in unit.outputs
                     if node.label not in seen and node.label not in inputs}
        seen |= inputs | {node.label for node in unit.outputs}
    return frozenset(produced)

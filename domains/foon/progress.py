"""Progress lines (Sakib, Paulius and Sun, 2022): each ingredient's ordered trace of
(physical state, location) and the motion applied to it, derived from a recipe's units,
and compared with FOON-111's gold lines.

The walk follows their definition: units in file order; an ingredient's own input node
gives (its physical states joined, its place) and the unit's motion; a container holding
ingredients gives each of them (the container's physical state, the container). What the
definition leaves open was settled by measuring agreement with the 81 gold files
(`tests/test_progress_lines.py` pins the figure):

- Food is what some object holds in a `{...}` list (`contains`, but also `greased {oil}`,
  `seasoned {salt}`) or what a unit makes, less vessels: objects ever `empty`, and holders
  that nothing holds or places; and any label the caller knows as an ingredient (the
  project's catalogue: an egg that is cracked, never held). Water is skipped, as food and
  as a holder.
- Only a non-food node passes its state on: a product's `contains {...}` lists what it is
  made of, not what lies in it. Anything held gets a line, so a baking tray in an oven
  traces the oven's states.
- A place is the last `in [x]` / `on [x]` state (`in [foil]`, then `in [oven]` once baked);
  "[]" when there is none. Physical states are the states with no argument, in file order.
- In one unit an ingredient's own node that names a physical state speaks for it; only
  when it names none do the containers that hold it add their entries.
- Two consecutive entries are one stay, the later kept, when they share the place and their
  physical states agree or one of them is empty (a container says nothing about state).
- The end product is the last food object made that lists the ingredient in a `{...}`
  state; None when none does (the dish itself, leftovers).
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from domains.errors import InvalidInputError
from domains.foon.model import FunctionalUnit, ObjectNode, Subgraph
from domains.kinds import classify as classify_labels

NO_LOCATION = "[]"
SKIPPED = frozenset({"water"})
PLACES = ("in", "on")

Entry = tuple[tuple[str, str], str]  # ((physical_state, location), motion)


@dataclass(frozen=True)
class ProgressLine:
    ingredient: str
    states: tuple[tuple[str, str], ...]  # (physical_state, location)
    motions: tuple[str, ...]
    end_product: str | None

    def __post_init__(self) -> None:
        if len(self.states) != len(self.motions):
            raise InvalidInputError(f"progress line of {self.ingredient!r} has "
                                    f"{len(self.states)} states but {len(self.motions)} motions")


def physical_state(node: ObjectNode) -> str:
    return ",".join(s.name for s in node.states if s.relative is None and not s.contents)


def location(node: ObjectNode) -> str:
    places = [s.relative for s in node.states if s.name in PLACES and s.relative]
    return places[-1] if places else NO_LOCATION


def held(node: ObjectNode) -> tuple[str, ...]:
    """Everything the node names in a `{...}` list, whatever the state is called."""
    return tuple(label for s in node.states for label in s.contents)


def _nodes(subgraph: Subgraph) -> list[ObjectNode]:
    return [node for unit in subgraph.units for node in (*unit.inputs, *unit.outputs)]


def _unit_entries(unit: FunctionalUnit, food: frozenset[str]) -> dict[str, list[Entry]]:
    """The entries one unit gives each ingredient, in node order: its own node's, and those
    of the non-food nodes that hold it. An own node naming a physical state speaks alone."""
    found: dict[str, list[tuple[Entry, bool]]] = {}
    for node in unit.inputs:
        if node.label in food:
            entry = ((physical_state(node), location(node)), unit.motion_name)
            found.setdefault(node.label, []).append((entry, True))
        elif node.label not in SKIPPED:
            for label in held(node):
                if label not in SKIPPED and label != node.label:
                    entry = ((physical_state(node), node.label), unit.motion_name)
                    found.setdefault(label, []).append((entry, False))
    return {label: _settle(entries) for label, entries in found.items()}


def _settle(entries: list[tuple[Entry, bool]]) -> list[Entry]:
    if any(is_own and entry[0][0] for entry, is_own in entries):
        return [entry for entry, is_own in entries if is_own]
    return [entry for entry, _ in entries]


def _same_stay(before: tuple[str, str], after: tuple[str, str]) -> bool:
    """Same place, and states that agree or are unstated on one side."""
    (state_a, place_a), (state_b, place_b) = before, after
    return place_a == place_b and (state_a == state_b or not state_a or not state_b)


def _append(trace: list[Entry], entry: Entry) -> None:
    if trace and _same_stay(trace[-1][0], entry[0]):
        trace[-1] = entry
    else:
        trace.append(entry)


def end_product(subgraph: Subgraph, ingredient: str, food: frozenset[str]) -> str | None:
    made = [node.label for unit in subgraph.units for node in unit.outputs
            if node.label in food and node.label != ingredient and ingredient in held(node)]
    return made[-1] if made else None


def progress_lines(subgraph: Subgraph, ingredients: frozenset[str] = frozenset()) -> list[ProgressLine]:
    """One line per traced object (food, and anything held), in first-appearance order;
    `ingredients` are labels known as food wherever they appear (`Kinds.traced_food`);
    water is never followed."""
    food = classify_labels(subgraph).traced_food(ingredients) - SKIPPED
    traces: dict[str, list[Entry]] = {}
    for unit in subgraph.units:
        for label, entries in _unit_entries(unit, food).items():
            trace = traces.setdefault(label, [])
            for entry in entries:
                _append(trace, entry)
    return [ProgressLine(label, tuple(s for s, _ in trace), tuple(m for _, m in trace),
                         end_product(subgraph, label, food))
            for label, trace in traces.items()]


# ----------------------------------------------------------------------------- gold files


def _gold_line(entry: dict, path: Path) -> ProgressLine:
    try:
        states = tuple((s["physical_state"],
                        s["location"] if isinstance(s["location"], str) else NO_LOCATION)
                       for s in entry["state"])
        return ProgressLine(entry["ingredient"], states, tuple(entry["motion"]),
                            entry["end_product"])
    except (KeyError, TypeError) as exc:
        raise InvalidInputError(f"{path}: malformed progress line {entry!r:.80}") from exc


def read_gold_progress_lines(path: Path | str) -> list[ProgressLine]:
    """FOON-111's gold JSON: a list of {ingredient, state: [{physical_state, location}],
    motion, end_product}; a location written `[]` (a JSON list) means none."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise InvalidInputError(f"cannot read progress lines {str(path)!r}: "
                                f"{exc.strerror}") from exc
    except json.JSONDecodeError as exc:
        raise InvalidInputError(f"{path}:{exc.lineno}: not JSON: {exc.msg}") from exc
    if not isinstance(data, list):
        raise InvalidInputError(f"{path}: expected a JSON list of progress lines")
    return [_gold_line(entry, path) for entry in data]


# ----------------------------------------------------------------------------- agreement

MISSING = "missing"              # gold has the ingredient, the derivation does not
END_PRODUCT = "end_product"      # trace identical, end product differs
MOTIONS = "motions"              # same states, some motion differs
PHANTOM = "phantom_location"     # gold names a place that no object or place of the recipe is
ENDING = "ending"                # the traces part only at the last entry of the shorter one
DIVERGENT = "divergent"          # anything else: the traces part earlier


@dataclass(frozen=True)
class Mismatch:
    ingredient: str
    kind: str


@dataclass(frozen=True)
class Agreement:
    """Per gold ingredient: identical (trace and end product) or one mismatch class.
    `extra` are derived ingredients the gold lacks; they do not count in `rate`."""

    total: int
    identical: int
    mismatches: tuple[Mismatch, ...]
    extra: tuple[str, ...] = ()

    @property
    def rate(self) -> float:
        return self.identical / self.total if self.total else 1.0

    def counts(self) -> Counter:
        return Counter(m.kind for m in self.mismatches)

    def __add__(self, other: Agreement) -> Agreement:
        return Agreement(self.total + other.total, self.identical + other.identical,
                         self.mismatches + other.mismatches, self.extra + other.extra)


def _entries(line: ProgressLine) -> list[tuple[str, str, str]]:
    return [(p, loc, m) for (p, loc), m in zip(line.states, line.motions, strict=True)]


def recipe_places(subgraph: Subgraph) -> frozenset[str]:
    """Every name a location could take in this recipe: its objects and their `[x]`s."""
    return frozenset({node.label for node in _nodes(subgraph)}
                     | {s.relative for node in _nodes(subgraph) for s in node.states if s.relative})


def beyond_the_text(subgraph: Subgraph, gold: ProgressLine) -> bool:
    """Whether no derivation from this recipe's text could give the gold line: it names a
    place that no object or place of the recipe is, or a motion that no unit naming the
    ingredient (as a node or in a `{...}` list) has."""
    places = recipe_places(subgraph) | {NO_LOCATION}
    motions = {unit.motion_name for unit in subgraph.units
               if any(node.label == gold.ingredient or gold.ingredient in held(node)
                      for node in (*unit.inputs, *unit.outputs))}
    return (any(place not in places for _, place in gold.states)
            or any(motion not in motions for motion in gold.motions))


def classify(derived: ProgressLine | None, gold: ProgressLine,
             known_places: frozenset[str] = frozenset()) -> str | None:
    """The mismatch class of one ingredient, None when the lines are identical.
    `known_places` (`recipe_places`) lets a phantom location be recognised."""
    if derived is None:
        return MISSING
    mine, theirs = _entries(derived), _entries(gold)
    if mine == theirs:
        return None if derived.end_product == gold.end_product else END_PRODUCT
    if derived.states == gold.states:
        return MOTIONS
    if known_places and any(loc not in known_places | {NO_LOCATION} for _, loc in gold.states):
        return PHANTOM
    shorter = min(len(mine), len(theirs))
    # the lines may differ in length: compare the common prefix, the rest is `shorter`
    parted = next((i for i, (a, b) in enumerate(zip(mine, theirs, strict=False)) if a != b), shorter)
    return ENDING if parted >= shorter - 1 else DIVERGENT


def compare_progress_lines(derived: list[ProgressLine], gold: list[ProgressLine],
                           known_places: frozenset[str] = frozenset()) -> Agreement:
    """Agreement of derived lines with gold ones, matched by ingredient name."""
    by_name = {line.ingredient: line for line in derived}
    mismatches = []
    for line in gold:
        kind = classify(by_name.get(line.ingredient), line, known_places)
        if kind is not None:
            mismatches.append(Mismatch(line.ingredient, kind))
    gold_names = {line.ingredient for line in gold}
    extra = tuple(name for name in by_name if name not in gold_names)
    return Agreement(len(gold), len(gold) - len(mismatches), tuple(mismatches), extra)

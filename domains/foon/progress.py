"""Progress lines (Sakib, Paulius and Sun, 2022): each ingredient's ordered trace of
(physical state, location) and the motion applied to it, derived from a recipe's units,
and compared with FOON-111's gold lines.

Conventions, matched to the gold files: an ingredient is any food of the recipe (raw or
intermediate, `graph.object_roles`), water skipped; its physical state is the names of its
states that carry no argument, in the order written, joined by "," (so `in [bowl]`,
`contains {..}` and `coated [flour]` are not physical); its location is the object of its
`in [x]` / `on [x]` state, or "[]" when it has none; the motion is written without `*`.
Consecutive entries with the same (state, location) merge into one that keeps the later
motion. The end product is the dish's label for ingredients the goal node contains, None
for the others (intermediates, the dish itself).
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from domains.errors import InvalidInputError
from domains.foon.graph import goal_nodes, object_roles
from domains.foon.model import ObjectNode, Subgraph

NO_LOCATION = "[]"
SKIPPED = frozenset({"water"})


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
    return ",".join(s.name for s in node.states
                    if s.relative is None and not s.contents and s.name != "contains")


def location(node: ObjectNode) -> str:
    return node.location[1] if node.location else NO_LOCATION


def _append(trace: list[tuple[tuple[str, str], str]], state: tuple[str, str],
            motion: str) -> None:
    if trace and trace[-1][0] == state:
        trace[-1] = (state, motion)
    else:
        trace.append((state, motion))


def progress_lines(subgraph: Subgraph, container_states: bool = False) -> list[ProgressLine]:
    """One line per ingredient, in first-appearance order.

    `container_states` adds REFERENCE's container rule: an input container that holds an
    ingredient which is not itself an input of the unit gives it the entry (container's
    physical state, container label). Off by default: over FOON-111 it lowers agreement
    with the gold lines (see the module docstring and tests)."""
    food = object_roles(subgraph).food - SKIPPED
    traces: dict[str, list[tuple[tuple[str, str], str]]] = {}
    for unit in subgraph.units:
        motion = unit.motion_name
        direct = {node.label for node in unit.inputs}
        done: set[str] = set()
        for node in unit.inputs:
            if node.label in food and node.label not in done:
                done.add(node.label)
                _append(traces.setdefault(node.label, []),
                        (physical_state(node), location(node)), motion)
        if not container_states:
            continue
        for node in unit.inputs:
            for held in node.contents:
                if held in food and held not in direct | done and held != node.label:
                    done.add(held)
                    _append(traces.setdefault(held, []),
                            (physical_state(node), node.label), motion)
    goal = goal_nodes(subgraph)[-1]
    return [ProgressLine(label, tuple(s for s, _ in trace), tuple(m for _, m in trace),
                         goal.label if label in goal.contents else None)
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
MOTIONS = "motions"              # same states, some motion differs
GOLD_LONGER = "gold_longer"      # the derived line is a proper prefix of the gold one
DERIVED_LONGER = "derived_longer"  # the gold line is a proper prefix of the derived one
PHANTOM = "phantom_location"     # gold names a location that no object of the recipe is
DIVERGENT = "divergent"          # anything else: the traces part somewhere in the middle
END_PRODUCT = "end_product"      # trace identical, end product differs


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

    def __add__(self, other: "Agreement") -> "Agreement":
        return Agreement(self.total + other.total, self.identical + other.identical,
                         self.mismatches + other.mismatches, self.extra + other.extra)


def _entries(line: ProgressLine) -> list[tuple[str, str, str]]:
    return [(p, loc, m) for (p, loc), m in zip(line.states, line.motions)]


def classify(derived: ProgressLine | None, gold: ProgressLine,
             known_labels: frozenset[str] = frozenset()) -> str | None:
    """The mismatch class of one ingredient, None when the lines are identical.
    `known_labels` (the recipe's object labels) lets a phantom location be recognised."""
    if derived is None:
        return MISSING
    mine, theirs = _entries(derived), _entries(gold)
    if mine == theirs:
        return None if derived.end_product == gold.end_product else END_PRODUCT
    if derived.states == gold.states:
        return MOTIONS
    if known_labels and any(loc not in known_labels | {NO_LOCATION}
                            for _, loc in gold.states):
        return PHANTOM
    if theirs[:len(mine)] == mine:
        return GOLD_LONGER
    if mine[:len(theirs)] == theirs:
        return DERIVED_LONGER
    return DIVERGENT


def compare_progress_lines(derived: list[ProgressLine], gold: list[ProgressLine],
                           known_labels: frozenset[str] = frozenset()) -> Agreement:
    """Agreement of derived lines with gold ones, matched by ingredient name."""
    by_name = {line.ingredient: line for line in derived}
    mismatches = []
    for line in gold:
        kind = classify(by_name.get(line.ingredient), line, known_labels)
        if kind is not None:
            mismatches.append(Mismatch(line.ingredient, kind))
    gold_names = {line.ingredient for line in gold}
    extra = tuple(name for name in by_name if name not in gold_names)
    return Agreement(len(gold), len(gold) - len(mismatches), tuple(mismatches), extra)

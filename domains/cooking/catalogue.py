"""Every ingredient the project knows: the recipes' own and the substitutes that may stand in.

An ingredient's affordances say which robot motions make physical sense on it (a tomato can
be cut, milk poured, salt sprinkled), so a substitute is sound when it affords what the
recipe does to the ingredient it replaces. `package` is the generic package it comes in
(FOON's rule R1: jar, bottle, bag, ...), never a name derived from the ingredient, so that
substituting one ingredient for another is a pure rename of the ingredient's label.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from domains.cooking.ingredient_rows import INGREDIENT_ROWS
from domains.errors import UnknownNameError

KINDS = ("vegetable", "fruit", "meat", "fish", "dairy", "egg", "grain", "bread", "pasta",
         "spice", "herb", "condiment", "sauce", "oil", "sweet", "nut", "liquid", "baking")
AFFORDANCES = ("cuttable", "peelable", "pourable", "scoopable", "sprinklable", "spreadable",
               "granular", "liquid", "heatable", "mixable", "stackable", "crackable")
PACKAGES = ("jar", "bottle", "bag", "package", "carton", "shaker", "box", "tray", "can",
            "tub", "basket", "container")


@dataclass(frozen=True)
class Ingredient:
    name: str
    kind: str
    affordances: frozenset[str]
    package: str

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"ingredient {self.name!r}: unknown kind {self.kind!r}")
        unknown = self.affordances - set(AFFORDANCES)
        if unknown:
            raise ValueError(f"ingredient {self.name!r}: unknown affordances {sorted(unknown)}")
        if self.package not in PACKAGES:
            raise ValueError(f"ingredient {self.name!r}: unknown package {self.package!r}")

    def affords(self, *affordances: str) -> bool:
        return set(affordances) <= self.affordances


def _build() -> Mapping[str, Ingredient]:
    catalogue: dict[str, Ingredient] = {}
    for name, kind, package, affordances in INGREDIENT_ROWS:
        if name in catalogue:
            raise ValueError(f"ingredient {name!r} listed twice in the catalogue")
        catalogue[name] = Ingredient(name, kind, frozenset(affordances.split()), package)
    return MappingProxyType(catalogue)


CATALOGUE: Mapping[str, Ingredient] = _build()


def ingredient_names() -> tuple[str, ...]:
    """Every catalogue ingredient's name, sorted."""
    return tuple(sorted(CATALOGUE))


def affordances_of(name: str) -> frozenset[str] | None:
    """An ingredient's affordances for the compiler; None (unrestricted) when unknown."""
    found = CATALOGUE.get(name)
    return found.affordances if found else None


def get_ingredient(name: str) -> Ingredient:
    """The catalogue entry for `name`; UnknownNameError (naming it) if there is none."""
    try:
        return CATALOGUE[name]
    except (KeyError, TypeError):
        close = difflib.get_close_matches(str(name), CATALOGUE, n=3)
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        raise UnknownNameError(f"unknown ingredient {name!r}{hint}") from None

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


# Affordance bundles shared by whole families of ingredients.
_PRODUCE = "cuttable heatable mixable stackable"
_PEELED = _PRODUCE + " peelable"
_FRUIT = "cuttable mixable stackable"
_BERRY = "cuttable mixable stackable pourable scoopable"
_MEAT = "cuttable heatable mixable stackable"
_LIQUID = "liquid pourable heatable mixable"
_GRANULE = "granular pourable scoopable sprinklable mixable"
_SPICE = "granular pourable sprinklable mixable"
_SPREAD = "spreadable scoopable mixable stackable"
_CHEESE = "cuttable stackable heatable mixable sprinklable"
_HERB = "cuttable sprinklable mixable stackable"
_DRY = "pourable scoopable heatable mixable"
_BREAD = "cuttable stackable heatable"
_NUT = "granular pourable sprinklable cuttable mixable heatable"

# name, kind, package, affordances
_TABLE: tuple[tuple[str, str, str, str], ...] = (
    # vegetables
    ("tomato", "vegetable", "basket", _PRODUCE),
    ("cherry tomato", "vegetable", "container", _PRODUCE + " pourable"),
    ("lettuce", "vegetable", "bag", _PRODUCE),
    ("romaine lettuce", "vegetable", "bag", _PRODUCE),
    ("iceberg lettuce", "vegetable", "bag", _PRODUCE),
    ("spinach", "vegetable", "bag", _PRODUCE + " pourable"),
    ("kale", "vegetable", "bag", _PRODUCE),
    ("arugula", "vegetable", "bag", _PRODUCE + " pourable"),
    ("cabbage", "vegetable", "basket", _PRODUCE),
    ("red cabbage", "vegetable", "basket", _PRODUCE),
    ("carrot", "vegetable", "bag", _PEELED),
    ("cucumber", "vegetable", "basket", _PEELED),
    ("onion", "vegetable", "basket", _PEELED),
    ("red onion", "vegetable", "basket", _PEELED),
    ("green onion", "vegetable", "basket", _PRODUCE + " sprinklable"),
    ("shallot", "vegetable", "basket", _PEELED),
    ("leek", "vegetable", "basket", _PRODUCE),
    ("garlic", "vegetable", "basket", _PEELED),
    ("potato", "vegetable", "bag", _PEELED),
    ("sweet potato", "vegetable", "bag", _PEELED),
    ("bell pepper", "vegetable", "basket", _PRODUCE),
    ("jalapeno", "vegetable", "basket", _PRODUCE),
    ("zucchini", "vegetable", "basket", _PEELED),
    ("eggplant", "vegetable", "basket", _PEELED),
    ("mushroom", "vegetable", "container", _PRODUCE),
    ("celery", "vegetable", "bag", _PRODUCE),
    ("broccoli", "vegetable", "bag", _PRODUCE),
    ("cauliflower", "vegetable", "bag", _PRODUCE),
    ("asparagus", "vegetable", "bag", _PRODUCE),
    ("radish", "vegetable", "bag", _PRODUCE),
    ("beet", "vegetable", "bag", _PEELED),
    ("butternut squash", "vegetable", "basket", _PEELED),
    ("pumpkin", "vegetable", "basket", _PEELED),
    ("peas", "vegetable", "bag", _DRY),
    ("corn", "vegetable", "can", _DRY),
    ("green beans", "vegetable", "bag", _PRODUCE + " pourable"),
    ("olives", "vegetable", "jar", _FRUIT + " pourable"),
    ("pickles", "vegetable", "jar", _FRUIT),
    ("bean sprouts", "vegetable", "bag", _DRY + " stackable"),
    # fruit
    ("banana", "fruit", "basket", _FRUIT + " peelable heatable"),
    ("apple", "fruit", "basket", _FRUIT + " peelable heatable"),
    ("pear", "fruit", "basket", _FRUIT + " peelable heatable"),
    ("peach", "fruit", "basket", _FRUIT + " peelable heatable"),
    ("mango", "fruit", "basket", _FRUIT + " peelable"),
    ("pineapple", "fruit", "basket", _FRUIT + " peelable heatable"),
    ("kiwi", "fruit", "basket", _FRUIT + " peelable"),
    ("orange", "fruit", "basket", _FRUIT + " peelable pourable"),
    ("lemon", "fruit", "basket", _FRUIT + " peelable pourable"),
    ("lime", "fruit", "basket", _FRUIT + " peelable pourable"),
    ("grapefruit", "fruit", "basket", _FRUIT + " peelable pourable"),
    ("strawberry", "fruit", "container", _BERRY),
    ("blueberry", "fruit", "container", _BERRY),
    ("raspberry", "fruit", "container", _BERRY),
    ("blackberry", "fruit", "container", _BERRY),
    ("grape", "fruit", "container", _BERRY),
    ("cherry", "fruit", "container", _BERRY),
    ("watermelon", "fruit", "basket", _FRUIT),
    ("melon", "fruit", "basket", _FRUIT + " peelable"),
    ("avocado", "fruit", "basket", _FRUIT + " peelable spreadable scoopable"),
    ("raisins", "fruit", "box", "granular pourable sprinklable mixable"),
    ("dried cranberries", "fruit", "bag", "granular pourable sprinklable mixable"),
    # meat
    ("ham", "meat", "package", _MEAT),
    ("turkey", "meat", "package", _MEAT),
    ("chicken", "meat", "tray", _MEAT),
    ("bacon", "meat", "package", _MEAT),
    ("ground beef", "meat", "tray", _MEAT + " pourable"),
    ("ground pork", "meat", "tray", _MEAT + " pourable"),
    ("ground turkey", "meat", "tray", _MEAT + " pourable"),
    ("sausage", "meat", "package", _MEAT),
    ("salami", "meat", "package", _MEAT),
    ("pepperoni", "meat", "package", _MEAT),
    ("roast beef", "meat", "package", _MEAT),
    ("pastrami", "meat", "package", _MEAT),
    ("prosciutto", "meat", "package", _MEAT),
    ("chorizo", "meat", "package", _MEAT),
    ("pork", "meat", "tray", _MEAT),
    ("beef", "meat", "tray", _MEAT),
    # fish
    ("tuna", "fish", "can", _MEAT + " scoopable"),
    ("salmon", "fish", "tray", _MEAT),
    ("smoked salmon", "fish", "package", _MEAT),
    ("shrimp", "fish", "bag", _MEAT + " pourable"),
    ("cod", "fish", "tray", _MEAT),
    ("crab", "fish", "can", _MEAT + " scoopable"),
    ("anchovy", "fish", "can", _MEAT),
    ("sardine", "fish", "can", _MEAT + " scoopable"),
    # dairy
    ("milk", "dairy", "carton", _LIQUID),
    ("cream", "dairy", "carton", _LIQUID),
    ("heavy cream", "dairy", "carton", _LIQUID),
    ("half and half", "dairy", "carton", _LIQUID),
    ("almond milk", "dairy", "carton", _LIQUID),
    ("oat milk", "dairy", "carton", _LIQUID),
    ("soy milk", "dairy", "carton", _LIQUID),
    ("coconut milk", "dairy", "can", _LIQUID),
    ("butter", "dairy", "package", _SPREAD + " cuttable heatable"),
    ("margarine", "dairy", "tub", _SPREAD + " cuttable heatable"),
    ("cheddar cheese", "dairy", "package", _CHEESE),
    ("swiss cheese", "dairy", "package", _CHEESE),
    ("mozzarella", "dairy", "package", _CHEESE),
    ("provolone", "dairy", "package", _CHEESE),
    ("american cheese", "dairy", "package", _CHEESE),
    ("gouda", "dairy", "package", _CHEESE),
    ("monterey jack", "dairy", "package", _CHEESE),
    ("parmesan cheese", "dairy", "package", _CHEESE),
    ("pecorino", "dairy", "package", _CHEESE),
    ("feta cheese", "dairy", "container", _CHEESE),
    ("goat cheese", "dairy", "package", _CHEESE + " spreadable"),
    ("cream cheese", "dairy", "tub", _SPREAD + " heatable"),
    ("ricotta", "dairy", "tub", _SPREAD + " heatable"),
    ("yogurt", "dairy", "tub", _SPREAD + " pourable"),
    ("greek yogurt", "dairy", "tub", _SPREAD + " pourable"),
    ("sour cream", "dairy", "tub", _SPREAD + " pourable"),
    ("whipped cream", "dairy", "can", _SPREAD + " stackable"),
    ("condensed milk", "dairy", "can", _LIQUID + " scoopable"),
    # eggs
    ("egg", "egg", "carton", "crackable heatable mixable"),
    ("duck egg", "egg", "carton", "crackable heatable mixable"),
    ("quail egg", "egg", "carton", "crackable heatable mixable"),
    ("egg yolk", "egg", "container", _LIQUID),
    ("egg white", "egg", "container", _LIQUID),
    # grains
    ("rice", "grain", "bag", _DRY),
    ("brown rice", "grain", "bag", _DRY),
    ("basmati rice", "grain", "bag", _DRY),
    ("jasmine rice", "grain", "bag", _DRY),
    ("arborio rice", "grain", "bag", _DRY),
    ("quinoa", "grain", "bag", _DRY),
    ("couscous", "grain", "box", _DRY),
    ("barley", "grain", "bag", _DRY),
    ("oats", "grain", "bag", _DRY + " sprinklable"),
    ("granola", "grain", "bag", _DRY + " sprinklable"),
    # bread
    ("bread", "bread", "bag", _BREAD),
    ("whole wheat bread", "bread", "bag", _BREAD),
    ("sourdough bread", "bread", "bag", _BREAD),
    ("rye bread", "bread", "bag", _BREAD),
    ("brioche", "bread", "bag", _BREAD),
    ("bagel", "bread", "bag", _BREAD),
    ("english muffin", "bread", "bag", _BREAD),
    ("baguette", "bread", "bag", _BREAD),
    ("ciabatta", "bread", "bag", _BREAD),
    ("tortilla", "bread", "package", _BREAD),
    ("pita", "bread", "package", _BREAD),
    ("croutons", "bread", "bag", "pourable sprinklable stackable mixable"),
    ("breadcrumbs", "bread", "bag", _GRANULE + " heatable"),
    # pasta
    ("spaghetti", "pasta", "box", _DRY),
    ("linguine", "pasta", "box", _DRY),
    ("fettuccine", "pasta", "box", _DRY),
    ("penne", "pasta", "box", _DRY),
    ("fusilli", "pasta", "box", _DRY),
    ("macaroni", "pasta", "box", _DRY),
    ("rigatoni", "pasta", "box", _DRY),
    ("farfalle", "pasta", "box", _DRY),
    ("egg noodles", "pasta", "bag", _DRY),
    ("rice noodles", "pasta", "bag", _DRY),
    ("ramen noodles", "pasta", "package", _DRY),
    # spices
    ("salt", "spice", "shaker", _SPICE),
    ("sea salt", "spice", "shaker", _SPICE),
    ("pepper", "spice", "shaker", _SPICE),
    ("white pepper", "spice", "shaker", _SPICE),
    ("paprika", "spice", "shaker", _SPICE),
    ("smoked paprika", "spice", "shaker", _SPICE),
    ("cinnamon", "spice", "shaker", _SPICE),
    ("nutmeg", "spice", "shaker", _SPICE),
    ("cumin", "spice", "shaker", _SPICE),
    ("chili flakes", "spice", "shaker", _SPICE),
    ("cayenne pepper", "spice", "shaker", _SPICE),
    ("garlic powder", "spice", "shaker", _SPICE),
    ("onion powder", "spice", "shaker", _SPICE),
    ("curry powder", "spice", "shaker", _SPICE),
    ("turmeric", "spice", "shaker", _SPICE),
    ("ginger powder", "spice", "shaker", _SPICE),
    ("oregano", "spice", "shaker", _SPICE),
    ("italian seasoning", "spice", "shaker", _SPICE),
    # fresh herbs
    ("basil", "herb", "container", _HERB),
    ("parsley", "herb", "container", _HERB),
    ("cilantro", "herb", "container", _HERB),
    ("mint", "herb", "container", _HERB),
    ("dill", "herb", "container", _HERB),
    ("chives", "herb", "container", _HERB),
    ("thyme", "herb", "container", _HERB),
    ("rosemary", "herb", "container", _HERB),
    ("ginger", "herb", "basket", _PEELED),
    # condiments
    ("mayonnaise", "condiment", "jar", _SPREAD),
    ("mustard", "condiment", "jar", _SPREAD + " pourable"),
    ("dijon mustard", "condiment", "jar", _SPREAD + " pourable"),
    ("ketchup", "condiment", "bottle", _SPREAD + " pourable"),
    ("relish", "condiment", "jar", _SPREAD + " pourable"),
    ("hummus", "condiment", "tub", _SPREAD),
    ("tahini", "condiment", "jar", _SPREAD + " pourable"),
    ("guacamole", "condiment", "tub", _SPREAD),
    ("aioli", "condiment", "jar", _SPREAD),
    ("vinegar", "condiment", "bottle", _LIQUID),
    ("balsamic vinegar", "condiment", "bottle", _LIQUID),
    ("red wine vinegar", "condiment", "bottle", _LIQUID),
    ("apple cider vinegar", "condiment", "bottle", _LIQUID),
    ("rice vinegar", "condiment", "bottle", _LIQUID),
    # sauces
    ("tomato sauce", "sauce", "jar", _LIQUID + " scoopable"),
    ("marinara sauce", "sauce", "jar", _LIQUID + " scoopable"),
    ("tomato paste", "sauce", "can", _SPREAD + " heatable"),
    ("crushed tomatoes", "sauce", "can", _LIQUID + " scoopable"),
    ("alfredo sauce", "sauce", "jar", _LIQUID + " scoopable"),
    ("pesto", "sauce", "jar", _SPREAD + " pourable heatable"),
    ("soy sauce", "sauce", "bottle", _LIQUID),
    ("fish sauce", "sauce", "bottle", _LIQUID),
    ("oyster sauce", "sauce", "bottle", _LIQUID),
    ("teriyaki sauce", "sauce", "bottle", _LIQUID),
    ("hot sauce", "sauce", "bottle", _LIQUID),
    ("worcestershire sauce", "sauce", "bottle", _LIQUID),
    ("bbq sauce", "sauce", "bottle", _LIQUID + " spreadable"),
    ("salsa", "sauce", "jar", _LIQUID + " scoopable"),
    ("caesar dressing", "sauce", "bottle", _LIQUID),
    ("ranch dressing", "sauce", "bottle", _LIQUID),
    # oils
    ("olive oil", "oil", "bottle", _LIQUID),
    ("vegetable oil", "oil", "bottle", _LIQUID),
    ("canola oil", "oil", "bottle", _LIQUID),
    ("sesame oil", "oil", "bottle", _LIQUID),
    ("sunflower oil", "oil", "bottle", _LIQUID),
    ("avocado oil", "oil", "bottle", _LIQUID),
    # sweets
    ("sugar", "sweet", "bag", _GRANULE),
    ("brown sugar", "sweet", "bag", _GRANULE),
    ("powdered sugar", "sweet", "bag", _GRANULE),
    ("coconut sugar", "sweet", "bag", _GRANULE),
    ("honey", "sweet", "jar", _LIQUID + " spreadable scoopable"),
    ("maple syrup", "sweet", "bottle", _LIQUID),
    ("agave syrup", "sweet", "bottle", _LIQUID),
    ("chocolate syrup", "sweet", "bottle", _LIQUID),
    ("caramel sauce", "sweet", "jar", _LIQUID + " spreadable scoopable"),
    ("jelly", "sweet", "jar", _SPREAD),
    ("strawberry jam", "sweet", "jar", _SPREAD),
    ("apricot jam", "sweet", "jar", _SPREAD),
    ("nutella", "sweet", "jar", _SPREAD),
    ("peanut butter", "sweet", "jar", _SPREAD + " heatable"),
    ("almond butter", "sweet", "jar", _SPREAD + " heatable"),
    ("chocolate chips", "sweet", "bag", _GRANULE + " heatable"),
    ("white chocolate chips", "sweet", "bag", _GRANULE + " heatable"),
    ("dark chocolate", "sweet", "package", "cuttable heatable mixable"),
    ("cocoa powder", "sweet", "box", _GRANULE),
    ("marshmallows", "sweet", "bag", "pourable stackable heatable mixable"),
    ("sprinkles", "sweet", "jar", _SPICE),
    ("vanilla wafers", "sweet", "box", "stackable cuttable mixable"),
    ("graham crackers", "sweet", "box", "stackable cuttable mixable"),
    ("ladyfingers", "sweet", "box", "stackable cuttable mixable"),
    ("shortbread cookies", "sweet", "box", "stackable cuttable mixable"),
    # nuts
    ("walnut", "nut", "bag", _NUT),
    ("pecan", "nut", "bag", _NUT),
    ("almond", "nut", "bag", _NUT),
    ("peanut", "nut", "bag", _NUT),
    ("cashew", "nut", "bag", _NUT),
    ("hazelnut", "nut", "bag", _NUT),
    ("pistachio", "nut", "bag", _NUT),
    ("pine nut", "nut", "bag", _NUT),
    ("sesame seeds", "nut", "jar", _SPICE),
    ("sunflower seeds", "nut", "bag", _SPICE),
    ("chia seeds", "nut", "jar", _SPICE),
    # liquids
    ("water", "liquid", "bottle", _LIQUID),
    ("sparkling water", "liquid", "bottle", _LIQUID),
    ("ice", "liquid", "tray", "pourable mixable"),
    ("orange juice", "liquid", "carton", _LIQUID),
    ("apple juice", "liquid", "carton", _LIQUID),
    ("pineapple juice", "liquid", "carton", _LIQUID),
    ("lemon juice", "liquid", "bottle", _LIQUID),
    ("lime juice", "liquid", "bottle", _LIQUID),
    ("coconut water", "liquid", "carton", _LIQUID),
    ("coffee", "liquid", "carton", _LIQUID),
    ("cold brew", "liquid", "bottle", _LIQUID),
    ("tea", "liquid", "carton", _LIQUID),
    ("chicken broth", "liquid", "carton", _LIQUID),
    ("vegetable broth", "liquid", "carton", _LIQUID),
    ("beef broth", "liquid", "carton", _LIQUID),
    ("white wine", "liquid", "bottle", _LIQUID),
    # baking
    ("flour", "baking", "bag", _GRANULE),
    ("whole wheat flour", "baking", "bag", _GRANULE),
    ("almond flour", "baking", "bag", _GRANULE),
    ("oat flour", "baking", "bag", _GRANULE),
    ("cornstarch", "baking", "box", _GRANULE),
    ("baking powder", "baking", "box", _GRANULE),
    ("baking soda", "baking", "box", _GRANULE),
    ("yeast", "baking", "package", _GRANULE),
    ("brownie mix", "baking", "box", _GRANULE),
    ("cake mix", "baking", "box", _GRANULE),
    ("pancake mix", "baking", "box", _GRANULE),
    ("vanilla pudding mix", "baking", "box", _GRANULE),
    ("chocolate pudding mix", "baking", "box", _GRANULE),
    ("instant coffee", "baking", "jar", _GRANULE),
    ("matcha powder", "baking", "jar", _GRANULE),
    ("vanilla extract", "baking", "bottle", _LIQUID),
    ("almond extract", "baking", "bottle", _LIQUID),
    ("peppermint extract", "baking", "bottle", _LIQUID),
)


def _build() -> Mapping[str, Ingredient]:
    catalogue: dict[str, Ingredient] = {}
    for name, kind, package, affordances in _TABLE:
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

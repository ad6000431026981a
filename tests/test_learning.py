"""The learning filter: only a structure the verifier accepts is kept, every attempt is
recorded with its reason, and a recipe the kitchen cannot make is refused by name."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from domains.steps import ConversionTask
from hybridplan.intake import parse_recipe_text
from hybridplan.learning import (
    ACCEPTED,
    FAILED,
    REFUSED,
    LearnOptions,
    declared_unused,
    is_recipe_file,
    learn_recipe,
    learned_note,
    read_learned,
    save_learned,
)

HERB_OMELETTE = """Herb Omelette

Ingredients
- 2 eggs
- 1 tbsp chives, chopped

Method
1. Crack the eggs into a bowl, add the chives and whisk.
2. Pour into a hot frying pan and cook until set.
"""

GOOD = """crack | egg | in | mixing bowl
sprinkle | chives | in | mixing bowl
whisk | egg, chives | in | mixing bowl => egg mixture
place | frying pan | on | stove
preheat | stove | on | stove
pour | egg mixture | in | frying pan
cook | egg mixture | in | frying pan => herb omelette
"""


@dataclass
class Canned:
    """A converter that answers each attempt with the next canned output."""

    outputs: list[str]
    name: str = "canned"

    def write_steps(self, task: ConversionTask, attempt: int) -> str:
        self.task = task
        return self.outputs[min(attempt, len(self.outputs) - 1)]


def _learn(*outputs: str, text: str = HERB_OMELETTE, attempts: int = 5):
    return learn_recipe(parse_recipe_text(text), Canned(list(outputs)), LearnOptions(attempts=attempts))


def test_a_good_structure_is_accepted_and_plans_from_its_own_steps():
    learned = _learn(GOOD)
    assert learned.status == ACCEPTED and len(learned.attempts) == 1
    assert learned.recipe is not None and learned.recipe.ingredients == ("egg", "chives")
    assert learned.steps[-1].product == "herb omelette"


def test_the_task_names_the_matched_ingredients_and_similar_known_recipes():
    converter = Canned([GOOD])
    learn_recipe(parse_recipe_text(HERB_OMELETTE), converter, LearnOptions(examples=2))
    assert converter.task.ingredients == ("egg", "chives")
    assert converter.task.notes == ("", "chopped")  # what the list says of each, for the converter
    assert "omelette" in [e.title for e in converter.task.examples]
    assert all(e.steps for e in converter.task.examples)


def test_the_task_allows_the_motion_names_of_the_project_recipes():
    converter = Canned([GOOD])
    learn_recipe(parse_recipe_text(HERB_OMELETTE), converter, LearnOptions())
    # a converter held to these writes "halve", not the first cut verb ("break")
    assert {"halve", "scramble", "turn on", "pick-and-place", "whisk"} <= set(converter.task.verbs)


# Each output is broken on purpose, at one stage of the filter.
BROKEN = {
    "not step lines": "Crack the eggs, whisk them and cook.",
    "a name outside the recipe and the kitchen": GOOD.replace("frying pan", "wok"),
    "an ingredient skipped without a word": GOOD.replace(
        "sprinkle | chives | in | mixing bowl\n", "").replace("egg, chives", "egg"),
    "a product used before it is made": "\n".join(
        [GOOD.splitlines()[5]] + GOOD.splitlines()[:5] + GOOD.splitlines()[6:]),
    "a dish cooked twice": GOOD + "cook | herb omelette | in | frying pan\n",
}
REASONS = {"not step lines": "expected 'verb | objects | relation | target'",
           "a name outside the recipe and the kitchen": "'wok', a kitchen object this kitchen lacks",
           "an ingredient skipped without a word": "never uses 'chives'",
           "a product used before it is made": "which is no ingredient, kitchen object or product made",
           "a dish cooked twice": "the sense check objects"}


@pytest.mark.parametrize("stage", BROKEN)
def test_a_broken_structure_is_never_accepted(stage):
    learned = _learn(BROKEN[stage], BROKEN[stage] + "\n# said again\n", attempts=2)
    assert learned.status == FAILED and learned.recipe is None
    assert len(learned.attempts) == 2 and all(REASONS[stage] in a.reason for a in learned.attempts)
    assert "no output of 2 passed the filter" in learned.reason and REASONS[stage] in learned.reason


def test_a_converter_that_repeats_itself_is_not_asked_again():
    learned = _learn(BROKEN["not step lines"], attempts=5)
    assert [a.reason.startswith("the same output") for a in learned.attempts] == [False, True]
    assert REASONS["not step lines"] in learned.reason


def test_the_converter_is_asked_again_and_every_attempt_is_kept():
    learned = _learn(BROKEN["not step lines"], BROKEN["a product used before it is made"], GOOD)
    assert learned.status == ACCEPTED
    assert [a.reason is None for a in learned.attempts] == [False, False, True]
    assert "expected 'verb | objects | relation | target'" in learned.attempts[0].reason


def test_an_ingredient_said_to_be_unused_may_go_unused():
    without_chives = GOOD.replace("sprinkle | chives | in | mixing bowl\n", "").replace(
        "egg, chives", "egg")
    assert _learn(without_chives, attempts=1).status == FAILED
    declared = "# unused: chives\n" + without_chives
    assert declared_unused(declared) == ("chives",)
    learned = _learn(declared, attempts=1)
    assert learned.status == ACCEPTED and learned.recipe.ingredients == ("egg",)


def test_a_recipe_that_needs_a_grill_is_refused_before_any_conversion():
    text = HERB_OMELETTE.replace("Pour into a hot frying pan", "Pour onto the hot grill")
    converter = Canned([GOOD])
    learned = learn_recipe(parse_recipe_text(text), converter, LearnOptions())
    assert learned.status == REFUSED and "grill" in learned.reason and learned.attempts == ()
    assert not hasattr(converter, "task")


def test_a_saved_recipe_reads_back_with_how_it_was_learned(tmp_path):
    learned = _learn(GOOD)
    path = save_learned(learned, tmp_path, "herb.txt")
    assert is_recipe_file(path) and not is_recipe_file(tmp_path / "missing.txt")
    recipe = read_learned(path)
    assert recipe.name == learned.title == "Herb Omelette"
    assert recipe.subgoals == learned.recipe.subgoals
    assert learned_note(recipe) == "by the canned converter, attempt 1, from herb.txt"


def test_an_ingredient_outside_the_catalogue_is_planned_as_it_was_typed_when_learned():
    """The filter judged the structure by the nearest entry's affordances; the header
    records that typing, and planning gives the ingredient the same ones."""
    from hybridplan.learning import learned_typing
    from hybridplan.pipeline import plan_and_verify

    text = HERB_OMELETTE.replace("1 tbsp chives, chopped", "1 tbsp za'atar blend")
    learned = _learn(GOOD.replace("chives", "za'atar blend"), text=text, attempts=1)
    assert learned.status == ACCEPTED and "za'atar blend" in learned.typed_as
    assert learned_typing(learned.recipe) == learned.typed_as
    report = plan_and_verify(learned.recipe)
    typed = report.resolved["typed_by"]["za'atar blend"]["name"]
    assert report.ok and typed == learned.typed_as["za'atar blend"]

"""Step lines lifted into FOON recipes (`domains.cooking.lift`) and written back
(`domains.cooking.render`): the project's 28 recipes round-trip to their own gold, two
dishes none of them is lift, compile and validate, and every reason a lift is refused is
triggered on purpose by a broken step list."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.cooking.catalogue import affordances_of
from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen, KitchenObject
from domains.cooking.lift import LiftError, Why, lift_recipe, participle
from domains.cooking.pantry import catalogue_typing, start_state
from domains.cooking.recipes import get_recipe, load_recipes, motion_vocabulary, recipe_names, starting_forms
from domains.cooking.render import steps_of
from domains.foon.format import format_subgraph, parse_subgraph, read_subgraph
from domains.foon.graph import goal_nodes
from domains.foon.progress import compare_progress_lines, progress_lines
from domains.foon.split import DEVELOP, HELD_OUT, split_names
from domains.foon.subgoals import derive_subgoals
from domains.kinds import ITEM, heat_relation, is_heat_source_label
from domains.motions import read_motion
from domains.pddl.compile import compile_recipe
from domains.recipe import Recipe
from domains.steps import StepLine, format_steps, parse_steps
from verify.metrics import score
from verify.symbolic import validate

BRUSCHETTA = ("tomato bruschetta", ("bread", "tomato", "garlic", "basil", "olive oil", "salt"), """
toast | bread | in | toaster
place | bread | on | serving plate
dice | tomato | on | cutting board
mince | garlic | on | cutting board
place | tomato | in | mixing bowl
place | garlic | in | mixing bowl
chop | basil | on | cutting board
place | basil | in | mixing bowl
drizzle | olive oil | in | mixing bowl
sprinkle | salt | in | mixing bowl
mix | tomato, garlic, basil, olive oil, salt | in | mixing bowl => bruschetta topping
spoon | bruschetta topping | on | bread => bruschetta
""")
TEA = ("lemon honey tea", ("water", "tea", "lemon", "honey"), """
pour | water | in | saucepan
boil | water | in | saucepan
pour | water | in | mug
pour | tea | in | mug
halve | lemon | on | cutting board
squeeze | lemon | in | mug
drizzle | honey | in | mug
stir | water, tea, lemon, honey | in | mug => lemon tea
let cool | lemon tea | in | mug
""")


def lifted_and_checked(title: str, ingredients, steps, kitchen: Kitchen = DEFAULT_KITCHEN,
                       **options) -> tuple[Recipe, list]:
    """Lift, derive, compile and validate; the recipe and its derived gold."""
    recipe = lift_recipe(title, ingredients, steps, kitchen, **options)
    gold = derive_subgoals(recipe.reading)
    verdict = validate(compile_recipe(recipe, kitchen, affordances_of), gold)
    assert verdict.valid, f"{title}: {verdict.reason}"
    return recipe, gold


# ----------------------------------------------------------------------------- round trip


@pytest.mark.parametrize("name", recipe_names())
def test_a_project_recipe_round_trips_to_its_own_gold(name):
    recipe = get_recipe(name)
    steps = steps_of(recipe)
    assert parse_steps(format_steps(steps)) == steps  # the lines are the grammar's
    lifted, gold = lifted_and_checked(recipe.name, recipe.ingredients, steps)
    assert gold == list(recipe.subgoals)
    assert lifted.ingredients == recipe.ingredients
    # What FOON's reader makes of the lifted units is the recipe, read back unchanged.
    text = format_subgraph(lifted.subgraph)
    assert parse_subgraph(text, name=recipe.name) == lifted.subgraph


def test_round_trip_progress_lines_reach_the_target():
    """The paper's measure of the lifted gold against the authored gold over all 28
    (target 90%), and FOON's own progress lines (states and places) beside it."""
    pairs, agreement = [], None
    for recipe in load_recipes():
        lifted = lift_recipe(recipe.name, recipe.ingredients, steps_of(recipe))
        pairs.append((derive_subgoals(lifted.reading), list(recipe.subgoals)))
        known = frozenset(recipe.ingredients)
        found = compare_progress_lines(progress_lines(lifted.subgraph, known),
                                       progress_lines(recipe.subgraph, known))
        agreement = found if agreement is None else agreement + found
    measured = score(pairs)
    print(f"\nround trip, 28 recipes: progress-line success {measured.success_rate:.4f} "
          f"({measured.succeeded}/{measured.generated}), whole plans {measured.whole_plan_exact:.3f}; "
          f"FOON progress lines identical {agreement.rate:.3f} "
          f"({agreement.identical}/{agreement.total})")
    assert measured.success_rate >= 0.9
    assert agreement.rate >= 0.95  # 0.901 before moves and forms were named as the recipes name them


def test_the_28_written_as_a_cook_would_still_lift_to_their_gold():
    """Without the lines a recipe text leaves out (every switch, every pan put on the
    stove or tray in the oven) the lifter supplies them: each recipe still validates and
    its gold stays nearly all the authored one."""
    pairs = []
    for recipe in load_recipes():
        steps = [s for s in steps_of(recipe) if "switch" not in read_motion(s.verb).skills
                 and not (s.objects[0] in DEFAULT_KITCHEN and s.target in ("stove", "oven"))]
        _, gold = lifted_and_checked(recipe.name, recipe.ingredients, steps)
        pairs.append((gold, list(recipe.subgoals)))
    assert score(pairs).success_rate >= 0.95


# ----------------------------------------------------------------------------- new dishes


@pytest.mark.parametrize("dish", [BRUSCHETTA, TEA], ids=lambda d: d[0])
def test_a_dish_none_of_the_recipes_lifts_compiles_and_validates(dish):
    title, ingredients, text = dish
    recipe, gold = lifted_and_checked(title, ingredients, parse_steps(text))
    assert recipe.ingredients == ingredients
    final = [node.label for node in goal_nodes(recipe.subgraph)]
    assert final == [parse_steps(text)[-1].product or parse_steps(text)[-1].objects[0]]


def test_the_bruschetta_has_the_steps_a_cook_leaves_unsaid():
    _, gold = lifted_and_checked(BRUSCHETTA[0], BRUSCHETTA[1], parse_steps(BRUSCHETTA[2]))
    said = [str(s) for s in gold]
    # The bread goes into the toaster, which is switched on before and off after.
    assert said[:3] == ["(pick-and-place, bread, in, toaster)", "(switch, toaster, on, toaster)",
                        "(heat, bread, in, toaster)"]
    assert said.index("(switch, toaster, off, toaster)") > 2
    # A tomato is put on the board before it is diced.
    assert said.index("(pick-and-place, tomato, on, cutting board)") \
        < said.index("(cut, tomato, on, cutting board)")


def test_the_tea_heats_its_saucepan_on_the_stove_and_its_wait_is_a_wait():
    recipe, gold = lifted_and_checked(TEA[0], TEA[1], parse_steps(TEA[2]))
    said = [str(s) for s in gold]
    assert said[1:5] == ["(pick-and-place, saucepan, on, stove)", "(switch, stove, on, stove)",
                         "(heat, water, in, saucepan)", "(switch, stove, off, stove)"]
    assert len(recipe.reading.waits) == 1 and "'let cool' is a wait" in recipe.reading.waits[0]


def test_a_blender_stays_on_while_it_blends_and_goes_off_before_the_pouring():
    steps = parse_steps("place | banana | in | blender\npour | milk | in | blender\n"
                        "turn on | blender | on | blender\nblend | banana, milk | in | blender => smoothie\n"
                        "pour | smoothie | in | glass\n")
    _, gold = lifted_and_checked("smoothie", ["banana", "milk"], steps)
    assert [str(s) for s in gold[2:]] == ["(switch, blender, on, blender)", "(mix, smoothie, in, blender)",
                                          "(switch, blender, off, blender)", "(pour, smoothie, in, glass)"]


def test_ingredients_start_in_their_catalogue_package_in_their_form():
    recipe = lift_recipe(*TEA[:2], parse_steps(TEA[2]))
    first = recipe.reading.first_nodes
    assert recipe.reading.initial_places["water"] == ("in", "bottle")
    assert recipe.reading.initial_places["honey"] == ("in", "jar")
    assert first["water"].state_names()[0] == "liquid"
    assert first["lemon"].state_names()[0] == "whole"


def test_a_move_is_named_as_the_knowledge_base_names_it():
    """A plain move is its skill's name in the project's recipes (place and put are
    pick-and-place, spoon is scoop); a verb those recipes use, or one that changes the
    form of what it moves, keeps its own name."""
    steps = parse_steps("place | bread | on | cutting board\nput | tomato | on | cutting board\n"
                        "spoon | yogurt | in | mixing bowl\nsqueeze | lemon | in | mixing bowl\n"
                        "pour | milk | in | mixing bowl\nserve | bread | on | plate\n")
    recipe = lift_recipe("test", ["bread", "tomato", "yogurt", "lemon", "milk"], steps)
    assert [u.motion_name for u in recipe.subgraph.units] == [
        "pick-and-place", "pick-and-place", "scoop", "squeeze", "pour", "serve"]
    assert {"pick-and-place", "scoop", "halve", "turn on"} <= motion_vocabulary()
    assert not {"place", "put", "spoon"} & motion_vocabulary()


def test_an_ingredient_starts_in_the_form_the_project_recipes_give_it():
    """Bacon comes sliced and raw, garlic in cloves, feta crumbled (as the recipes take
    them out of their packages); what no recipe names is formed by its kind."""
    recipe = lift_recipe("test", ["bacon", "garlic", "feta cheese", "smoked ham"], parse_steps(
        "fry | bacon | in | frying pan\nmince | garlic | on | cutting board\n"
        "place | feta cheese | on | plate\nplace | smoked ham | on | plate\n"))
    first = recipe.reading.first_nodes
    assert first["bacon"].state_names()[:2] == ("sliced", "raw")
    assert first["garlic"].state_names()[0] == "clove"
    assert first["feta cheese"].state_names()[0] == "crumbled"
    assert first["smoked ham"].state_names()[0] == start_state(catalogue_typing("smoked ham"))
    assert starting_forms()["bacon"] == ("sliced", "raw") and "smoked ham" not in starting_forms()


def test_a_step_that_opens_a_package_first_finds_it_closed():
    steps = parse_steps("open | olives | in | jar\npour | olives | in | salad bowl\n")
    recipe, gold = lifted_and_checked("olives", ["olives"], steps)
    assert "closed" in recipe.reading.first_nodes["jar"].state_names()
    assert [str(s) for s in gold] == ["(open, jar, open, jar)", "(pour, olives, in, salad bowl)"]


def test_a_chill_is_a_wait_and_a_wait_may_rename():
    steps = parse_steps("pour | milk | in | glass\nchill | milk | in | glass => cold milk\n"
                        "pour | cold milk | in | mug\n")
    recipe, gold = lifted_and_checked("cold milk", ["milk"], steps)
    assert len(recipe.reading.waits) == 1
    assert [str(s) for s in gold] == ["(pour, milk, in, glass)", "(pour, milk, in, mug)"]


def test_an_ingredient_outside_the_catalogue_is_typed_by_its_words_or_the_callers_typing():
    assert catalogue_typing("smoked paprika").kind == "spice"
    assert catalogue_typing("smoked paprika").package == "shaker"
    assert start_state(catalogue_typing("goat milk")) == "liquid"
    steps = parse_steps("sprinkle | smoked paprika | on | bread\nplace | bread | on | plate\n")
    recipe, _ = lifted_and_checked("paprika toast", ["smoked paprika", "bread"], steps)
    assert recipe.reading.initial_places["smoked paprika"] == ("in", "shaker")
    typed, _ = lifted_and_checked("paprika toast", ["smoked paprika", "bread"], steps,
                                  typing=lambda name: catalogue_typing("milk" if "paprika" in name
                                                                       else name))
    assert typed.reading.first_nodes["smoked paprika"].state_names()[0] == "liquid"
    assert typed.reading.initial_places["smoked paprika"] == ("in", "carton")


@pytest.mark.parametrize("verb, word", [("slice", "sliced"), ("chop", "chopped"),
                                        ("fry", "fried"), ("beat", "beaten"), ("stir", "stirred"),
                                        ("boil", "boiled"), ("peel", "peeled"), ("bake", "baked")])
def test_a_verb_leaves_its_participle(verb, word):
    assert participle(verb) == word


# ----------------------------------------------------------------------------- refusals


def lift_text(text: str, ingredients=BRUSCHETTA[1], **options) -> Recipe:
    return lift_recipe("broken", ingredients, parse_steps(text), **options)


def replaced(line: int, new: str, text: str = BRUSCHETTA[2]) -> str:
    lines = [line for line in text.strip().splitlines()]
    lines[line - 1] = new
    return "\n".join(lines) + "\n"


def inserted(line: int, new: str, text: str = BRUSCHETTA[2]) -> str:
    lines = [line for line in text.strip().splitlines()]
    lines.insert(line - 1, new)
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("text, options, message", [
    # a name that is no ingredient, kitchen object or product made earlier
    (replaced(3, "dice | cucumber | on | cutting board"), {},
     r"step 3 \(dice \| cucumber.*\): names 'cucumber', which is no ingredient"),
    # a kitchen object this kitchen lacks
    (replaced(1, "grill | bread | on | grill pan"), {},
     r"step 1 .*: needs 'grill pan', a kitchen object this kitchen lacks"),
    # a product made twice
    (inserted(12, "mix | bruschetta topping | in | mixing bowl => bruschetta topping"), {},
     r"step 12 .*: makes 'bruschetta topping' a second time"),
    # a product named like something the recipe has
    (replaced(11, "mix | tomato, garlic, basil, olive oil, salt | in | mixing bowl => tomato"), {},
     r"step 11 .*: makes 'tomato', a name the recipe already has"),
    # a move to where the thing already lies
    (inserted(6, "place | tomato | in | mixing bowl"), {},
     r"step 6 \(place \| tomato \| in \| mixing bowl\): changes nothing: 'tomato' already lies in"),
    # a switch to the setting the appliance has
    (inserted(1, "turn off | stove | on | stove"), {}, r"step 1 .*: changes nothing: 'stove' is already off"),
    # an object used after it went into a product
    (inserted(12, "chop | basil | on | cutting board"), {},
     r"step 12 .*: uses 'basil' after it went into 'bruschetta topping'"),
    # an ingredient never used
    (BRUSCHETTA[2], {"ingredients": BRUSCHETTA[1] + ("pepper",)},
     r"never uses 'pepper' \(name it unused"),
    # an ingredient said to be unused that a step uses
    (BRUSCHETTA[2], {"unused": ("salt",)}, r"says 'salt' is unused, yet a step uses it"),
    # a verb no skill covers
    (replaced(3, "juggle | tomato | on | cutting board"), {},
     r"step 3 .*: no robot skill does 'juggle'"),
    # a tool is never a place that holds, nor is it moved
    (replaced(2, "place | bread | on | knife"), {}, r"step 2 .*: cannot put anything in or on 'knife'"),
    (inserted(1, "place | knife | on | cutting board"), {}, r"step 1 .*: cannot move 'knife'"),
    # a vessel that no heat source of the kitchen takes
    (replaced(1, "fry | bread | in | mixing bowl"), {}, r"step 1 .*: cannot heat 'mixing bowl'"),
    # a switch of what is no appliance
    (inserted(1, "turn on | mixing bowl | on | mixing bowl"), {},
     r"step 1 .*: cannot switch 'mixing bowl'"),
    # an open of a container the thing is not in
    (inserted(1, "open | basil | in | mixing bowl"), {}, r"step 1 .*: cannot open 'mixing bowl' for 'basil'"),
])
def test_each_reason_a_lift_is_refused(text, options, message):
    ingredients = options.pop("ingredients", BRUSCHETTA[1])
    with pytest.raises(LiftError, match=message):
        lift_text(text, ingredients, **options)


def test_an_unused_ingredient_said_so_is_accepted():
    recipe = lift_text(BRUSCHETTA[2], BRUSCHETTA[1] + ("pepper",), unused=("pepper",))
    assert "pepper" not in recipe.ingredients


def test_ingredients_that_clash_or_repeat_are_refused():
    with pytest.raises(LiftError, match="name 'salt' twice"):
        lift_text(BRUSCHETTA[2], BRUSCHETTA[1] + ("salt",))
    with pytest.raises(LiftError, match="cannot name 'mug' as an ingredient"):
        lift_text(BRUSCHETTA[2], BRUSCHETTA[1] + ("mug",))
    with pytest.raises(LiftError, match="no step lines"):
        lift_recipe("empty", ["salt"], [])


def test_a_product_used_before_it_is_made_is_refused():
    """The bruschetta's two last lines swapped: the topping is spooned before it exists."""
    steps = list(parse_steps(BRUSCHETTA[2]))
    steps[-2], steps[-1] = steps[-1], steps[-2]
    with pytest.raises(LiftError, match=r"step 11 .*: names 'bruschetta topping', which is no "
                                        r"ingredient, kitchen object or product made earlier"):
        lift_recipe(BRUSCHETTA[0], BRUSCHETTA[1], steps)


@pytest.mark.parametrize("name", ["banana bread", "club sandwich", "tomato soup"])
def test_a_project_recipe_with_a_step_moved_before_what_it_needs_is_refused(name):
    """Each recipe's first product line moved to the start: its parts are not made yet,
    or not where it is made, so the lift refuses it or its lifted gold fails."""
    recipe = get_recipe(name)
    steps = list(steps_of(recipe))
    made = next((i for i, s in enumerate(steps) if s.product), None)
    if made is None:  # no product: the last line (serve) moved first instead
        made = len(steps) - 1
    moved = [steps[made], *steps[:made], *steps[made + 1:]]
    try:
        lifted = lift_recipe(recipe.name, recipe.ingredients, moved)
    except LiftError:
        return
    gold = derive_subgoals(lifted.reading)
    assert gold != list(recipe.subgoals)


def test_a_step_line_is_one_field_set():
    step = StepLine("mix", ("egg",), "in", "mixing bowl", "beaten egg")
    assert str(step) == "mix | egg | in | mixing bowl => beaten egg"
    assert Why.NO_CHANGE == "changes nothing"


# ----------------------------------------------------------------------------- FOON-111


def recipe_kitchen(recipe: Recipe) -> Kitchen:
    """The default kitchen with every vessel, tool and appliance a FOON recipe names, each
    of the category its last word says (a heat source as a stove or an oven)."""
    reading, extra = recipe.reading, []
    places = {s.relative for unit in reading.subgraph.units for node in (*unit.inputs, *unit.outputs)
              for s in node.states if s.relative and s.name in ("in", "on")}
    for label in [*reading.first_nodes, *sorted(places)]:
        if label in DEFAULT_KITCHEN or label in recipe.ingredients or label in {o.name for o in extra}:
            continue
        kind = reading.kinds.world_kind(label, DEFAULT_KITCHEN, reading.components)
        if kind == ITEM and label in reading.first_nodes:
            continue
        category = label.split()[-1]
        if is_heat_source_label(label):
            category = "oven" if heat_relation(label) == "in" else "stove"
        extra.append(KitchenObject(label, "container" if kind == ITEM else kind, category,
                                   (0.0, 0.0, 0.0), (0.1, 0.1, 0.1)))
    return Kitchen(DEFAULT_KITCHEN.objects + tuple(extra), DEFAULT_KITCHEN.pantry_slots)


def foon_round_trip(paths: list[Path]) -> tuple[int, int, int, object]:
    """(recipes whose own gold derives and compiles, lifted, lifted and valid, score)."""
    usable = lifted_count = valid = 0
    pairs = []
    for path in paths:
        recipe = Recipe(path.stem, read_subgraph(path))
        try:
            gold = list(recipe.subgoals)
            compile_recipe(recipe, DEFAULT_KITCHEN)
        except Exception:  # the original itself does not derive or compile
            continue
        usable += 1
        kitchen = recipe_kitchen(recipe)
        steps = steps_of(recipe)
        named = {name for step in steps for name in step.names()}
        try:
            lifted = lift_recipe(recipe.name, recipe.ingredients, steps, kitchen,
                                 unused=[i for i in recipe.ingredients if i not in named])
        except LiftError:
            pairs.append(([], gold))
            continue
        lifted_count += 1
        derived = derive_subgoals(lifted.reading)
        valid += validate(compile_recipe(lifted, kitchen), derived).valid
        pairs.append((derived, gold))
    return usable, lifted_count, valid, score(pairs)


@pytest.mark.slow
def test_foon_111_round_trip(foon_dir):
    """FOON-111's recipes through steps_of and lift_recipe, per part of the split: rules
    were developed on the developed part only; the held-out figure is reported beside."""
    paths = sorted((foon_dir / "subgraphs").glob("*.txt"))
    parts = split_names(p.name for p in paths)
    for part in (DEVELOP, HELD_OUT):
        usable, lifted, valid, measured = foon_round_trip([p for p in paths if parts[p.name] == part])
        print(f"\nFOON-111 {part}: {usable} recipes, {lifted} lifted, {valid} valid; "
              f"progress-line success {measured.success_rate:.4f} "
              f"({measured.succeeded}/{measured.generated} lifted subgoals; "
              f"{measured.succeeded}/{measured.gold} of all gold subgoals)")
        assert valid <= lifted <= usable

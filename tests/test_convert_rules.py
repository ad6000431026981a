"""The rule-based converter: clauses, verbs, kitchen words, pronouns, products, every
ingredient used, no name invented, and output that always parses, in bounded time."""

import time
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.lift import lift_recipe
from domains.cooking.pantry import catalogue_typing
from domains.errors import InvalidInputError
from domains.steps import MAX_OBJECTS, ConversionTask, StepLine, parse_steps
from learned.convert.clauses import split_clauses
from learned.convert.rules import DEFAULT_VERBS, RulesConverter, clean_name

KITCHEN = DEFAULT_KITCHEN.names()


def task(ingredients, *steps, title="test dish", verbs=DEFAULT_VERBS, kitchen=KITCHEN):
    return ConversionTask(title, tuple(ingredients), tuple(steps), kitchen, verbs)


def lines(t: ConversionTask) -> tuple[StepLine, ...]:
    return parse_steps(RulesConverter().write_steps(t, 0))


def names_outside(t: ConversionTask, steps) -> list[str]:
    """Names a line uses that are neither the task's nor a product an earlier line made."""
    allowed = set(t.allowed_names())
    bad = []
    for step in steps:
        bad += [n for n in step.objects + (step.target,) if n not in allowed]
        if step.product:
            allowed.add(step.product)
    return bad


def verbs(steps):
    return [s.verb for s in steps]


# ----------------------------------------------------------------------------- clauses


def test_a_sentence_splits_before_each_verb_phrase():
    clauses = split_clauses(("Add the onion and peppers and cook until soft; season, then serve.",))
    assert [c.verb for c in clauses] == ["add", "cook", "season", "serve"]
    assert clauses[0].words == ("the", "onion", "and", "peppers")
    assert clauses[1].tail == ("until", "soft")


def test_a_steps_heading_is_read_past_and_an_aside_left_out():
    clauses = split_clauses(("Brown the butter: Melt the butter in a pan.", "Tip: chop the nuts first."))
    assert [(c.verb, c.words) for c in clauses] == [("melt", ("the", "butter", "in", "a", "pan"))]
    assert [c.verb for c in split_clauses(("Bake at 200 C for 12 minutes (soft rolls: cover them).",))] \
        == ["bake"]  # a colon inside a step heads nothing


def test_bring_a_pot_of_water_to_a_boil_boils_what_lies_between():
    (clause,) = split_clauses(("Bring a large pot of salted water to a boil.",))
    assert clause.verb == "boil" and clause.words == ("a", "large", "pot", "of", "salted", "water")


def test_participles_and_nouns_are_no_verbs():
    clauses = split_clauses(("Add the chopped onion over medium heat.", "Add the milk and cream."))
    assert [c.verb for c in clauses] == ["add", "add"]


def test_an_opening_place_goes_to_the_first_clause():
    clauses = split_clauses(("In a medium bowl whisk the flour and salt.",))
    assert clauses[0].verb == "whisk" and clauses[0].words[-3:] == ("a", "medium", "bowl")


def test_waits_are_read_with_their_object():
    clauses = split_clauses(("Let the dough rest for an hour.", "Chill overnight.", "Set aside."))
    assert [(c.verb, c.is_wait) for c in clauses] == [("rest", True), ("refrigerate", True),
                                                       ("set aside", True)]
    assert clauses[0].words == ("the", "dough")


# ----------------------------------------------------------------------------- verbs and places


def test_preheat_is_a_switch_of_the_oven():
    steps = lines(task(["flour"], "Preheat the oven to 350°F.", "Pour the flour into a baking dish."))
    assert steps[0] == StepLine("preheat", ("oven",), "on", "oven")


def test_heating_sets_the_pan_on_the_switched_on_stove():
    steps = lines(task(["olive oil"], "Heat the olive oil in a skillet."))
    assert steps == (StepLine("place", ("frying pan",), "on", "stove"),
                     StepLine("turn on", ("stove",), "on", "stove"),
                     StepLine("pour", ("olive oil",), "in", "frying pan"),
                     StepLine("heat", ("olive oil",), "in", "frying pan"))


def test_heating_again_with_nothing_added_is_not_written_and_after_an_addition_it_is():
    again = lines(task(["onion"], "Cook the onion in a skillet.", "Stir, then cook the onion for 5 minutes."))
    assert [s.verb for s in again if s.objects == ("onion",) and s.verb in ("cook", "heat")] == ["cook"]
    added = lines(task(["onion", "garlic"], "Cook the onion in a skillet.", "Add the garlic.",
                       "Cook the onion for 1 minute more."))
    assert sum(s.verb == "cook" for s in added) == 2


@pytest.mark.parametrize("words, vessel", [
    ("a large skillet", "frying pan"), ("a sheet pan", "baking pan"),
    ("a baking sheet", "baking pan"), ("a casserole dish", "baking dish"),
    ("a Dutch oven", "pot"), ("a stockpot", "pot"), ("a medium bowl", "large bowl"),
    ("a bowl", "mixing bowl"), ("a small saucepan", "saucepan"), ("a platter", "serving plate"),
])
def test_kitchen_words_name_the_kitchen_objects(words, vessel):
    steps = lines(task(["rice"], f"Put the rice in {words}."))
    assert steps[-1].target == vessel and steps[-1].objects == ("rice",)


def test_defaults_by_verb_cut_on_the_board_boil_in_a_pot_bake_in_the_baking_pan():
    steps = lines(task(["onion", "pasta", "bread"], "Chop the onion.", "Boil the pasta.",
                       "Bake the bread."))
    assert StepLine("chop", ("onion",), "on", "cutting board") in steps
    assert StepLine("boil", ("pasta",), "in", "pot") in steps
    assert StepLine("place", ("baking pan",), "in", "oven") in steps
    assert steps[-1] == StepLine("bake", ("bread",), "in", "baking pan")


def test_add_is_written_as_the_motion_its_object_asks_for():
    steps = lines(task(["egg", "salt", "milk", "butter"],
                       "Add the egg, salt, milk and butter to a bowl."))
    assert verbs(steps) == ["crack", "sprinkle", "pour", "place"]


def test_a_wait_lies_where_the_thing_is_and_chill_is_refrigerate():
    steps = lines(task(["cream", "sugar"], "Whisk the cream and sugar in a bowl.",
                       "Chill for an hour."))
    assert steps[-1].verb == "refrigerate" and steps[-1].target == "mixing bowl"
    assert steps[-1].objects == (steps[-2].product,)


def test_a_verb_the_task_does_not_allow_is_written_as_an_allowed_one_of_its_skill():
    allowed = tuple(v for v in DEFAULT_VERBS if v not in ("whisk", "crack"))
    steps = lines(task(["egg", "milk"], "Whisk the egg and milk in a bowl.", verbs=allowed))
    assert set(verbs(steps)) <= set(allowed) and "whisk" not in verbs(steps)


# ----------------------------------------------------------------------------- names


def test_pronouns_and_product_words_name_what_was_made_last():
    steps = lines(task(["egg", "milk"], "Whisk the eggs and milk in a bowl.",
                       "Pour it into a skillet.", "Cook the mixture until set."))
    mixed = next(s for s in steps if s.product and s.verb == "whisk")
    assert set(mixed.objects) == {"egg", "milk"}
    assert StepLine("pour", (mixed.product,), "in", "frying pan") in steps
    assert steps[-1].verb == "cook" and steps[-1].objects == (mixed.product,)


def test_a_product_is_named_by_the_word_the_text_gives_it():
    steps = lines(task(["flour", "egg", "milk"],
                       "Combine the flour, egg and milk in a bowl to make a smooth batter.",
                       "Fry the batter in a pan.", title="Crepes"))
    mixed = next(s for s in steps if s.product)
    assert mixed.product == "crepes batter" and set(mixed.objects) == {"flour", "egg", "milk"}
    # a heating makes no new thing: the batter is fried under its name, as the project's
    # recipes bake the banana bread batter
    assert steps[-1] == StepLine("fry", ("crepes batter",), "in", "frying pan")


def test_head_nouns_plurals_and_whole_names_pick_the_right_ingredient():
    steps = lines(task(["sugar", "brown sugar", "olive oil", "chicken thigh", "tomato"],
                       "Put the brown sugar, the oil, the chicken and the tomatoes in a bowl."))
    assert steps[-1].target == "mixing bowl"
    moved = [o for s in steps if "not named" not in s.verb for o in s.objects]
    assert moved[:4] == ["brown sugar", "olive oil", "chicken thigh", "tomato"]


def test_the_dish_named_by_the_text_is_what_the_last_heating_cooked():
    steps = lines(task(["egg", "cheese"], "Beat the eggs in a bowl and pour them into a pan.",
                       "Cook until set.", "Sprinkle the cheese over the omelette.",
                       title="Omelette"))
    cooked = next(s for s in steps if s.verb == "cook")
    assert cooked == StepLine("cook", ("egg",), "in", "frying pan")
    assert StepLine("sprinkle", ("cheese",), "on", "egg") in steps
    assert not any(s.product for s in steps)


def test_the_last_mixing_is_the_dish_unless_it_is_heated_after():
    salad = lines(task(["tomato", "cucumber"], "Toss the tomatoes and cucumber in a bowl.",
                       title="Summer Salad"))
    assert salad[-1].product == "summer salad"
    cake = lines(task(["flour", "egg"], "Mix the flour and eggs into a batter in a bowl.",
                      "Pour it into a baking pan and bake.", title="Cake"))
    assert [s.product for s in cake if s.product] == ["cake batter"]
    assert cake[-1] == StepLine("bake", ("cake batter",), "in", "baking pan")


def test_every_ingredient_is_used_and_the_unnamed_ones_are_said():
    t = task(["flour", "salt", "water", "yeast"], "Mix the flour and water in a bowl.")
    text = RulesConverter().write_steps(t, 0)
    used = {o for s in parse_steps(text) for o in s.objects}
    assert used >= {"flour", "salt", "water", "yeast"}
    assert "# salt: not named in the steps; sprinkled into the mixing bowl" in text
    mixed = next(s for s in parse_steps(text) if s.product)
    assert "salt" in mixed.objects  # added before the mixing, so it joins the dough


def test_no_name_outside_the_task_and_the_check_finds_one():
    t = task(["onion"], "Grill the onion on the barbecue and serve on a wooden board.")
    steps = lines(t)
    assert names_outside(t, steps) == []
    assert names_outside(t, steps + (StepLine("place", ("onion",), "on", "grill"),)) == ["grill"]


def test_a_kitchen_of_the_callers_own_is_respected():
    kitchen = ("cutting board", "pot", "stove", "plate")
    t = task(["onion", "rice"], "Chop the onion.", "Fry the onion and rice in a skillet.",
             kitchen=kitchen)
    steps = lines(t)
    assert names_outside(t, steps) == []
    assert {s.target for s in steps} <= set(kitchen)


# ----------------------------------------------------------------------------- always parses


def test_the_output_is_the_same_every_time_and_every_attempt():
    t = task(["egg", "milk", "butter"], "Whisk the egg and milk.", "Melt the butter in a pan.")
    converter = RulesConverter()
    assert converter.write_steps(t, 0) == converter.write_steps(t, 0) == converter.write_steps(t, 4)


def test_no_instructions_still_uses_every_ingredient():
    steps = lines(task(["tomato", "salt"]))
    assert {o for s in steps for o in s.objects} == {"tomato", "salt"}


def test_instructions_without_a_known_verb_still_parse():
    steps = lines(task(["bread"], "Enjoy it with friends!", "Yum."))
    assert steps and names_outside(task(["bread"]), steps) == []


def test_nothing_to_convert_is_refused_by_name():
    with pytest.raises(InvalidInputError, match="'empty'"):
        RulesConverter().write_steps(task([], title="empty"), 0)
    with pytest.raises(InvalidInputError, match="'foreign'.*no ingredient"):
        RulesConverter().write_steps(task([], "混合所有材料。", title="foreign"), 0)


def test_a_name_the_grammar_cannot_write_is_left_out_not_written():
    t = task(["crème|brûlée", "sugar"], "Sprinkle the sugar in a bowl.")
    steps = lines(t)
    assert all("|" not in o for s in steps for o in s.objects)


def test_very_long_text_is_converted_in_bounded_time():
    step = "Chop the onion and garlic, add them to the pot with the oil and simmer until soft. "
    t = task(["onion", "garlic", "olive oil"], step * 2000)
    start = time.perf_counter()
    steps = lines(t)
    assert time.perf_counter() - start < 10 and 0 < len(steps) <= 400


_WORDS = st.sampled_from("""add stir whisk chop bake fry it them the mixture batter bowl pan
skillet oven and then , ; . with into onto over until golden salt egg flour milk onion
remaining ingredients dry wet let rest chill serve plate set aside preheat 350 °F (optional)
top cover remove from heat a of bring to boil simmer cut dough""".split())


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(_WORDS, max_size=30).map(" ".join), max_size=5))
def test_any_text_gives_lines_that_parse_and_invent_no_name(steps):
    t = task(["salt", "egg", "flour", "milk", "onion"], *steps)
    parsed = lines(t)
    assert names_outside(t, parsed) == []
    assert {o for s in parsed for o in s.objects} >= set(t.ingredients)


# ----------------------------------------------------------------------------- what the kitchen allows


def lifted(t: ConversionTask):
    """The converter's output lifted into FOON units, with the task's typing (LiftError when
    a line cannot be done: a thing used after it went into a product, a move that changes
    nothing)."""
    typed = t.typing()
    return lift_recipe(t.title, t.ingredients, lines(t),
                       typing=lambda n: replace(CATALOGUE[typed.get(n, n)], name=n)
                       if typed.get(n, n) in CATALOGUE else catalogue_typing(n))


def test_a_move_is_the_one_the_ingredients_typing_affords():
    # butter is no sprinkle (it is spread or placed), by its own entry or the one it is typed as
    t = ConversionTask("test dish", ("flour", "cultured butter"),
                       ("Whisk the flour in a bowl.", "Scatter the cultured butter over the flour."),
                       KITCHEN, DEFAULT_VERBS, typed_as=("flour", "butter"))
    moved = next(s for s in lines(t) if "cultured butter" in s.objects)
    assert moved.verb == "place"
    assert next(s for s in lines(task(["salt"], "Sprinkle the salt into a bowl."))).verb == "sprinkle"


def test_what_the_kitchen_cannot_cut_is_left_whole_and_said():
    t = ConversionTask("test dish", ("flaky salt", "onion"), ("Chop the flaky salt and the onion.",),
                       KITCHEN, DEFAULT_VERBS, typed_as=("salt", "onion"))
    text = RulesConverter().write_steps(t, 0)
    cuts = [s for s in parse_steps(text) if s.verb == "chop"]
    assert cuts == [StepLine("chop", ("onion",), "on", "cutting board")]
    assert "# flaky salt: the kitchen cannot chop it; left whole" in text


def noted_task(ingredients, notes, *steps):
    return ConversionTask("test dish", tuple(ingredients), tuple(steps), KITCHEN, DEFAULT_VERBS,
                          notes=tuple(notes))


def test_the_cuts_an_ingredient_line_asks_are_done_on_the_board_before_its_first_use():
    t = noted_task(["onion", "carrot", "olive oil"], ["peeled and diced", "cut into coins", ""],
                   "Heat the olive oil in a frying pan.", "Add the onion and the carrot and cook until soft.")
    steps = lines(t)
    onion = [s for s in steps if "onion" in s.objects]
    assert [(s.verb, s.target) for s in onion[:3]] == [("place", "cutting board"), ("peel", "cutting board"),
                                                       ("dice", "cutting board")]
    assert onion[3].target == "frying pan"
    assert [s.verb for s in steps if "carrot" in s.objects][:2] == ["place", "cut"]
    assert not [s for s in steps if "olive oil" in s.objects and s.target == "cutting board"]
    assert lifted(t).subgoals  # the cut onion still goes on into the pan and cooks


def test_a_cut_the_text_writes_replaces_the_one_its_ingredient_line_asks():
    steps = lines(noted_task(["onion"], ["chopped"], "Slice the onion.", "Put the onion in a bowl."))
    assert [s.verb for s in steps if s.target == "cutting board"] == ["place", "slice"]


def test_a_noted_cut_the_ingredient_does_not_afford_is_left_out():
    # grated cheese is grated, shredded chicken torn; a "chopped" seasoning is no cut at all
    t = ConversionTask("test dish", ("cheddar cheese", "salt"),
                       ("Mix the cheddar cheese and salt in a bowl.",),
                       KITCHEN, DEFAULT_VERBS, typed_as=("cheddar cheese", "salt"),
                       notes=("shredded", "chopped"))
    cut = [s for s in lines(t) if s.target == "cutting board" and s.verb != "place"]
    assert cut == [StepLine("grate", ("cheddar cheese",), "on", "cutting board")]


def test_what_an_ingredient_line_says_is_melted_is_melted_in_a_pan_of_its_own_first():
    t = noted_task(["onion", "butter", "flour"], ["", "melted", ""], "Cook the onion in a frying pan.",
                   "Mix the flour and butter in a bowl.")
    butter = [(s.verb, s.target) for s in lines(t) if "butter" in s.objects]
    assert butter[:2] == [("place", "saucepan"), ("melt", "saucepan")]
    assert butter[2] == ("pour", "mixing bowl")  # melted, it pours
    said = [s for s in lines(noted_task(["butter"], ["melted"], "Melt the butter in a frying pan."))
            if s.verb == "melt"]
    assert said == [StepLine("melt", ("butter",), "in", "frying pan")]  # the text melts it itself


def test_the_text_names_an_ingredient_by_the_entry_it_is_typed_as():
    t = ConversionTask("test dish", ("beef stock", "navel end brisket"), ("Slice the beef.",), KITCHEN,
                       DEFAULT_VERBS, typed_as=("beef broth", "beef"))
    assert [s for s in lines(t) if s.verb == "slice"] == [
        StepLine("slice", ("navel end brisket",), "on", "cutting board")]


def test_a_kind_word_names_the_ingredients_of_that_kind():
    t = task(["spaghetti", "water", "parsley", "basil"], "Bring a pot of water to a boil.", "Cook the pasta.",
             "Toss the herbs with the pasta in a bowl.")
    text = RulesConverter().write_steps(t, 0)
    assert "not named in the steps" not in text  # "the pasta" and "the herbs" name them
    steps = parse_steps(text)
    assert StepLine("cook", ("spaghetti",), "in", "pot") in steps
    assert StepLine("sprinkle", ("parsley", "basil"), "in", "mixing bowl") in steps


def test_a_food_processor_is_the_blender():
    steps = lines(task(["flour", "sugar"], "In a food processor, combine the flour and sugar."))
    assert {s.target for s in steps} == {"blender"}


def test_a_verb_in_an_until_clause_is_the_state_awaited_not_a_step():
    clauses = split_clauses(("Cook until the butter begins to melt, then add the garlic.",))
    assert [c.verb for c in clauses] == ["cook", "add"]
    assert [c.verb for c in split_clauses(("Whisk until smooth and pour into the pan.",))] == \
        ["whisk", "pour"]


def test_a_pot_of_more_things_than_a_line_lists_is_stirred_into_one_before_it_boils():
    names = ["onion", "carrot", "celery", "garlic", "potato", "tomato", "peas", "rice", "water",
             "salt", "pepper", "thyme", "basil", "parsley"]
    t = task(names, f"Put the {', '.join(names[:-1])} and {names[-1]} in a pot.", "Bring to a boil.",
             "Serve.", title="Soup")
    steps = lines(t)
    assert all(len(s.objects) <= MAX_OBJECTS for s in steps)
    boil = next(s for s in steps if s.verb == "boil")
    stir = steps[steps.index(boil) - 1]
    assert stir.verb == "stir" and stir.product in boil.objects and stir.target == "pot"
    assert lifted(t).subgraph.units  # every line can be done: nothing used after it is gone


def test_the_dish_is_not_named_on_a_heating_whose_food_moved_on():
    # the pasta boiled, then went into the salad bowl: "the salad" is that bowl, not the pot
    t = task(["pasta", "spinach", "olive oil", "vinegar"], "Boil the pasta.",
             "Put the spinach and the pasta in a large bowl.", "Whisk the oil and vinegar in a small bowl.",
             "Pour the dressing over the salad and toss.", title="Pasta salad")
    steps = lines(t)
    assert next(s for s in steps if s.verb == "boil").product is None
    dressing = next(s for s in steps if s.verb == "whisk").product
    assert StepLine("pour", (dressing,), "in", "large bowl") in steps
    assert steps[-1].product == "pasta salad" and "pasta" in steps[-1].objects
    assert lifted(t).subgraph.units


def test_the_dish_served_after_it_is_named_is_served_once():
    t = task(["tomato", "cheddar cheese", "cilantro"], "Place the tomato in a baking dish.",
             "Sprinkle with the cheese and bake until melted.",
             "Remove from the oven, serve immediately garnished with fresh cilantro.", title="Tomato bake")
    steps = lines(t)
    assert all(a != b for a, b in zip(steps, steps[1:], strict=False))
    assert lifted(t).subgraph.units


def test_a_bowl_named_with_an_indefinite_article_is_one_not_yet_in_use():
    steps = lines(task(["flour", "sugar", "butter", "egg"], "Whisk the flour and sugar in a bowl.",
                       "Beat the butter and egg in a bowl."))
    first, second = [s for s in steps if s.verb in ("whisk", "beat")]
    assert first.target != second.target
    assert {first.target, second.target} <= {"mixing bowl", "large bowl", "small bowl", "salad bowl"}
    # "the bowl" is the one in use
    again = lines(task(["flour", "sugar"], "Whisk the flour in a bowl.", "Add the sugar to the bowl."))
    assert again[-1].target == again[0].target


def test_top_with_puts_the_topping_on_the_food_wherever_it_lies():
    steps = lines(task(["bread", "tomato"], "Toast the bread in a skillet.", "Top with the tomato."))
    assert steps[-1] == StepLine("place", ("tomato",), "on", "bread")


def test_peeling_then_cutting_the_same_thing_are_two_steps():
    steps = lines(task(["mango"], "Peel the mango and cut it into cubes."))
    assert [s.verb for s in steps if s.target == "cutting board"][-2:] == ["peel", "cut"]


def test_a_dish_name_from_its_title_ends_on_a_word_of_its_own():
    assert clean_name("Tomato Pasta with Eggplant and Ricotta") == "tomato pasta with eggplant"
    assert clean_name("Restaurant Ranch Dressing Recipe") == "restaurant ranch dressing"


# ----------------------------------------------------------------------------- rules of reading


def test_two_verbs_joined_by_and_share_the_object_that_follows():
    clauses = split_clauses(("Peel and chop the onion on a cutting board, then stir and cook.",))
    assert [(c.verb, c.words) for c in clauses[:2]] == [
        ("peel", ("the", "onion")), ("chop", ("the", "onion", "on", "a", "cutting", "board"))]
    assert [c.words for c in clauses[2:]] == [(), ()]  # nothing follows to share
    steps = lines(task(["onion"], "Peel and dice the onion."))
    assert [s.verb for s in steps if s.objects == ("onion",)][-2:] == ["peel", "dice"]


def test_in_after_a_moving_verb_is_a_particle_unless_a_vessel_follows():
    steps = lines(task(["egg", "salt", "pepper"], "Crack the eggs into a bowl.",
                       "Sprinkle in the salt and pepper.", "Crack in the egg."))
    assert StepLine("sprinkle", ("salt", "pepper"), "in", "mixing bowl") in steps
    placed = lines(task(["potato"], "Put the potato in a baking pan.", "Put in the oven and bake."))
    assert StepLine("place", ("baking pan",), "in", "oven") in placed


def test_a_heating_that_names_nothing_cooks_what_is_not_cooked_yet():
    steps = lines(task(["butter", "onion"], "Melt the butter in a pot.",
                       "Add the onion and cook until soft."))
    assert StepLine("cook", ("onion",), "in", "pot") in steps
    fried = lines(task(["olive oil", "garlic"], "Pour the oil into a skillet.",
                       "Add the garlic and fry briefly."))
    assert fried[-1] == StepLine("fry", ("garlic",), "in", "frying pan")  # the oil fries it


def test_a_heating_or_stirring_that_changes_nothing_is_not_written():
    baked = lines(task(["flour", "egg"], "Mix the flour and eggs in a bowl.",
                       "Pour into a baking pan. Bake for 15 minutes, then bake 25 minutes more."))
    assert [s.verb for s in baked].count("bake") == 1
    stirred = lines(task(["flour", "sugar"], "Whisk the flour and sugar in a bowl.",
                         "Stir the mixture."))
    assert [s.verb for s in stirred if s.verb in ("whisk", "stir")] == ["whisk"]


def test_a_blender_is_filled_and_worked_in_as_a_bowl():
    steps = lines(task(["mango", "milk"], "Put the mango in the blender.", "Pour in the milk.",
                       "Blend until smooth."))
    assert StepLine("pour", ("milk",), "in", "blender") in steps
    assert steps[-1].verb == "blend" and steps[-1].target == "blender"


def test_add_after_a_cut_goes_into_the_vessel_last_filled_not_the_board():
    steps = lines(task(["egg", "ham", "bell pepper"], "Crack the eggs into a bowl.",
                       "Dice the ham and add it to the eggs.", "Dice the bell pepper and add it too."))
    assert StepLine("place", ("bell pepper",), "in", "mixing bowl") in steps


def test_the_bowl_is_the_one_in_use():
    steps = lines(task(["penne", "cherry tomato"], "Boil the penne and drain it into a large bowl.",
                       "Halve the tomatoes and add them to the bowl."))
    assert any(s.objects == ("cherry tomato",) and s.target == "large bowl" for s in steps)


def test_a_topping_over_food_loose_in_a_bowl_goes_into_the_bowl():
    steps = lines(task(["penne", "pesto", "parmesan cheese"], "Put the penne in a large bowl.",
                       "Spoon the pesto over the penne.",
                       "Grate the parmesan and sprinkle it over the penne."))
    assert StepLine("sprinkle", ("parmesan cheese",), "in", "large bowl") in steps
    laid = lines(task(["bread", "tomato"], "Lay the bread on a plate.", "Put the tomato on the bread."))
    assert StepLine("place", ("tomato",), "on", "bread") in laid  # on a plate: onto the food


def test_opening_a_package_is_written_before_the_first_use():
    t = task(["pesto"], "Open the jar of pesto and spoon it into a bowl.")
    steps = lines(t)
    assert steps[:2] == (StepLine("open", ("pesto",), "in", "jar"),
                         StepLine("spoon", ("pesto",), "in", "mixing bowl"))
    assert lifted(t).subgraph.units[0].motion_name == "open"  # the jar starts closed


def test_the_toaster_toasts_what_lies_in_it_and_the_toast_is_the_bread():
    steps = lines(task(["bread", "butter"], "Put the bread in the toaster and toast it.",
                       "Spread the butter on the toast."))
    assert StepLine("toast", ("bread",), "in", "toaster") in steps
    assert StepLine("spread", ("butter",), "on", "bread") in steps


def test_a_verb_governing_two_object_and_place_pairs_is_understood_in_the_second():
    clauses = split_clauses(("Lay the lettuce on the bread and the tomato on the lettuce.",))
    assert [(c.verb, c.words) for c in clauses] == [
        ("place", ("the", "lettuce", "on", "the", "bread")),
        ("place", ("the", "tomato", "on", "the", "lettuce"))]
    assert len(split_clauses(("Stir in the flour and the milk in a pot.",))) == 1  # a particle


def test_a_thing_laid_on_food_lies_on_it_and_the_top_of_a_stack_is_seasoned():
    steps = lines(task(["bread", "cheese", "tomato", "pepper", "olive oil"],
                       "Lay the bread on a cutting board, lay the cheese on it and the tomato on the cheese.",
                       "Sprinkle with pepper.", "Drizzle the olive oil over the top."))
    assert StepLine("place", ("cheese",), "on", "bread") in steps
    assert StepLine("place", ("tomato",), "on", "cheese") in steps
    assert StepLine("sprinkle", ("pepper",), "on", "tomato") in steps
    assert StepLine("drizzle", ("olive oil",), "on", "tomato") in steps


def test_bread_is_toasted_in_the_toaster_and_taken_out_before_it_is_topped():
    steps = lines(task(["bread", "tomato"], "Toast the bread.", "Lay the tomato on the toast.",
                       "Serve."))
    assert steps[:3] == (StepLine("place", ("bread",), "in", "toaster"),
                         StepLine("toast", ("bread",), "in", "toaster"),
                         StepLine("place", ("bread",), "on", "cutting board"))
    assert StepLine("place", ("tomato",), "on", "bread") in steps
    assert steps[-1] == StepLine("serve", ("bread",), "on", "plate")  # the stack, by its bottom
    nuts = lines(task(["pine nut"], "Toast the pine nuts."))
    assert nuts[-1].verb == "toast" and nuts[-1].target == "frying pan"


def test_season_with_no_object_puts_the_unused_seasonings_on_what_was_just_worked():
    steps = lines(task(["bread", "tomato", "salt", "pepper"], "Lay the bread on a plate.",
                       "Put the tomato on the bread.", "Season and serve."))
    assert StepLine("sprinkle", ("salt", "pepper"), "on", "tomato") in steps
    assert not any(s.verb == "serve" and s.objects in (("salt",), ("pepper",)) for s in steps)


def test_serving_what_lies_in_its_package_ends():
    # the bottom of a stack is found by following places: a thing with none is its own
    steps = lines(task(["salt", "bread"], "Serve the salt.", "Move the bread to a plate and serve."))
    assert StepLine("serve", ("salt",), "on", "plate") in steps
    moved = [s for s in steps if s.objects == ("bread",)]
    assert moved == [StepLine("move", ("bread",), "on", "serving plate")]  # served already


# ----------------------------------------------------------------------------- a cook's reading


def test_a_verb_right_after_until_is_the_state_awaited():
    clauses = split_clauses(("Pour in the eggs and stir gently until just set.",
                             "Cook until set, then serve."))
    assert [c.verb for c in clauses] == ["pour", "stir", "cook", "serve"]
    assert clauses[1].tail == ("until", "just", "set")


def test_stirring_until_set_in_a_pan_on_the_lit_stove_cooks_it():
    steps = lines(task(["egg", "milk", "butter"], "Whisk the eggs and milk in a mixing bowl.",
                       "Melt the butter in a frying pan.",
                       "Pour in the eggs and stir gently until just set."))
    stir = next(i for i, s in enumerate(steps) if s.verb == "stir" and s.target == "frying pan")
    assert steps[stir + 1].verb == "cook" and steps[stir + 1].objects == (steps[stir].product,)
    # stirred until smooth in a cold bowl, nothing is cooked
    cold = lines(task(["egg", "milk"], "Whisk the eggs and milk in a mixing bowl until smooth."))
    assert "cook" not in verbs(cold)


def test_a_mixture_named_after_it_went_into_another_is_that_one():
    steps = lines(task(["egg", "ham"], "Beat the eggs in a mixing bowl.", "Add the ham and mix.",
                       "Heat a frying pan.", "Pour the egg mixture into the pan and cook until set."))
    poured = [s for s in steps if s.verb == "pour" and s.target == "frying pan"]
    assert poured and poured[0].objects == (next(s.product for s in steps if s.verb == "mix"),)


def test_what_is_served_after_seasoning_is_the_dish_not_the_seasoning():
    steps = lines(task(["egg", "salt", "pepper"], "Beat the eggs in a mixing bowl.",
                       "Cook the eggs in a frying pan.", "Season with salt and pepper and serve on a plate."))
    served = [s for s in steps if s.target == "plate"]
    assert served and not {"salt", "pepper"} & set(served[0].objects)


def test_everything_put_in_the_bowl_is_all_there_is_and_a_liquid_is_poured():
    steps = lines(task(["tomato", "cucumber", "olive oil"], "Chop the tomatoes and cucumber.",
                       "Put everything in a salad bowl."))
    into_bowl = {o: s.verb for s in steps if s.target == "salad bowl" for o in s.objects}
    assert into_bowl == {"tomato": "put", "cucumber": "put", "olive oil": "pour"}
    rest = lines(task(["tomato", "cucumber", "olive oil"], "Chop the tomatoes and put them in a salad bowl.",
                      "Add everything else."))
    assert {o for s in rest if s.target == "salad bowl" for o in s.objects} >= {"cucumber", "olive oil"}


def test_a_bake_that_names_nothing_bakes_what_was_just_worked():
    steps = lines(task(["bread", "butter", "garlic"], "Preheat the oven to 200 C.",
                       "Mix the butter and garlic in a small bowl.", "Spread the garlic butter on the bread.",
                       "Bake for 8 minutes until golden."))
    assert [(s.verb, s.objects) for s in steps if s.verb == "bake"] == [("bake", ("bread",))]

"""The rules that turn FOON units into a robot-complete subgoal sequence
(`domains.foon.rules`, `domains.foon.implicit`), each on a hand-written snippet (not FOON-111 data)."""

from __future__ import annotations

import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.core import Subgoal
from domains.foon.format import parse_subgraph
from domains.foon.reading import read
from domains.foon.subgoals import derive_annotated_subgoals, derive_subgoals
from domains.kinds import is_appliance_label
from domains.pddl.compile import compile_recipe
from domains.pddl.environment import quiet_environment
from domains.pddl.world import build_world
from domains.recipe import Recipe
from verify.symbolic import validate


def unit(inputs: list[str], motion: str, outputs: list[str]) -> str:
    """One functional unit in FOON's text format from compact node specs:
    "*pot; contains {salt}; on [stove]" is the moving pot, holding salt, on the stove."""
    return "".join(_node(spec) for spec in inputs) + f"M\t{motion}\t<Assumed>\n" \
        + "".join(_node(spec) for spec in outputs) + "//\n"


def _node(spec: str) -> str:
    label, *states = [part.strip() for part in spec.split(";")]
    lines = [f"O\t{label.lstrip('*')}\t{int(label.startswith('*'))}"]
    for state in states:
        name, _, argument = state.partition(" ")
        lines.append(f"S\t{name}\t{argument}" if argument else f"S\t{name}")
    return "\n".join(lines) + "\n"


def derive(*units: str) -> list[Subgoal]:
    return derive_subgoals(read(parse_subgraph("".join(units), name="snippet")))


def annotate(*units: str) -> list[tuple[Subgoal, bool]]:
    """The derived subgoals, each with whether it is an implicit step."""
    return derive_annotated_subgoals(read(parse_subgraph("".join(units), name="snippet")))


def sg(actions: str, obj: str, relation: str, target: str) -> Subgoal:
    return Subgoal(tuple(actions.split("+")), obj, relation, target)


def verdict(*units: str):
    quiet_environment()
    subgraph = parse_subgraph("".join(units), name="snippet")
    recipe = Recipe(subgraph.name, subgraph)
    return validate(compile_recipe(recipe, DEFAULT_KITCHEN), recipe.subgoals)


# ----------------------------------------------------------------------------- labels


@pytest.mark.parametrize("label, expected", [
    ("stove", True), ("food processor", True), ("hot plate", True), ("waffle iron", True),
    ("toaster oven", True), ("blender lid", False), ("food processor bowl", False),
    ("blender cup", False), ("grill pan", False), ("onion", False),
    ("grilled shrimp", False), ("grilled cheese sandwich", False)])
def test_a_part_named_after_its_appliance_is_not_the_appliance(label, expected):
    assert is_appliance_label(label) is expected


# ----------------------------------------------------------------------------- lids


def test_a_lid_state_that_disappears_is_the_other_setting():
    uncover = unit(["pot; covered; contains {rice}", "*pot lid; on [pot]"], "uncover",
                   ["pot; contains {rice}", "*pot lid"])
    assert derive(uncover) == [sg("open", "pot", "open", "pot")]


def test_covered_by_a_lid_closes_the_vessel_not_the_lid():
    cover = unit(["blender cup; contains {milk}", "*blender lid"], "cover",
                 ["blender cup; covered [blender lid]; contains {milk}", "*blender lid; on [blender cup]"])
    assert derive(cover) == [sg("open", "blender cup", "closed", "blender cup")]


def test_unwrapping_food_is_no_step():
    unwrap = unit(["*butter; wrapped; on [plate]"], "unwrap", ["*butter; unwrapped; on [plate]"])
    assert derive(unwrap) == []


# ----------------------------------------------------------------------------- containers that move


def test_a_moving_item_named_only_in_a_holder_goes_into_it():
    sprinkle = unit(["bowl; contains {egg}", "*shaker; contains {salt}", "*salt; in [shaker]"],
                    "sprinkle", ["bowl; contains {egg,salt}"])
    assert derive(sprinkle) == [sg("sprinkle", "salt", "in", "bowl")]


def test_a_pour_between_two_vessels_of_one_name_is_no_step():
    # Two bowls of one label: the world has one bowl, so the milk already lies in it, and a
    # move to where a thing lies changes nothing.
    pour = unit(["*bowl; contains {milk}", "bowl; contains {egg}"], "pour", ["bowl; contains {egg,milk}"])
    assert derive(pour) == []


def test_what_a_drained_vessel_loses_goes_into_the_sink():
    drain = unit(["*pot; contains {water,potato}", "sink; empty"], "drain", ["*pot; contains {potato}"])
    assert derive(drain) == [sg("pour", "water", "in", "sink")]


def test_a_drained_vessel_with_nowhere_to_drain_makes_no_step():
    drain = unit(["*tin can; contains {water,tuna}"], "drain", ["*tin can; contains {tuna}"])
    assert derive(drain) == []


def test_heating_a_vessel_heats_what_the_sequence_put_in_it():
    # The pot is first seen nowhere: it is put on the stove before the heat.
    put = unit(["*onion", "pot; empty"], "pick-and-place", ["*onion; in [pot]", "pot; contains {onion}"])
    elsewhere = unit(["*leek", "pan; empty"], "pick-and-place", ["*leek; in [pan]", "pan; contains {leek}"])
    simmer = unit(["*pot; contains {onion,leek}; on [stove]", "stove; on"], "simmer",
                  ["*pot; contains {onion,leek}; on [stove]"])
    assert derive(put, elsewhere, simmer)[2:] == [sg("pick-and-place", "pot", "on", "stove"),
                                                  sg("heat", "onion", "in", "pot")]


def test_cutting_a_package_open_opens_it():
    cut_open = unit(["*packet; sealed; contains {salmon}", "*scissors"], "cut open",
                    ["packet; opened; contains {salmon}"])
    assert derive(cut_open) == [sg("open", "packet", "open", "packet")]


def test_a_container_under_a_food_skill_is_only_placed():
    # Foil torn and spread on the counter: placed there. A tool is never placed.
    spread = unit(["*box; contains {foil}", "*aluminium foil; in [box]"], "spread",
                  ["*aluminium foil; on [counter]"])
    stir = unit(["*spoon"], "stir", ["*spoon"])
    assert derive(spread, stir) == [sg("pick-and-place", "aluminium foil", "on", "counter")]


def test_a_tool_is_never_placed():
    # A grater set over a bowl is held while it works, not a step of its own.
    place = unit(["bowl; empty", "*grater"], "pick-and-place", ["bowl; under [grater]", "*grater; on [bowl]"])
    assert derive(place) == []


LETTUCE = [unit(["*packet; contains {lettuce}", "*lettuce; in [packet]"], "remove", ["*lettuce; whole"]),
           unit(["cutting board; empty", "*lettuce; whole"], "tear apart",
                ["cutting board; contains {lettuce}", "*lettuce; leaf; on [cutting board]"])]


def test_a_thing_is_put_where_it_is_cut_first():
    # Taken out of its packet to no place the unit names, the lettuce stays put: no step.
    annotated = annotate(*LETTUCE)
    assert annotated == [(sg("pick-and-place", "lettuce", "on", "cutting board"), True),
                             (sg("cut", "lettuce", "on", "cutting board"), False)]
    assert verdict(*LETTUCE).valid


# ----------------------------------------------------------------------------- heat sources


def test_heating_the_grill_is_switching_it_on():
    assert derive(unit(["*grill; off"], "heat", ["grill; on"])) == [sg("switch", "grill", "on", "grill")]


def test_preheating_a_pan_switches_the_stove_under_it_once():
    place = unit(["*frying pan; empty", "stove; off"], "pick-and-place",
                 ["*frying pan; on [stove]", "stove; off; under [frying pan]"])
    preheat = unit(["*frying pan; on [stove]"], "preheat", ["*frying pan; hot; on [stove]"])
    again = unit(["stove; on"], "turn on", ["stove; on"])
    assert derive(place, preheat, again) == [sg("pick-and-place", "frying pan", "on", "stove"),
                                             sg("switch", "stove", "on", "stove")]


BOIL = [unit(["stove; off"], "pick-and-place", ["stove; off"]),
        unit(["pot; empty", "*egg; whole"], "pick-and-place", ["pot; contains {egg}", "*egg; in [pot]"]),
        unit(["pot; contains {egg}", "egg; in [pot]"], "boil", ["egg; boiled; in [pot]"])]


def test_heating_puts_the_vessel_on_the_heat_source_and_switches_it_on():
    annotated = annotate(*BOIL)
    assert annotated[-3:] == [(sg("pick-and-place", "pot", "on", "stove"), True),
                              (sg("switch", "stove", "on", "stove"), True),
                              (sg("heat", "egg", "in", "pot"), False)]


def test_the_heat_source_is_the_one_the_unit_shows_something_on():
    # The recipe has a kettle too; the unit shows the other pan on the stove.
    kettle = unit(["*kettle; off"], "turn on", ["*kettle; on"])
    fry = unit(["pan; contains {egg}; on [stove]", "wok; contains {leek}", "*leek; in [wok]"],
               "cook and stir", ["*leek; cooked; in [wok]"])
    assert derive(kettle, fry)[1] == sg("pick-and-place", "wok", "on", "stove")


def test_heating_with_the_implicit_steps_validates():
    assert verdict(*BOIL).valid


# ----------------------------------------------------------------------------- packages


JAR = [unit(["*jar; closed; contains {rice}", "rice; in [jar]", "pot; empty"], "pour",
            ["pot; contains {rice}", "*rice; in [pot]"])]


def test_pouring_out_of_a_closed_container_opens_it_first():
    annotated = annotate(*JAR)
    assert annotated == [(sg("open", "jar", "open", "jar"), True), (sg("pour", "rice", "in", "pot"), False)]
    assert verdict(*JAR).valid


# ----------------------------------------------------------------------------- products


SAUCE = [unit(["cup; empty", "*bottle; contains {oil}", "*oil; in [bottle]"], "pour",
              ["cup; contains {oil}", "*oil; in [cup]"]),
         unit(["bowl; contains {salt,oil}", "*whisk"], "whisk",
              ["sauce; contains {salt,oil}; in [bowl]", "bowl; contains {sauce}"])]


def test_a_component_left_elsewhere_is_gathered_before_the_product_is_made():
    # The oil goes into a cup; the annotation then lists it in the bowl, never poured there.
    annotated = annotate(*SAUCE)
    assert annotated[1:] == [(sg("pick-and-place", "oil", "in", "bowl"), True),
                             (sg("mix", "sauce", "in", "bowl"), False)]
    assert verdict(*SAUCE).valid


def test_a_component_already_in_another_product_is_not_gathered():
    dressing = unit(["jar; contains {vinegar,honey}", "*spoon"], "stir",
                    ["dressing; contains {vinegar,honey}; in [jar]", "jar; contains {dressing}"])
    salad = unit(["bowl; contains {dressing,vinegar,lettuce}", "*spoon"], "toss",
                 ["salad; in [bowl]", "bowl; contains {salad}"])
    subgoals = derive(dressing, salad)
    assert sg("pick-and-place", "vinegar", "in", "bowl") not in subgoals
    assert sg("pick-and-place", "lettuce", "in", "bowl") not in subgoals  # it starts there


COCKTAIL = [unit(["glass; empty", "*jigger; contains {vodka}", "*vodka; in [jigger]"], "pour",
                 ["glass; contains {vodka}", "*vodka; in [glass]"]),
            unit(["glass; contains {vodka}", "ice; in [glass]", "*jar; contains {tomato juice}",
                  "*tomato juice; in [jar]"], "pour",
                 ["glass; contains {vodka,ice,tomato juice}", "*tomato juice; in [glass]",
                  "cocktail; contains {vodka,ice,tomato juice}; in [glass]"])]


def test_a_pour_that_names_a_mixture_pours_then_mixes():
    assert derive(*COCKTAIL)[1:] == [sg("pour", "tomato juice", "in", "glass"),
                                     sg("mix", "cocktail", "in", "glass")]
    assert verdict(*COCKTAIL).valid


def test_what_goes_onto_a_poured_mixture_goes_once_it_is_made():
    salad = unit(["bowl; contains {tomato,olive}", "*spoon; contains {feta}", "*feta; in [spoon]"],
                 "pour", ["feta; in [salad]", "salad; contains {tomato,olive}; in [bowl]"])
    assert derive(salad) == [sg("mix", "salad", "in", "bowl"), sg("pour", "feta", "in", "salad")]


SOUP = [unit(["pot; contains {onion}; on [stove]", "*broth; in [jug]"], "pour",
             ["pot; contains {onion,broth}; on [stove]", "broth; in [pot]"]),
        unit(["pot; contains {onion,broth}; on [stove]", "*flour; in [spoon]", "*whisk"], "pour and mix",
             ["pot; contains {onion,broth,flour}; on [stove]",
              "soup; contains {onion,broth,flour}; in [pot]"])]


def test_a_pour_and_mix_that_names_a_mixture_pours_then_mixes():
    # The flour has no output node: it goes into the pot that now holds it; then the soup
    # is mixed there. Pouring the soup itself would pour what no unit has made.
    assert derive(*SOUP)[1:] == [sg("mix+pour", "flour", "in", "pot"), sg("mix", "soup", "in", "pot")]
    assert verdict(*SOUP).valid


BURGER = [unit(["*patty; on [grill]", "plate; contains {bun}", "bun; on [plate]"], "pick-and-place",
               ["hamburger; contains {patty}; on [plate]", "patty; on [bun]"])]


def test_a_move_that_names_a_product_of_what_it_moves_moves_it_first():
    assert derive(*BURGER) == [sg("pick-and-place", "patty", "on", "bun"),
                               sg("pick-and-place", "hamburger", "on", "plate")]
    assert verdict(*BURGER).valid


def test_an_unflagged_item_that_changes_place_is_the_one_moved():
    # FOON flags the pancake, which stays on the plate; the sugar is what moves.
    sugar = unit(["*pancake; on [plate]", "cup; contains {sugar}", "sugar; powder; in [cup]"], "sprinkle",
                 ["pancake; contains {sugar}; on [plate]", "sugar; powder; on [pancake]"])
    assert derive(sugar) == [sg("sprinkle", "sugar", "on", "pancake")]


def test_a_place_no_object_has_is_the_vessel_that_holds_what_lies_there():
    beans = [unit(["foil; on [counter]", "*bean; on [plate]"], "pick-and-place",
                  ["foil; contains {bean}; on [counter]", "*bean; on [sheet]"]),
             unit(["grill; off"], "turn on", ["grill; on"]),
             unit(["*foil; contains {bean}; on [counter]", "bean; on [sheet]", "grill; on"], "pick-and-place",
                  ["foil; contains {bean}; on [grill]", "bean; on [sheet]"]),
             unit(["grill; on", "foil; contains {bean}; on [grill]", "bean; on [sheet]"], "cook",
                  ["foil; contains {bean}; on [grill]", "bean; cooked; in [foil]"])]
    subgoals = derive(*beans)
    assert subgoals[0] == sg("pick-and-place", "bean", "on", "foil")
    assert "sheet" not in {g.target for g in subgoals}
    assert verdict(*beans).valid


def test_a_place_named_as_a_holders_contents_named_it_is_that_thing_until_one_is_made():
    # The tray "contains {kofta}" as the "lentil kofta" goes in; paprika goes "on [kofta]"
    # before any unit makes a kofta (the last one does, with the pickle).
    kofta = [unit(["*lentil kofta; on [board]", "tray; empty"], "pick-and-place",
                  ["tray; contains {kofta}", "*lentil kofta; in [tray]"]),
             unit(["bowl; contains {paprika}", "*paprika; in [bowl]", "lentil kofta; in [tray]"], "sprinkle",
                  ["lentil kofta; contains {paprika}; in [tray]", "*paprika; on [kofta]"]),
             unit(["*pickle; in [jar]", "lentil kofta; contains {paprika}; in [tray]"], "pick-and-place",
                  ["kofta; contains {lentil kofta,pickle}; in [tray]", "*pickle; in [tray]"])]
    subgoals = derive(*kofta)
    assert sg("sprinkle", "paprika", "on", "lentil kofta") in subgoals
    assert "kofta" not in {g.target for g in subgoals}
    assert verdict(*kofta).valid
    # once a kofta exists, "[kofta]" is that kofta
    later = unit(["*olive; in [jar]", "kofta; in [tray]"], "pick-and-place", ["*olive; on [kofta]"])
    assert derive(*kofta, later)[-1] == sg("pick-and-place", "olive", "on", "kofta")


def test_nothing_goes_into_the_holder_a_unit_sprinkles_out_of():
    # The seeds leave their bowl for the salad; the salad said to end "in [bowl]" stays put.
    salad = [unit(["salad; in [mixing bowl]", "bowl; contains {seed}", "*seed; in [bowl]"], "sprinkle",
                  ["mixing bowl; contains {salad}", "salad; contains {seed}; in [bowl]",
                   "*seed; on [salad]"])]
    subgoals = derive(*salad)
    assert subgoals == [sg("sprinkle", "seed", "on", "salad")]
    assert verdict(*salad).valid


def test_food_a_unit_moves_but_never_places_is_what_its_product_is_made_of():
    # The egg is cracked over the dough: the egg, not the dough, becomes the yolk.
    crack = unit(["*egg; whole", "dough; contains {bacon}; on [paper]"], "crack",
                 ["dough; contains {bacon,yolk}; on [paper]", "*yolk; on {dough}"])
    assert world_of(crack).products["yolk"] == {"egg"}


def test_an_appliance_a_unit_names_only_once_it_is_off_is_no_product():
    # Taking the tray out of the oven: the oven appears only as an output, now off.
    out = [unit(["oven; off"], "turn on", ["oven; on"]),
           unit(["*tray; in [oven]", "oven; on"], "remove", ["oven; off"])]
    assert derive(*out)[-1] == sg("switch", "oven", "off", "oven")


def test_food_on_a_spoon_stirred_into_a_pot_goes_into_the_pot():
    salt = unit(["pot; contains {water}; on [stove]", "*spoon; contains {salt}", "*salt; in [spoon]"], "stir",
                ["pot; contains {saltwater}; on [stove]"])
    assert derive(salt) == [sg("mix", "salt", "in", "pot")]


def test_a_squeezer_is_a_vessel_not_food():
    juice = unit(["squeezer; empty", "*lemon; halved; on [board]"], "squeeze",
                 ["squeezer; contains {lemon juice}; on [surface]", "lemon juice; in [squeezer]"])
    assert world_of(juice).products["lemon juice"] == {"lemon"}


# ----------------------------------------------------------------------------- the world's goal and products


def world_of(*units: str):
    return build_world(read(parse_subgraph("".join(units), name="snippet")), DEFAULT_KITCHEN)


BEANS = [unit(["pot; empty", "*water; in [jug]"], "pour", ["pot; contains {water}", "*water; in [pot]"]),
         unit(["bowl; empty", "*cilantro; chopped; on [cutting board]"], "pick-and-place",
              ["bowl; contains {cilantro}", "*cilantro; chopped; in [bowl]"]),
         unit(["pot; contains {water}", "*bean; in [can]"], "pour",
              ["pot; contains {water,bean}", "*bean; in [pot]"]),
         unit(["*bowl; contains {cilantro}", "pot; contains {water,bean}"], "pour",
              ["pot; contains {water,bean,cilantro}"])]


def test_an_item_a_later_unit_shows_in_another_holder_leaves_the_goal():
    # The cilantro's last node leaves it in the bowl; the bowl is then poured into the pot.
    world = world_of(*BEANS)
    assert "cilantro" not in world.goal_locations
    assert ("cilantro", "cut") not in world.goal_states
    # The water, listed among the pot's contents after its last node, stays in the goal.
    assert world.goal_locations["water"] == ("in", "pot")
    assert world.goal_locations["bean"] == ("in", "pot")
    assert verdict(*BEANS).valid


def test_what_a_drain_leaves_out_of_its_vessel_leaves_the_goal():
    boil = [unit(["pot; empty", "*water; in [jug]"], "pour", ["pot; contains {water}", "*water; in [pot]"]),
            unit(["pot; contains {water}", "*potato; on [cutting board]"], "pick-and-place",
                 ["pot; contains {water,potato}", "*potato; in [pot]"]),
            unit(["*pot; contains {water,potato}", "sink; empty"], "drain", ["*pot; contains {potato}"])]
    world = world_of(*boil)
    assert world.goal_locations["potato"] == ("in", "pot")
    assert "water" not in world.goal_locations


def test_the_finished_dish_stays_in_the_goal():
    # The annotation makes the pasta a component of the lemon juice squeezed over it;
    # the dish is still the pasta on the plate.
    squeeze = unit(["pan; contains {pasta}", "*pasta; in [pan]", "*lemon; in [pan]"], "squeeze",
                   ["lemon juice; in [pan]", "pan; contains {pasta,lemon juice}"])
    serve = unit(["*pan; contains {pasta,lemon juice}", "*pasta; in [pan]", "plate; empty"], "pour",
                 ["*pasta; on [plate]", "plate; contains {pasta}"])
    world = world_of(squeeze, serve)
    assert "pasta" in world.products["lemon juice"]
    assert world.goal_locations["pasta"] == ("on", "plate")


DRESSING = unit(["jar; contains {vinegar,honey}", "*spoon"], "stir",
                ["dressing; contains {vinegar,honey}; in [jar]", "jar; contains {dressing}"])


def test_what_a_unit_moves_and_no_output_names_leaves_the_goal():
    # Stirred in, the salt is now part of the pot's "saltwater": it lies on no spoon.
    salt = [unit(["*spoon; empty", "*salt; in [jar]"], "scoop",
                 ["spoon; contains {salt}", "salt; in [spoon]"]),
            unit(["pot; contains {water}; on [stove]", "*spoon; contains {salt}", "*salt; in [spoon]"],
                 "stir", ["pot; contains {saltwater}; on [stove]"])]
    assert "salt" not in world_of(*salt).goal_locations


def test_a_component_already_in_an_earlier_product_is_none_of_a_later_one():
    pour = unit(["*jar; contains {dressing}", "*dressing; in [jar]", "bowl; contains {lettuce}"], "pour",
                ["*dressing; in [bowl]", "bowl; contains {lettuce,dressing}"])
    salad = unit(["bowl; contains {dressing,vinegar,lettuce}", "*spoon"], "toss",
                 ["salad; in [bowl]", "bowl; contains {salad}"])
    world = world_of(DRESSING, pour, salad)
    assert world.products["dressing"] == {"vinegar", "honey"}
    assert world.products["salad"] == {"dressing", "lettuce"}
    assert verdict(DRESSING, pour, salad).valid


def test_a_product_of_nothing_but_earlier_products_is_made_of_them():
    # Everything the annotation lists in the glaze went into the dressing first.
    glaze = unit(["jar; contains {dressing,vinegar,honey}", "*spoon"], "whisk",
                 ["glaze; in [jar]", "jar; contains {glaze}"])
    assert world_of(DRESSING, glaze).products["glaze"] == {"dressing"}


# ----------------------------------------------------------------------------- the world's kinds


def test_a_stove_named_only_as_a_place_is_the_kitchens_appliance():
    boil = [unit(["pot; empty", "*egg; whole"], "pick-and-place", ["pot; contains {egg}", "*egg; in [pot]"]),
            unit(["pot; contains {egg}; on [stove]", "egg; in [pot]"], "boil", ["egg; boiled; in [pot]"])]
    world = world_of(*boil)
    assert world.kinds["stove"] == "appliance" and "stove" in world.heat_sources
    assert "stove" in world.powered  # on, as an appliance is unless its first node says off
    assert verdict(*boil).valid


def test_an_appliance_the_recipe_never_names_starts_off():
    """A toaster only a proposal brings in is idle: switching it off changes nothing, so a
    plan that does so fails at that step; switching it on first makes the step real."""
    boil = [unit(["pot; empty", "*egg; whole"], "pick-and-place", ["pot; contains {egg}", "*egg; in [pot]"]),
            unit(["pot; contains {egg}; on [stove]", "egg; in [pot]"], "boil", ["egg; boiled; in [pot]"])]
    quiet_environment()
    recipe = Recipe("snippet", parse_subgraph("".join(boil), name="snippet"))
    compiled = compile_recipe(recipe, DEFAULT_KITCHEN, extra_places=("toaster",))
    assert "toaster" in compiled.world.kinds and "toaster" not in compiled.world.powered
    off, on = (Subgoal(("switch",), "toaster", setting, "toaster") for setting in ("off", "on"))
    gold = list(recipe.subgoals)
    assert validate(compiled, gold).valid
    broken = validate(compiled, [off, *gold])
    assert not broken.valid and broken.failing_step == 0
    assert validate(compiled, [on, off, *gold]).valid


def test_a_kettle_that_holds_its_water_is_an_appliance():
    kettle = [unit(["*kettle; empty", "*water; in [jug]"], "pour",
                   ["*kettle; contains {water}", "*water; in [kettle]"]),
              unit(["*kettle; contains {water}", "water; in [kettle]"], "boil",
                   ["*kettle; contains {water}", "water; boiled; in [kettle]"])]
    assert world_of(*kettle).kinds["kettle"] == "appliance"
    assert verdict(*kettle).valid
    # A Dutch oven on the stove is a pot.
    stew = unit(["*dutch oven; contains {beef}; on [stove]", "beef; in [dutch oven]"], "simmer",
                ["beef; cooked; in [dutch oven]"])
    assert world_of(stew).kinds["dutch oven"] == "container"


def test_on_with_contents_is_no_power_state():
    top = unit(["*onion; sliced; on [cutting board]", "dough; on [tray]"], "sprinkle",
               ["*onion; sliced; on {dough}; on [dough]"])
    world = world_of(top)
    assert world.kinds["onion"] == "item" and "onion" not in world.powered


def test_a_part_named_after_its_machine_is_no_tool():
    cover = unit(["blender cup; contains {milk}", "*blender lid"], "cover",
                 ["blender cup; covered [blender lid]; contains {milk}", "*blender lid; on [blender cup]"])
    pour = unit(["blender cup; empty", "*milk; in [carton]"], "pour",
                ["blender cup; contains {milk}", "*milk; in [blender cup]"])
    world = world_of(pour, cover)
    assert world.kinds["blender lid"] != "tool" and "blender lid" not in world.tools
    assert verdict(pour, cover).valid

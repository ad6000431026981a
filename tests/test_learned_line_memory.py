"""The line memory: each object's progress lines across the training recipes, recalled for a
request's own objects when its title is unlike every trained one (learned/line_memory.py)."""

from __future__ import annotations

import pytest
import torch

from domains.core import Subgoal
from learned.dataset import Sample
from learned.line_memory import LineMemory, compose, line_memory, unlike_titles

# names -> fixed directions, so that which is near is plain to read
VECTORS = {"onion": (1.0, 0.0, 0.0), "red onion": (0.97, 0.2, 0.0), "garlic": (0.6, 0.8, 0.0),
           "milk": (0.0, 0.0, 1.0), "stove": (0.0, 1.0, 0.0),
           "onion soup": (1.0, 0.0, 0.0), "onion broth": (0.9, 0.3, 0.0), "milkshake": (0.0, 0.0, 1.0)}


def _embed(names: list[str]) -> torch.Tensor:
    return torch.tensor([VECTORS[n] for n in names])


def _sg(action: str, obj: str, relation: str, target: str) -> Subgoal:
    return Subgoal((action,), obj, relation, target)


# an onion's steps, (actions, relation, target), and as subgoals
ON_BOARD, SLICED, IN_POT = ((("pick-and-place",), "on", "cutting board"), (("cut",), "on", "cutting board"),
                            (("pick-and-place",), "in", "pot"))
PLACE, SLICE, INTO_POT = (Subgoal(a, "onion", r, t) for a, r, t in (ON_BOARD, SLICED, IN_POT))


def _sample(recipe: str, *subgoals: Subgoal) -> Sample:
    return Sample(recipe, ("onion",), subgoals, "train")


TRAIN = [_sample("onion soup", PLACE, SLICE, INTO_POT),
         _sample("onion soup", PLACE, SLICE, INTO_POT),  # a second draw of the same recipe
         _sample("onion tart", PLACE, SLICE),
         _sample("fried onion", PLACE, SLICE, INTO_POT),
         _sample("stew", _sg("switch", "stove", "on", "stove"))]
MEMORY = line_memory(TRAIN)
HAVE = {"cutting board", "pot"}


def test_a_recipe_drawn_many_times_gives_its_line_once():
    assert MEMORY.lines["onion"] == {(ON_BOARD, SLICED, IN_POT): 2, (ON_BOARD, SLICED): 1}


def test_a_stored_memory_reads_back_the_same():
    assert LineMemory.from_dict(MEMORY.to_dict()) == MEMORY


def test_an_object_gets_the_line_most_recipes_agree_on_step_by_step():
    recalled = MEMORY.recall(["onion"], HAVE, _embed)
    assert recalled == {"onion": [ON_BOARD, SLICED, IN_POT]}


def test_the_majority_may_end_a_line():
    tarts = line_memory([_sample(f"tart {i}", PLACE, SLICE) for i in range(3)] + [TRAIN[0]])
    assert len(tarts.recall(["onion"], HAVE, _embed)["onion"]) == 2


def test_a_line_stops_before_a_target_the_request_lacks():
    # no pot at hand: the onion is still placed and sliced, and never put in a pot
    recalled = MEMORY.recall(["onion"], {"cutting board"}, _embed)
    assert recalled["onion"] == [ON_BOARD, SLICED]
    assert MEMORY.recall(["onion"], set(), _embed) == {}


def test_a_near_name_is_recalled_under_its_own_name_and_a_far_one_not_at_all():
    recalled = MEMORY.recall(["red onion", "garlic", "milk"], HAVE, _embed)
    assert set(recalled) == {"red onion"}


def test_a_step_on_its_own_object_follows_the_name():
    recalled = MEMORY.recall(["stove"], set(), _embed)
    assert recalled == {"stove": [(("switch",), "on", "stove")]}


def test_a_fine_tune_keeps_its_first_memory_without_counting_a_replayed_recipe_twice():
    tuned = line_memory(TRAIN[:2] + [_sample("milkshake", _sg("pour", "milk", "in", "blender"))], init=MEMORY)
    assert tuned.lines["onion"] == MEMORY.lines["onion"]
    assert ((("pour",), "in", "blender"),) in tuned.lines["milk"]


def test_only_titles_unlike_every_trained_one_are_unlike():
    assert unlike_titles(["onion broth", "milkshake"], ["onion soup"], _embed) == [False, True]


def test_compose_puts_a_line_where_the_plan_first_acts_on_its_object():
    stove = _sg("switch", "stove", "on", "stove")
    plan = [stove, _sg("pour", "onion", "in", "bowl"), _sg("mix", "onion", "in", "bowl"),
            _sg("pour", "milk", "in", "pot")]
    composed = compose(plan, {"onion": [ON_BOARD, SLICED], "red onion": [ON_BOARD]})
    assert composed == (_sg("pick-and-place", "red onion", "on", "cutting board"), stove, PLACE, SLICE,
                        _sg("pour", "milk", "in", "pot"))


def test_compose_without_lines_is_the_plan():
    plan = (PLACE, SLICE)
    assert compose(plan, {}) == plan


@pytest.mark.parametrize("objects", [[], ["onion"]])
def test_an_empty_memory_recalls_nothing(objects):
    assert LineMemory({}).recall(objects, HAVE, _embed) == {}


@pytest.fixture(scope="module")
def shipped():
    from learned.decode import load_proposer
    return load_proposer(compiled=False)


def test_the_shipped_model_keeps_its_own_plan_for_a_recipe_it_knows(shipped):
    request = "tomato soup", ["tomato", "onion", "salt", "water"]
    decoded = shipped.greedy(shipped.inputs([request[0]], [request[1]]))[0].subgoals
    assert shipped.recalled([request[0]], [request[1]], [()]) == [{}]
    assert shipped.candidates(*request)[0].subgoals == decoded


def test_the_shipped_model_recalls_lines_for_a_title_unlike_all_it_knows(shipped):
    title, ingredients = "Chengdu street-stall special", ["green beans", "garlic", "soy sauce"]
    recalled = shipped.recalled([title], [ingredients], [()])[0]
    assert "garlic" in recalled, "the shipped model recalls no line for garlic"
    lines = {}
    for sg in shipped.candidates(title, ingredients)[0].subgoals:
        lines.setdefault(sg.object, []).append((sg.actions, sg.relation, sg.target))
    assert {name: lines[name] for name in recalled} == recalled
    assert shipped.candidates(title, ingredients)[0].recalled == tuple(sorted(recalled))


def test_a_trained_title_is_never_unlike_and_needs_no_embedding():
    def refuse(names):
        raise AssertionError(f"embedded {names}")
    assert unlike_titles(["onion soup", "onion soup"], ["onion soup", "milkshake"], refuse) == [False, False]

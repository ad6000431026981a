"""Progress-line alignment on hand-built plans: each way a subgoal can fail, and pooling."""

from __future__ import annotations

from domains.core import Subgoal
from verify.metrics import (
    plan_exact,
    progress_lines,
    score,
    subgoal_successes,
    success_rate,
    whole_plan_exact,
)

P, POUR, CUT = ("pick-and-place",), ("pour",), ("cut",)
GOLD = (Subgoal(P, "onion", "on", "cutting board"), Subgoal(CUT, "onion", "on", "cutting board"),
        Subgoal(P, "carrot", "on", "cutting board"), Subgoal(P, "onion", "in", "pot"),
        Subgoal(POUR, "water", "in", "pot"))


def test_progress_lines_follow_each_object_in_order():
    lines = progress_lines(GOLD)
    assert lines["onion"] == [(P, "on", "cutting board"), (CUT, "on", "cutting board"), (P, "in", "pot")]
    assert lines["water"] == [(POUR, "in", "pot")]


def test_gold_plan_succeeds_everywhere():
    assert subgoal_successes(GOLD, GOLD) == [True] * 5
    assert success_rate([(GOLD, GOLD)]) == 1.0 and whole_plan_exact([(GOLD, GOLD)]) == 1.0


def test_interleaving_other_objects_differently_is_still_right():
    reordered = (GOLD[2], GOLD[0], GOLD[1], GOLD[4], GOLD[3])
    assert subgoal_successes(reordered, GOLD) == [True] * 5
    assert plan_exact(reordered, GOLD)


def test_swapping_steps_of_one_object_fails_both():
    swapped = (GOLD[1], GOLD[0]) + GOLD[2:]
    assert subgoal_successes(swapped, GOLD) == [False, False, True, True, True]


def test_wrong_object_fails():
    gen = (Subgoal(P, "potato", "on", "cutting board"),) + GOLD[1:]
    verdicts = subgoal_successes(gen, GOLD)
    assert verdicts[0] is False
    # and the onion's line is now one short, so its later steps misalign too
    assert verdicts == [False, False, True, False, True]


def test_wrong_target_fails():
    gen = GOLD[:3] + (Subgoal(P, "onion", "in", "frying pan"), GOLD[4])
    assert subgoal_successes(gen, GOLD) == [True, True, True, False, True]


def test_wrong_action_or_relation_fails():
    gen = (Subgoal(POUR, "onion", "on", "cutting board"), Subgoal(CUT, "onion", "in", "cutting board"))
    assert subgoal_successes(gen, GOLD) == [False, False]


def test_extra_step_fails_and_counts():
    gen = GOLD + (Subgoal(POUR, "water", "in", "pot"),)
    assert subgoal_successes(gen, GOLD)[-1] is False
    s = score([(gen, GOLD)])
    assert (s.generated, s.succeeded) == (6, 5) and s.whole_plan_exact == 0.0
    assert abs(s.success_rate - 5 / 6) < 1e-12


def test_missing_steps_keep_precision_but_not_exactness():
    s = score([(GOLD[:2], GOLD)])
    assert s.success_rate == 1.0 and s.whole_plan_exact == 0.0 and s.gold == 5


def test_pooling_over_plans_weights_by_subgoals():
    bad = (Subgoal(P, "x", "on", "y"),)
    s = score([(GOLD, GOLD), (bad, GOLD)])
    assert s.success_rate == 5 / 6 and s.whole_plan_exact == 0.5 and s.plans == 2
    assert score([]).success_rate == 0.0 and score([((), GOLD)]).whole_plan_exact == 0.0

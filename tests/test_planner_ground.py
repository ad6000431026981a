"""The planner's own grounding (verify/ground.py) and SAS+ task (verify/downward.py): plans
Fast Downward's search finds on them validate in unified-planning's simulator; conditional
and universal effects, disjunctions and "a fact both added and deleted ends true" keep
PDDL's meaning; a problem with no plan is unsolvable, by the relaxed analysis or by the
search; a problem outside the fragment goes to Fast Downward's translator."""

from __future__ import annotations

import time

import pytest
from unified_planning.model import Fluent, InstantaneousAction, Object, Problem, Variable
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import BoolType, IntType, Not, Or, PlanValidator, UserType

from domains.pddl.environment import quiet_environment
from verify.downward import SUCCESS, UNSOLVABLE, UNSOLVED_INCOMPLETE, run_search, sas_text
from verify.ground import NotGroundable, OutOfTime, ground
from verify.planner import SEARCHES

Place = UserType("Place")
Item = UserType("Item")


def _problem(goals: list, tokens: int = 1) -> Problem:
    """Items moved between places (a move leaves every place, a universal delete); a box is
    closed shut with what is in it (a universal conditional effect); a lamp is lit from either
    of two switches (a disjunction); `reset` deletes and adds `ready` at once (it ends true);
    `spend` uses up the one token to make a `coin` of an item, and no action gives a token back."""
    quiet_environment()
    at = Fluent("at", BoolType(), i=Item, p=Place)
    sealed, coin = Fluent("sealed", BoolType(), i=Item), Fluent("coin", BoolType(), i=Item)
    lit, ready, token = Fluent("lit", BoolType()), Fluent("ready", BoolType()), Fluent("token", BoolType())
    switch_a, switch_b = Fluent("switch_a", BoolType()), Fluent("switch_b", BoolType())
    problem = Problem("toy")
    for fluent in (at, sealed, coin, lit, ready, token, switch_a, switch_b):
        problem.add_fluent(fluent, default_initial_value=False)
    table, box, shelf = Object("table", Place), Object("box", Place), Object("shelf", Place)
    apple, pear = Object("apple", Item), Object("pear", Item)
    problem.add_objects([table, box, shelf, apple, pear])

    move = InstantaneousAction("move", i=Item, p=Place)
    i, p = move.parameters
    move.add_precondition(Not(at(i, p)))
    move.add_precondition(Not(sealed(i)))
    q = Variable("q", Place)
    move.add_effect(at(i, q), False, forall=[q])
    move.add_effect(at(i, p), True)
    close = InstantaneousAction("close")
    y = Variable("y", Item)
    close.add_effect(sealed(y), True, condition=at(y, box), forall=[y])
    light = InstantaneousAction("light")
    light.add_precondition(Or(switch_a, switch_b))
    light.add_effect(lit, True)
    reset = InstantaneousAction("reset")
    reset.add_effect(ready, False)
    reset.add_effect(ready, True)
    spend = InstantaneousAction("spend", i=Item)
    spend.add_precondition(token)
    spend.add_effect(token, False)
    spend.add_effect(coin(spend.parameter("i")), True)
    problem.add_actions([move, close, light, reset, spend])
    problem.set_initial_value(at(apple, table), True)
    problem.set_initial_value(at(pear, table), True)
    problem.set_initial_value(switch_b, True)
    problem.set_initial_value(token, tokens > 0)
    for goal in goals:
        problem.add_goal(goal(at, sealed, coin, lit, ready, apple, pear, box, shelf))
    return problem


def _plan(problem: Problem, tmp_path, search: str = "ff-greedy"):
    task = ground(problem)
    assert not task.unsolvable
    code, plan, log = run_search(task, SEARCHES[search], tmp_path, 30)
    return task, code, plan, log


def _validates(problem: Problem, plan) -> bool:
    actions = {a.name: a for a in problem.actions}
    objects = {o.name: o for o in problem.all_objects}
    steps = [ActionInstance(actions[op.action], tuple(objects[a] for a in op.args)) for op in plan]
    with PlanValidator(problem_kind=problem.kind) as validator:
        return validator.validate(problem, SequentialPlan(steps)).status.name == "VALID"


@pytest.mark.parametrize("search", sorted(SEARCHES))
def test_both_searches_find_a_plan_that_validates(tmp_path, search):
    """Into the box, shut it with the apple in it, and the pear on the shelf, unsealed."""
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: sealed(apple),
                        lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: at(pear, shelf),
                        lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: Not(sealed(pear))])
    _, code, plan, _ = _plan(problem, tmp_path, search)
    assert code == SUCCESS and plan
    assert _validates(problem, plan)
    assert [op.action for op in plan].count("close") == 1


def test_a_universal_delete_leaves_one_place_and_the_disjunction_is_split(tmp_path):
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: at(apple, shelf),
                        lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: lit])
    task, code, plan, _ = _plan(problem, tmp_path)
    assert code == SUCCESS and _validates(problem, plan)
    move = next(op for op in task.operators if (op.action, op.args) == ("move", ("apple", "shelf")))
    index = {name: i for i, name in enumerate(task.facts)}
    # Leaves the table (where it can be) and goes onto the shelf; it is never "at apple" twice.
    assert -(index["at(apple, table)"] + 1) in move.sets and index["at(apple, shelf)"] + 1 in move.sets
    # switch_b never changes and is true, so "light" needs nothing; switch_a is false for good.
    light = [op for op in task.operators if op.action == "light"]
    assert len(light) == 1 and not light[0].precondition


def test_a_fact_both_added_and_deleted_ends_true(tmp_path):
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: ready])
    task, code, plan, _ = _plan(problem, tmp_path)
    assert code == SUCCESS and [op.action for op in plan] == ["reset"]
    reset = next(op for op in task.operators if op.action == "reset")
    assert reset.sets == {task.facts.index("ready()") + 1} and not reset.conditional


def test_a_goal_unreachable_even_without_deletes_is_unsolvable_without_search():
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: coin(apple)], tokens=0)
    task = ground(problem)
    assert task.unsolvable and not task.operators


def test_a_goal_only_deletes_rule_out_is_unsolvable_by_the_search(tmp_path):
    """One token, two coins: reachable when deletes are ignored, impossible with them."""
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: coin(apple),
                        lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: coin(pear)])
    _, code, plan, _ = _plan(problem, tmp_path)
    assert code in (UNSOLVABLE, UNSOLVED_INCOMPLETE) and plan == []


def test_the_sas_file_keeps_the_translators_rules():
    """A changed variable's precondition sits in its effects, never among the prevail
    conditions, and no effect's condition names a variable of the precondition."""
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: sealed(apple)])
    text = sas_text(ground(problem))
    operators = text.split("begin_operator\n")[1:]
    assert operators
    for block in operators:
        lines = block.split("\n")
        prevail = [tuple(map(int, line.split())) for line in lines[2:2 + int(lines[1])]]
        count = int(lines[2 + int(lines[1])])
        effects = [list(map(int, line.split())) for line in lines[3 + int(lines[1]):][:count]]
        changed = {e[-3] for e in effects}
        assert not changed & {v for v, _ in prevail}
        precondition_vars = {v for v, _ in prevail} | {e[-3] for e in effects if e[-2] != -1}
        for e in effects:
            conditions = {e[1 + 2 * k] for k in range(e[0])}
            assert not conditions & precondition_vars


def test_a_numeric_fluent_is_outside_the_fragment():
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: lit])
    problem.add_fluent(Fluent("count", IntType()), default_initial_value=0)
    with pytest.raises(NotGroundable):
        ground(problem)


def test_grounding_stops_at_its_deadline():
    """The planner's child answers by its time limit even while it grounds."""
    problem = _problem([lambda at, sealed, coin, lit, ready, apple, pear, box, shelf: lit])
    with pytest.raises(OutOfTime):
        ground(problem, deadline=time.monotonic() - 1)
    assert not ground(problem, deadline=time.monotonic() + 60).unsolvable

"""The pure-symbolic planner: Fast Downward's plans validate; other initial states and
goals; unsolvable goals, hard time limits and bad options are reported as such."""

from __future__ import annotations

import pytest
from unified_planning.shortcuts import SequentialSimulator

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.foon.format import parse_subgraph
from domains.pddl.compile import compile_recipe
from domains.pddl.environment import quiet_environment
from domains.recipe import Recipe
from verify.planner import SymbolicOptions, plan_symbolic
from verify.symbolic import validate

# Two units: a tomato from its basket onto the board, then sliced there.
SLICED_TOMATO = """\
O\ttomato\t1
S\twhole
S\tin\t[basket]
O\tbasket\t0
S\tcontains\t{tomato}
O\tcutting board\t0
S\tempty
M\tpick-and-place\t<Assumed>
O\ttomato\t1
S\twhole
S\ton\t[cutting board]
O\tbasket\t0
S\tempty
O\tcutting board\t0
S\tcontains\t{tomato}
//
O\ttomato\t1
S\twhole
S\ton\t[cutting board]
O\tcutting board\t0
S\tcontains\t{tomato}
O\tknife\t0
M\tslice\t<Assumed>
O\ttomato\t1
S\tsliced
S\ton\t[cutting board]
//
"""


@pytest.fixture(scope="module")
def compiled():
    quiet_environment()
    recipe = Recipe("sliced tomato", parse_subgraph(SLICED_TOMATO, name="sliced tomato"))
    return compile_recipe(recipe, DEFAULT_KITCHEN)


def test_fast_downward_plan_validates(compiled):
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=30))
    assert result.status == "solved", result.reason
    assert result.reason is None and 0 < result.seconds < 35
    assert validate(compiled, result.subgoals).valid
    assert any(s.actions == ("cut",) and s.object == "tomato" for s in result.subgoals)


@pytest.mark.parametrize("search", ["ff-greedy", "lama-first"])
def test_each_search_plans_on_the_task_ground_here_and_reports_its_figures(compiled, search):
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=30, search=search))
    assert result.status == "solved", result.reason
    assert validate(compiled, result.subgoals).valid
    figures = result.statistics
    assert {"translator_seconds", "operators", "expanded", "generated", "search_seconds"} <= set(figures)
    assert figures["operators"] > 0 and figures["generated"] >= figures["expanded"] > 0


def test_a_problem_outside_the_grounding_goes_to_fast_downwards_translator(compiled, monkeypatch):
    """Where `verify.ground` declines, unified-planning and the translator plan it, as before."""
    import verify.planner
    from verify.ground import NotGroundable

    def decline(problem, **options):
        raise NotGroundable("declined for the test")

    monkeypatch.setattr(verify.planner, "ground", decline)
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=60))
    assert result.status == "solved", result.reason
    assert validate(compiled, result.subgoals).valid
    assert result.statistics["operators"] > 0  # read from the translator's log


def test_planners_started_together_from_one_folder_do_not_collide(compiled, tmp_path, monkeypatch):
    """Fast Downward writes output.sas where it runs; each planner gets a folder of its own,
    so concurrent calls never read each other's translation, and none is left behind."""
    from concurrent.futures import ThreadPoolExecutor

    monkeypatch.chdir(tmp_path)
    with ThreadPoolExecutor(3) as pool:
        results = list(pool.map(lambda _: plan_symbolic(compiled, SymbolicOptions(time_limit=30)), range(3)))
    assert [r.status for r in results] == ["solved"] * 3, [r.reason for r in results]
    assert not list(tmp_path.iterdir())


def test_plans_from_a_mid_plan_state_to_other_goals(compiled):
    v, obj = compiled.vocabulary, compiled.objects
    first = Subgoal(("pick-and-place",), "tomato", "on", "cutting board")
    with SequentialSimulator(compiled.problem) as simulator:
        state = simulator.apply(simulator.get_initial_state(), compiled.ground(first).action)
    goal = v.has(obj["tomato"], v.states["cut"])
    for initial in (state, {f: state.get_value(f) for f in compiled.problem.initial_values}):
        result = plan_symbolic(compiled, SymbolicOptions(time_limit=30), initial, [goal])
        assert result.status == "solved", result.reason
        assert [s.actions for s in result.subgoals] == [("cut",)]
    assert compiled.problem.initial_values[v.on_work_surface(obj["tomato"])].is_false()  # untouched


def test_unreachable_goal_is_unsolvable(compiled):
    v, obj = compiled.vocabulary, compiled.objects
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=30),
                           goals=[v.has(obj["basket"], v.states["cut"])])  # baskets are not food
    assert result.status == "unsolvable" and not result.subgoals and result.reason


def test_time_limit_is_hard(compiled):
    result = plan_symbolic(compiled, SymbolicOptions(time_limit=0.01))
    assert result.status in ("timeout", "solved")  # the tiny problem may beat even this
    assert result.seconds < 0.01 + 5 + 2


@pytest.mark.parametrize("options", [{"planner": "lama"}, {"time_limit": 0}, {"time_limit": -3}])
def test_bad_options_are_named(options):
    with pytest.raises(InvalidInputError, match=str(next(iter(options.values())))):
        SymbolicOptions(**options)


def test_empty_goal_list_is_refused(compiled):
    with pytest.raises(InvalidInputError, match="goals"):
        plan_symbolic(compiled, goals=[])


def test_pyperplan_refuses_in_words_what_it_cannot_take(compiled):
    result = plan_symbolic(compiled, SymbolicOptions(planner="pyperplan", time_limit=30))
    assert result.status == "error" and not result.subgoals
    assert result.reason.startswith("pyperplan takes no ") and "conditional effects" in result.reason

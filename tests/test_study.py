"""Comparison studies: meals composed in one kitchen, one judge for every plan, rows saved
as they come and resumed, the summary's growth exponent, the figures, the command line."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.core import Subgoal
from domains.pddl.compose import join
from hybridplan.cli import main
from hybridplan.meals import Meal, draw_meal
from hybridplan.study import StudyPlan, run_study
from hybridplan.study.approaches import COMPILED_FEATURES, LPG, TIME_LIMIT, judge, run_task, unavailable
from hybridplan.study.cases import CaseSpec, open_case
from hybridplan.study.runner import StudyOptions, Task, _timed_out_before
from hybridplan.study.schema import ROW_FIELDS, SCHEMA
from hybridplan.study.summary import growth, summarise, to_markdown
from verify.planner import search_statistics
from verify.sense import check_sense
from verify.symbolic import validate

SMALL = ("omelette", "strawberry smoothie")  # two short recipes


def test_a_meal_of_the_same_recipe_twice_plans_and_a_broken_one_fails():
    meal = Meal(("omelette", "omelette"))
    compiled = meal.compile()
    assert validate(compiled, meal.gold).valid
    assert check_sense(compiled.world, meal.gold, meal.allowed(), meal.gold).ok
    dish_two = next(i for i, s in enumerate(meal.gold) if s.object.endswith("#d2"))
    assert meal.gold[dish_two].object == meal.gold[0].object.replace("#d1", "#d2")
    broken = meal.gold[:dish_two] + meal.gold[dish_two + 1:]  # dish two's first step left out
    assert not validate(compiled, broken).valid


def test_meals_reach_their_size_and_their_gold_plans_validate():
    for steps, seed in ((40, 0), (40, 1)):
        meal = draw_meal(steps, seed)
        assert meal == draw_meal(steps, seed)  # the same size and seed, the same meal
        assert len(meal.dishes) >= 2 and steps <= len(meal.gold) <= steps * 1.3
        assert validate(meal.compile(), meal.gold).valid


def test_join_resets_a_shared_appliance_the_next_dish_starts_otherwise():
    meal = Meal(("scrambled eggs", "fried rice"))
    worlds = meal.worlds()
    starts_on = "stove" in worlds[1].powered
    leave = Subgoal(("switch",), "stove", "off" if starts_on else "on", "stove")
    plan = join(worlds, [(leave,), ()], DEFAULT_KITCHEN)
    assert plan == (leave, Subgoal(("switch",), "stove", "on" if starts_on else "off", "stove"))


@pytest.mark.parametrize("recipe", SMALL)
def test_lpgs_stated_reason_names_features_the_compiled_problems_have(recipe):
    """The reason LPG is not run must stay true: its problems use what LPG cannot take."""
    kind = open_case(_spec(recipe)).problem().problem.kind
    assert set(COMPILED_FEATURES) <= set(kind.features)
    assert unavailable(LPG)  # not installed, not loadable, or unable to take them


def test_search_statistics_read_fast_downwards_log():
    log = ("Done! [12.5s CPU, 20.25s wall-clock]\nTranslator operators: 23968\n"
           "[t=5.3s, 113688 KB] Expanded 16 state(s).\n[t=5.3s, 113688 KB] Generated 196190 state(s).\n"
           "[t=5.3s, 113688 KB] Search time: 3.5s\nDone! [1.0s CPU, 2.0s wall-clock]\n")
    assert search_statistics(log) == {"translator_seconds": 20.25, "operators": 23968, "expanded": 16,
                                      "generated": 196190, "search_seconds": 3.5}
    assert search_statistics("") == {}


def test_the_judge_accepts_the_gold_plan_and_rejects_it_broken():
    case = open_case(_spec("omelette"))
    good = judge(case, case.gold)
    assert good.valid and not good.sense_findings and good.progress_line_success == 1.0
    bad = judge(case, case.gold[1:])
    assert not bad.valid and bad.reason
    repeated = judge(case, case.gold[:1] + case.gold)  # the first step taken twice
    assert repeated.sense_findings or not repeated.valid


def _own(recipe: str) -> tuple[str, ...]:
    from domains.cooking.recipes import get_recipe

    return get_recipe(recipe).ingredients


def _spec(recipe: str) -> CaseSpec:
    return CaseSpec("recipes", recipe, 0, recipe, _own(recipe))


def test_every_row_carries_the_validators_verdict_and_the_hybrid_never_contradicts_it():
    specs = [_spec(r) for r in SMALL] + [CaseSpec("horizon", "meal of 20", 0, dishes=draw_meal(20, 0).dishes,
                                                  size=20)]
    for spec in specs:
        case = open_case(spec)
        proposed = case.propose().plan
        row = run_task("proposer", spec, 30.0)
        assert row["valid"] == validate(case.problem(proposed), proposed).valid
        hybrid = run_task("hybrid", spec, 30.0)
        assert set(ROW_FIELDS) == set(hybrid)
        if hybrid["status"] in ("verified", "repaired"):
            assert hybrid["valid"] and not hybrid["sense_findings"], hybrid


def test_an_interrupted_study_resumes_without_redoing_finished_cases(tmp_path):
    plan = StudyPlan(("recipes",), ("hybrid", "proposer"), 1, SMALL)
    options = StudyOptions(time_limit=30.0, workers=1)
    seen: list[dict] = []

    def interrupt(row: dict) -> None:
        seen.append(row)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(plan, tmp_path, options, on_row=interrupt)
    saved = json.loads((tmp_path / "study.json").read_text())
    assert saved["schema"] == SCHEMA and saved["rows"] == seen
    again: list[dict] = []
    rows = run_study(plan, tmp_path, options, on_row=again.append)
    assert len(rows) == 4 and len(again) == 3
    assert seen[0] in rows and seen[0] not in again
    assert (tmp_path / "study.md").is_file() and (tmp_path / "per_recipe.png").is_file()
    with pytest.raises(Exception, match="time-limit"):
        run_study(plan, tmp_path, replace(options, time_limit=5.0))


def _row(approach: str, size: int, gold: int, seconds: float | None, reason: str | None = None) -> dict:
    return {"approach": approach, "workload": "horizon", "case": f"meal of {size}", "seed": 0,
            "steps": gold if reason is None else 0, "gold_steps": gold, "valid": reason is None,
            "reason": reason, "progress_line_success": 1.0 if reason is None else 0.0,
            "sense_findings": [], "seconds": seconds, "status": "solved", "size": size, "dishes": 1,
            "statistics": {}}


def test_growth_exponent_fits_the_finished_rows_and_timeouts_stop_larger_sizes(tmp_path):
    rows = [_row("fd-ff", s, s, 0.01 * s ** 2) for s in (20, 40, 80)]
    rows.append(_row("fd-ff", 160, 160, 60.0, TIME_LIMIT))
    exponent, largest = growth(rows, "fd-ff")
    assert exponent == pytest.approx(2.0) and largest == 80
    assert growth(rows[:1], "fd-ff") is None
    spec = CaseSpec("horizon", "meal of 320", 0, dishes=("omelette",), size=320)
    assert _timed_out_before(rows, Task("fd-ff", spec))
    assert not _timed_out_before(rows[:3], Task("fd-ff", spec))
    text = to_markdown(rows, 60.0, {"lpg": "up-lpg is not installed"})
    assert "2.00 (sizes up to 80)" in text and "lpg" in text
    assert summarise(rows)["horizon"]["fd-ff"][160]["time_limit"] == 1

    from hybridplan.study.plots import plot_all

    names = plot_all(rows, tmp_path, 60.0)
    assert {"time_vs_horizon.png", "time_vs_horizon.svg", "success_vs_horizon.png"} <= set(names)
    assert all((tmp_path / n).stat().st_size > 1000 for n in names)


@pytest.mark.parametrize("argv", [["--workload", "nope"], ["--recipe", "beef tacos"],
                                  ["--approaches", "hybrid,magic"], ["--approaches", "lpg"],
                                  ["--sizes", "20,x"], ["--seeds", "0"]])
def test_bad_names_exit_2_and_write_nothing(tmp_path, argv, capsys):
    assert main(["study", *argv, "--out", str(tmp_path / "out")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_ray_gives_the_process_pools_rows(tmp_path):
    pytest.importorskip("ray", reason="Ray is not installed (pip install ray==2.60.0)")
    plan = StudyPlan(("recipes", "horizon"), ("hybrid", "proposer", "pyperplan"), 1, SMALL[:1], (20,))
    rows = {}
    for backend in ("process", "ray"):
        found = run_study(plan, tmp_path / backend, StudyOptions(20.0, workers=2, backend=backend))
        rows[backend] = [{k: v for k, v in r.items() if k not in ("seconds", "statistics")} for r in found]
    assert rows["ray"] == rows["process"] and len(rows["ray"]) == 6

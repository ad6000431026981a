"""The workers that run a suite's cases and a study's tasks: a process pool and Ray give
the results of one process, in the suite's order, errors included."""

from __future__ import annotations

import pytest

from domains.errors import InvalidInputError
from hybridplan.cli import main
from hybridplan.pipeline import plan_and_verify
from hybridplan.suite import Case, run_suite
from hybridplan.workers import WorkerOptions, Workers


def square_or_refuse(n: int) -> int:
    if n < 0:
        raise InvalidInputError(f"negative: {n}")
    return n * n


def refuse_every_case(recipe: str, ingredients: list[str], kitchen: object) -> None:
    """A stand-in planner: every case fails with an error naming it, as a bad request does."""
    raise InvalidInputError(f"no plan for {recipe} with {len(ingredients)} ingredients")


@pytest.mark.parametrize("workers", [1, 2])
def test_every_call_is_run_once(workers):
    with Workers(WorkerOptions("process", workers)) as run:
        assert sorted(run(square_or_refuse, [(n,) for n in range(7)])) == [n * n for n in range(7)]


def test_an_error_in_a_worker_reaches_the_caller():
    with Workers(WorkerOptions("process", 2)) as run, pytest.raises(InvalidInputError, match="negative: -3"):
        list(run(square_or_refuse, [(1,), (-3,)]))


def test_a_pool_keeps_the_suites_order_and_its_errors():
    cases = [Case(f"case {i}", f"recipe {i}", ("a",) * i) for i in range(5)]
    summary = run_suite(cases, refuse_every_case, workers=WorkerOptions("process", 2))
    assert [r.case.name for r in summary.results] == [c.name for c in cases]
    assert [r.error for r in summary.results] == \
        [f"no plan for recipe {i} with {i} ingredients" for i in range(5)]


@pytest.mark.parametrize("options", [{"backend": "threads"}, {"workers": 0}])
def test_bad_options_are_refused_by_name(options):
    with pytest.raises(InvalidInputError, match="backend 'threads'|workers must be at least 1"):
        WorkerOptions(**options)


def test_report_refuses_a_bad_worker_count_in_one_line(capsys):
    assert main(["report", "--workers", "0", "--quiet"]) == 2
    assert capsys.readouterr().err.strip() == "hybridplan report: error: workers must be at least 1, not 0"


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["process", "ray"])
def test_real_reports_cross_the_workers_unchanged(backend):
    if backend == "ray":
        pytest.importorskip("ray", reason="Ray is not installed (pip install ray==2.60.0)")
    cases = [Case("sandwich", "club sandwich", ("bread", "turkey", "lettuce", "tomato", "mayonnaise")),
             Case("cocoa", "hot chocolate", ("milk", "cocoa powder", "sugar")),
             Case("nothing", "club sandwich", ())]
    here = run_suite(cases, plan_and_verify)
    there = run_suite(cases, plan_and_verify, workers=WorkerOptions(backend, 2))
    assert there.to_dict() == here.to_dict()
    assert [r.report and r.report.status for r in there.results] == \
        [r.report and r.report.status for r in here.results]

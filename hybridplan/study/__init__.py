"""Comparison studies: the hybrid (learned proposer + validator + repair) against pure
symbolic planning on the same compiled problems, workload by workload, at scale.

`run_study` plans every case of the workloads asked for with every approach asked for
(`approaches`), on a local process pool or on Ray (`runner`), judges every plan the same
way, and writes DIR/study.json (rows as they arrive; `schema`), DIR/study.md (`summary`)
and the figures (`plots`). `hybridplan study` is its command line.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from hybridplan.study.approaches import APPROACHES, available_approaches, check_approaches, unavailable
from hybridplan.study.runner import StudyOptions, run_grid, tasks_of
from hybridplan.study.workloads import FOON_DIR, SIZES, check_workloads, waves
from hybridplan.suite import write_atomic

DEFAULT_WORKLOADS = ("recipes", "horizon")


@dataclass(frozen=True)
class StudyPlan:
    """What to study: workloads, approaches (default: every one available here), seeds
    (horizon meals per size; variants per recipe), and a filter on recipes."""

    workloads: tuple[str, ...] = DEFAULT_WORKLOADS
    approaches: tuple[str, ...] = ()
    seeds: int = 3
    recipes: tuple[str, ...] = ()
    sizes: tuple[int, ...] = SIZES
    foon_dir: Path = FOON_DIR


DEFAULT_OPTIONS = StudyOptions()


def run_study(plan: StudyPlan, out: Path, options: StudyOptions = DEFAULT_OPTIONS,
              progress: Callable[[int, int], Callable[[], None]] | None = None,
              on_row: Callable[[dict], None] = lambda row: None) -> list[dict]:
    """Run (or resume) the study into the folder `out`; its rows."""
    check_workloads(plan.workloads)
    approaches = plan.approaches or available_approaches()
    check_approaches(approaches)
    if plan.seeds < 1:
        from domains.errors import InvalidInputError

        raise InvalidInputError(f"seeds must be at least 1, not {plan.seeds}")
    grid = [w for workload in dict.fromkeys(plan.workloads)
            for w in waves(workload, plan.seeds, plan.recipes or None, plan.sizes, plan.foon_dir)]
    missing = {a: why for a in APPROACHES if (why := unavailable(a)) and a not in approaches}
    rows = run_grid(tasks_of(approaches, grid), out / "study.json", options, missing, on_row, progress)
    write_report(rows, out, options.time_limit, missing)
    return rows


def write_report(rows: Sequence[dict], out: Path, time_limit: float, missing: dict[str, str]) -> None:
    """study.md and the figures, from the rows."""
    from hybridplan.study.plots import plot_all
    from hybridplan.study.summary import to_markdown

    figures = plot_all(rows, out, time_limit) if rows else []
    write_atomic(out / "study.md", to_markdown(rows, time_limit, missing,
                                               [f for f in figures if f.endswith(".png")]))

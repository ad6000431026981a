"""Running a study's grid: tasks (approach x case) on a backend, rows saved as they come.

A study is a grid of independent tasks, run by `hybridplan.workers` on a local process
pool or on Ray.

Every row is written to DIR/study.json as it arrives (atomically: the file is always a
whole study), so an interrupted study resumes from it: a task whose row is there is not
run again. The grid runs wave by wave (`workloads`); before a wave, an approach that ran
out of time on every case of an earlier wave of its workload is not run on this one: its
rows say "time limit", with status "not run" and no seconds.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from domains.errors import InvalidInputError
from hybridplan.study.approaches import TIME_LIMIT, Judgement, row, run_task
from hybridplan.study.cases import CaseSpec, Outcome
from hybridplan.study.schema import SCHEMA, row_key
from hybridplan.suite import write_atomic
from hybridplan.workers import WorkerOptions, Workers

NOT_RUN = "not run"


@dataclass(frozen=True)
class Task:
    approach: str
    spec: CaseSpec

    @property
    def key(self) -> tuple:
        return (self.approach, self.spec.workload, self.spec.case, self.spec.seed)


@dataclass(frozen=True)
class StudyOptions:
    time_limit: float = 60.0
    workers: int = 2
    backend: str = "process"
    address: str | None = None  # a Ray cluster's; None starts a local one

    def __post_init__(self) -> None:
        if not self.time_limit > 0:
            raise InvalidInputError(f"time limit {self.time_limit!r} must be a positive number of seconds")
        self.worker_options()  # checks the backend and the workers

    def worker_options(self) -> WorkerOptions:
        return WorkerOptions(self.backend, self.workers, self.address)


def load_rows(path: Path, time_limit: float) -> list[dict]:
    """The rows of an earlier run of the same study at `path`, none when there is no file;
    InvalidInputError for a file of another schema or time limit."""
    if not path.is_file():
        return []
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise InvalidInputError(f"{path}: not a study's JSON ({error})") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        raise InvalidInputError(f"{path}: not a {SCHEMA} file; give another --out to start afresh")
    if data.get("time_limit") != time_limit:
        raise InvalidInputError(f"{path} was made with --time-limit {data.get('time_limit')}, not "
                                f"{time_limit:g}: give the same limit to resume, or another --out")
    return list(data["rows"])


def save(path: Path, rows: Sequence[dict], options: StudyOptions, unavailable: dict[str, str]) -> None:
    document = {"schema": SCHEMA, "time_limit": options.time_limit, "unavailable": unavailable,
                "rows": sorted(rows, key=row_key)}
    write_atomic(path, json.dumps(document, indent=1) + "\n")


def run_grid(waves: Sequence[Sequence[Task]], path: Path, options: StudyOptions,
             unavailable: dict[str, str] | None = None,
             on_row: Callable[[dict], None] = lambda row: None,
             progress: Callable[[int, int], Callable[[], None]] | None = None) -> list[dict]:
    """Run every task not done yet, wave by wave, saving each row to `path` as it comes;
    `on_row` sees each new row once saved; `progress(total, done)` makes a callback
    ticked per row. Returns the grid's rows, old and new (the file keeps any others)."""
    unavailable = unavailable or {}
    rows = load_rows(path, options.time_limit)  # all kept, those of other grids too
    wanted = {task.key for wave in waves for task in wave}
    done = {row_key(r) for r in rows}
    tick = progress(len(wanted), len(wanted & done)) if progress else (lambda: None)
    with Workers(options.worker_options()) as run:
        for wave in waves:
            todo = []
            for task in wave:
                if task.key in done:
                    continue
                if _timed_out_before(rows, task):
                    rows.append(_not_run(task))
                    done.add(task.key)
                    save(path, rows, options, unavailable)
                    tick()
                else:
                    todo.append(task)
            for new in run(run_task, [(t.approach, t.spec, options.time_limit) for t in todo]):
                rows.append(new)
                done.add(row_key(new))
                save(path, rows, options, unavailable)
                tick()
                on_row(new)
    save(path, rows, options, unavailable)
    return sorted((r for r in rows if row_key(r) in wanted), key=row_key)


def _timed_out_before(rows: Sequence[dict], task: Task) -> bool:
    """Whether `task`'s approach ran out of time on every case of some smaller size of its
    workload (sizes are the horizon's; other workloads have one wave)."""
    sizes: dict[int, list[bool]] = {}
    for r in rows:
        if r["approach"] == task.approach and r["workload"] == task.spec.workload \
                and r["size"] < task.spec.size:
            sizes.setdefault(r["size"], []).append(r["reason"] == TIME_LIMIT)
    return any(all(out) for out in sizes.values())


def _not_run(task: Task) -> dict:
    from hybridplan.study.cases import open_case

    gold = len(open_case(task.spec).gold)
    return row(task.approach, task.spec, Outcome((), NOT_RUN, TIME_LIMIT),
               Judgement(False, TIME_LIMIT, (), 0.0), gold, None, {})


def tasks_of(approaches: Iterable[str], waves: Sequence[Sequence[CaseSpec]]) -> list[list[Task]]:
    """Each wave's cases under every approach, the cheap approaches first."""
    approaches = list(approaches)
    return [[Task(a, spec) for a in approaches for spec in wave] for wave in waves]

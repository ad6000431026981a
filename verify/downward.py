"""Fast Downward's search component on a task ground here (`verify.ground`): the task as a
SAS+ file, the bundled `downward` binary run on it, and the plan it writes.

Every fact is a binary variable (value 1: true), with no mutex groups: the translator found
none on these problems either (its invariant synthesis took 0.05 s and grouped nothing), so
the search sees the task the translator would have given it, less the translator's seconds.
The file follows the translator's own rules (`translate/sas_tasks.py`, SASOperator.validate):
a variable an operator changes has its precondition in each of its effects, not among the
prevail conditions, and an effect's condition names no variable of the precondition.
"""

from __future__ import annotations

import importlib.resources
import subprocess
from pathlib import Path

from verify.ground import GroundTask, Operator

PLAN_FILE = "sas_plan"
# Exit codes of the search binary (Fast Downward's documentation, "Exit codes").
SUCCESS, UNSOLVABLE, UNSOLVED_INCOMPLETE, OUT_OF_MEMORY, OUT_OF_TIME = 0, 11, 12, 22, 23


def search_binary() -> Path:
    """The `downward` binary the up-fast-downward package bundles."""
    return Path(str(importlib.resources.files("up_fast_downward").joinpath("downward/builds/release/bin/downward")))


def sas_text(task: GroundTask) -> str:
    """`task` in Fast Downward's SAS+ format (version 3), unit costs; operator i is "a<i>"."""
    variables = sorted({abs(literal) - 1 for literal in task.goal}
                       | {fact for op in task.operators for _, fact, _ in op.effects}
                       | {abs(literal) - 1 for op in task.operators for literal in _read(op)})
    number = {fact: i for i, fact in enumerate(variables)}
    lines = ["begin_version", "3", "end_version", "begin_metric", "0", "end_metric", str(len(variables))]
    for fact in variables:
        name = task.facts[fact]
        lines += ["begin_variable", f"var{number[fact]}", "-1", "2",
                  f"NegatedAtom {name}", f"Atom {name}", "end_variable"]
    lines += ["0", "begin_state", *("1" if fact in task.initial else "0" for fact in variables), "end_state"]
    lines += ["begin_goal", str(len(task.goal)), *(_pair(number, literal) for literal in sorted(task.goal, key=abs)),
              "end_goal", str(len(task.operators))]
    for index, op in enumerate(task.operators):
        lines += _operator_lines(f"a{index}", op, number)
    lines.append("0")  # no axioms
    return "\n".join(lines) + "\n"


def run_search(task: GroundTask, config: str, folder: Path, time_limit: float
               ) -> tuple[int | None, list[Operator], str]:
    """Search `task` with the search `config` in `folder`, for at most `time_limit` seconds
    (the binary is killed then): its exit code (None on the time limit), the plan's
    operators where it found one, and its log."""
    (folder / "output.sas").write_text(sas_text(task))
    command = [str(search_binary()), "--search", config, "--internal-plan-file", str(folder / PLAN_FILE)]
    with open(folder / "output.sas") as task_file:
        try:
            done = subprocess.run(command, stdin=task_file, capture_output=True, text=True, cwd=folder,
                                  timeout=time_limit)
        except subprocess.TimeoutExpired as expired:
            return None, [], _text(expired.stdout)
    plan_file = folder / PLAN_FILE
    plan = read_plan(task, plan_file.read_text()) if done.returncode == SUCCESS and plan_file.is_file() else []
    return done.returncode, plan, done.stdout + done.stderr


def read_plan(task: GroundTask, text: str) -> list[Operator]:
    """The operators of a plan file's lines "(a<i>)"; its comment lines start with ";"."""
    steps = [line.strip() for line in text.splitlines() if line.strip() and not line.startswith(";")]
    return [task.operators[int(step.strip("()").split()[0][1:])] for step in steps]


def _read(op: Operator) -> list[int]:
    return [*op.precondition, *(literal for condition, _, _ in op.effects for literal in condition)]


def _pair(number: dict[int, int], literal: int) -> str:
    return f"{number[abs(literal) - 1]} {1 if literal > 0 else 0}"


def _operator_lines(name: str, op: Operator, number: dict[int, int]) -> list[str]:
    changed = {fact for _, fact, _ in op.effects}
    pre = {abs(literal) - 1: 1 if literal > 0 else 0 for literal in op.precondition}
    prevail = [_pair(number, literal) for literal in sorted(op.precondition, key=lambda c: number[abs(c) - 1])
               if abs(literal) - 1 not in changed]
    effects = sorted({(number[fact], pre.get(fact, -1), int(value),
                       tuple(sorted((number[abs(c) - 1], 1 if c > 0 else 0) for c in condition)))
                      for condition, fact, value in op.effects})
    lines = ["begin_operator", name, str(len(prevail)), *prevail, str(len(effects))]
    for var, before, after, condition in effects:
        lines.append(" ".join([str(len(condition)), *(f"{v} {x}" for v, x in condition), str(var),
                               str(before), str(after)]))
    return lines + ["1", "end_operator"]


def _text(output: str | bytes | None) -> str:
    return output.decode(errors="replace") if isinstance(output, bytes) else output or ""

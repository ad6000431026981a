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
    package = importlib.resources.files("up_fast_downward")
    return Path(str(package.joinpath("downward/builds/release/bin/downward")))


def sas_text(task: GroundTask) -> str:
    """`task` in Fast Downward's SAS+ format (version 3), unit costs; operator i is "a<i>"."""
    used = set(task.goal)
    for op in task.operators:
        used.update(op.precondition, op.sets)
        for condition, literal in op.conditional:
            used.update(condition)
            used.add(literal)
    variables = sorted({abs(literal) - 1 for literal in used})
    number = {fact: i for i, fact in enumerate(variables)}
    lines = ["begin_version", "3", "end_version", "begin_metric", "0", "end_metric", str(len(variables))]
    for fact in variables:
        name = task.facts[fact]
        lines += ["begin_variable", f"var{number[fact]}", "-1", "2",
                  f"NegatedAtom {name}", f"Atom {name}", "end_variable"]
    lines += ["0", "begin_state", *("1" if fact in task.initial else "0" for fact in variables), "end_state"]
    goal = sorted(task.goal, key=abs)
    lines += ["begin_goal", str(len(goal)), *(_pair(number, literal) for literal in goal), "end_goal"]
    lines.append(str(len(task.operators)))
    # The text of a fact's value, and of an unconditional effect on a fact without a precondition.
    pairs = {literal: _pair(number, literal) for literal in used | {-literal for literal in used}}
    plain = {literal: f"0 {pair[:-2]} -1 {pair[-1]}" for literal, pair in pairs.items()}
    for index, op in enumerate(task.operators):
        lines += _operator_lines(f"a{index}", op, pairs, plain)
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
    found = done.returncode == SUCCESS and plan_file.is_file()
    plan = read_plan(task, plan_file.read_text()) if found else []
    return done.returncode, plan, done.stdout + done.stderr


def read_plan(task: GroundTask, text: str) -> list[Operator]:
    """The operators of a plan file's lines "(a<i>)"; its comment lines start with ";"."""
    steps = [line.strip() for line in text.splitlines() if line.strip() and not line.startswith(";")]
    return [task.operators[int(step.strip("()").split()[0][1:])] for step in steps]


def _pair(number: dict[int, int], literal: int) -> str:
    return f"{number[abs(literal) - 1]} {1 if literal > 0 else 0}"


def _operator_lines(name: str, op: Operator, pairs: dict[int, str], plain: dict[int, str]) -> list[str]:
    """An operator's lines: its prevail conditions, then each effect as "conditions var pre
    post", the variable's precondition (or -1) repeated in every effect on it."""
    changed = {abs(literal) for literal in op.sets} | {abs(literal) for _, literal in op.conditional}
    prevail = [pairs[c] for c in op.precondition if abs(c) not in changed]
    pre = {abs(c): c for c in op.precondition if abs(c) in changed}
    effects = []
    for literal in op.sets:
        before = pre.get(abs(literal))
        effects.append(plain[literal] if before is None else f"0 {pairs[literal][:-2]} {pairs[before][-1]} "
                       f"{pairs[literal][-1]}")
    for condition, literal in op.conditional:
        before = pre.get(abs(literal))
        var, value = pairs[literal].split()
        effects.append(" ".join([str(len(condition)), *(pairs[c] for c in condition), var,
                                 "-1" if before is None else pairs[before][-1], value]))
    return ["begin_operator", name, str(len(prevail)), *prevail, str(len(effects)), *effects,
            "1", "end_operator"]


def _text(output: str | bytes | None) -> str:
    return output.decode(errors="replace") if isinstance(output, bytes) else output or ""

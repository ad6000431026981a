"""The pure-symbolic baseline: a classical planner on the same compiled problem.

Fast Downward (or pyperplan) solves the recipe's problem, or a variant of it: another
initial state (a mid-plan state, for repair) and other goals (a failing step's
preconditions). Its plan comes back as subgoals, so it validates, compares and repairs
like a proposal. The planner runs in a child process, so the time
limit is hard: on expiry the child and every process under it, planner binaries included,
are killed.

Fast Downward gets the problem ground here (`verify.ground`) and written as its SAS+ input
(`verify.downward`), so only its search runs: its translator cost some 3 s of CPU on the
club sandwich, and unified-planning's PDDL writing half a second, for a search of 0.1 s
(docs/performance.md). A problem outside the fragment grounded here goes to Fast Downward
whole, through unified-planning, translator and all.
"""

from __future__ import annotations

import itertools
import multiprocessing
import multiprocessing.connection
import multiprocessing.process
import os
import re
import signal
import tempfile
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.model import FNode, Problem, State
from unified_planning.plans import ActionInstance
from unified_planning.shortcuts import OneshotPlanner, get_environment

from domains.core import Subgoal
from domains.errors import InvalidInputError
from domains.pddl.compile import CompiledProblem
from domains.pddl.environment import quiet_environment
from verify.downward import OUT_OF_MEMORY, OUT_OF_TIME, SUCCESS, UNSOLVED_INCOMPLETE, run_search
from verify.downward import UNSOLVABLE as PROVEN_UNSOLVABLE
from verify.ground import NotGroundable, OutOfTime, ground
from verify.reduce import objects_in, reduce_problem

PLANNERS = ("fast-downward", "pyperplan")
# Fast Downward's search: greedy best-first on h^FF with preferred operators, eager. On these
# problems a state has thousands of applicable moves (any thing to any place), and the lazy
# search of LAMA's first iteration generates all of them for every state it reaches: on the
# club sandwich it searched 20 s where this searches 0.7 s, for a valid plan either way
# (docs/performance.md). "lama-first" stays one option away: the search of Fast Downward's
# alias of that name (driver/aliases.py of the bundled version), written without spaces.
SEARCHES = {
    "ff-greedy": "eager_greedy([ff()],preferred=[ff()])",
    "lama-first": "let(hlm,eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),"
                  "pref=false),cost_type=one),let(hff,eval_modify_costs(ff(),cost_type=one),"
                  "lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))",
}
SOLVED, UNSOLVABLE, TIMEOUT, ERROR = "solved", "unsolvable", "timeout", "error"
_STATUS = {Status.SOLVED_SATISFICING: SOLVED, Status.SOLVED_OPTIMALLY: SOLVED,
           Status.UNSOLVABLE_PROVEN: UNSOLVABLE, Status.UNSOLVABLE_INCOMPLETELY: UNSOLVABLE,
           Status.TIMEOUT: TIMEOUT}
MAX_REASON = 200  # characters of a planner's error kept in the reason
_GRACE = 5.0  # seconds the child has, past the limit, to report its planner's own timeout

# A plan as it crosses the process boundary: (action name, object names) per step.
RawPlan = list[tuple[str, tuple[str, ...]]]
# What the child reports: status, plan, why there is none, the search statistics.
Outcome = tuple[str, RawPlan, str | None, dict[str, float]]

# Fast Downward's own figures in its log: the translator's wall time (its first "Done!"
# line, which closes the translation), its ground operators, and the search's. Where the
# problem is ground here, translator_seconds and operators are the grounding's.
_STATISTICS = {
    "translator_seconds": re.compile(r"^Done! \[[\d.]+s CPU, ([\d.]+)s wall-clock\]", re.MULTILINE),
    "operators": re.compile(r"^Translator operators: (\d+)", re.MULTILINE),
    "expanded": re.compile(r"\] Expanded (\d+) state\(s\)\."),
    "generated": re.compile(r"\] Generated (\d+) state\(s\)\."),
    "search_seconds": re.compile(r"\] Search time: ([\d.]+)s"),
}


@dataclass(frozen=True)
class SymbolicOptions:
    planner: str = "fast-downward"
    time_limit: float = 60.0  # seconds, wall clock, for the whole call
    compounds: bool = False   # offer the planner the compound skills too (a larger grounding)
    search: str = "ff-greedy"  # Fast Downward's search configuration, a key of SEARCHES
    reduce: bool = True       # plan on the reduced problem first (verify/reduce.py)

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise InvalidInputError(f"planner {self.planner!r} is not one of {', '.join(PLANNERS)}")
        if self.search not in SEARCHES:
            raise InvalidInputError(f"search {self.search!r} is not one of {', '.join(SEARCHES)}")
        if not self.time_limit > 0:
            raise InvalidInputError(f"time limit {self.time_limit!r} must be a positive number of seconds")


@dataclass(frozen=True)
class SymbolicResult:
    status: str                      # solved | unsolvable | timeout | error
    subgoals: tuple[Subgoal, ...]    # the plan, when solved
    seconds: float
    reason: str | None = None        # why there is no plan
    # The planner's search statistics where its log gives them (Fast Downward's: expanded,
    # generated, operators, translator_seconds, search_seconds; the last from the search's
    # own clock, the translator's from grounding here or from Fast Downward's translator);
    # none on a timeout.
    statistics: Mapping[str, float] = field(default_factory=dict)

    @property
    def solved(self) -> bool:
        return self.status == SOLVED


def plan_symbolic(compiled: CompiledProblem, options: SymbolicOptions = SymbolicOptions(),
                  initial_state: Mapping[FNode, object] | State | None = None,
                  goals: Iterable[FNode] | None = None) -> SymbolicResult:
    """Plan from `initial_state` (fluent -> value, overriding the recipe's initial values;
    a simulator state works too) to `goals` (boolean expressions over the problem's
    fluents, replacing the recipe's goal), within `options.time_limit` seconds."""
    start = time.monotonic()
    problem = planning_problem(compiled, initial_state, goals, options.compounds)
    status, raw, reason, statistics = _reduced_first(compiled, problem, options, start)
    subgoals = tuple(_subgoal(compiled, name, args) for name, args in raw)
    return SymbolicResult(status, subgoals, time.monotonic() - start, reason, statistics)


def planning_problem(compiled: CompiledProblem, initial_state: Mapping[FNode, object] | State | None = None,
                     goals: Iterable[FNode] | None = None, compounds: bool = False) -> Problem:
    """The problem the planner gets: the compiled one with `initial_state` over its initial
    values and `goals` for its goal, and two reductions that lose no plan for the goal:
    utensils nothing lies in and no goal names are left out (tools act as facts of the
    kitchen; one matters as an object only as a place), and, unless `compounds`, so are
    the compound skills (each is its parts done in one step)."""
    source = compiled.problem
    values = dict(source.explicit_initial_values)
    if initial_state is not None:
        values.update(_values(source, initial_state))
    goals = list(source.goals if goals is None else goals)
    if not goals:
        raise InvalidInputError("goals is empty: give at least one condition to reach")
    used = set().union(*(objects_in(e) for e in goals),
                       *(objects_in(f) for f, value in values.items() if _is_true(value)))
    utensil = compiled.vocabulary.utensil
    problem = Problem(source.name)
    for fluent in source.fluents:
        problem.add_fluent(fluent, default_initial_value=source.fluents_defaults.get(fluent))
    problem.add_objects(o for o in source.all_objects if o.type != utensil or o in used)
    problem.add_actions(a for skills, a in compiled.actions.items() if compounds or len(skills) == 1)
    for fluent, value in values.items():
        if objects_in(fluent) <= set(problem.all_objects):
            problem.set_initial_value(fluent, value)
    for goal in goals:
        problem.add_goal(goal)
    return problem


def _reduced_first(compiled: CompiledProblem, problem: Problem, options: SymbolicOptions,
                   start: float) -> Outcome:
    """Plan on the reduced problem (`verify.reduce`), whose plans are plans of `problem`;
    where it has none, on the one that also moves things into sources; then on `problem`
    itself. Each try has what is left of the time limit, and each problem is built only
    when the try before it found none."""
    sources = (False, True) if options.reduce else ()
    tries = (reduce_problem(compiled, problem, sources=s) for s in sources)
    for reduced in itertools.chain(tries, [None]):
        left = options.time_limit - (time.monotonic() - start)
        if left < 1.0:
            return TIMEOUT, [], f"no plan within {options.time_limit:g} s", {}
        status, raw, reason, statistics = _run_in_child(problem if reduced is None else reduced.problem,
                                                        replace(options, time_limit=left))
        if status == TIMEOUT:  # named by the whole limit, not by what was left of it for this try
            return TIMEOUT, [], f"no plan within {options.time_limit:g} s", statistics
        if reduced is None or status != UNSOLVABLE:
            return status, raw if reduced is None else reduced.full_plan(raw), reason, statistics
    raise AssertionError("unreachable: the last try returns")


def _is_true(value: object) -> bool:
    return value is True or (isinstance(value, FNode) and value.is_true())


def _values(problem: Problem, state: Mapping[FNode, object] | State) -> dict[FNode, object]:
    """A dict as it is; a simulator state read at every fluent the problem starts with."""
    if isinstance(state, Mapping):
        return dict(state)
    if hasattr(state, "get_value"):
        return {fluent: state.get_value(fluent) for fluent in problem.initial_values}
    raise InvalidInputError(f"initial state {state!r} is neither a dict of fluent values nor a state")


def _run_in_child(problem: Problem, options: SymbolicOptions) -> Outcome:
    """Plan in a child process that is killed, with its planner, at the time limit. It
    runs in a folder of its own: Fast Downward's driver writes its translation to
    output.sas in the working folder, so two planners started from one folder (parallel
    tests, a study beside a check) read each other's half-written files and fail."""
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    with tempfile.TemporaryDirectory(prefix="hybridplan-planner-") as folder:
        child = context.Process(target=_child, args=(problem, options, sender, folder), daemon=True)
        child.start()
        sender.close()
        try:
            if receiver.poll(options.time_limit + _GRACE):
                return receiver.recv()
            return TIMEOUT, [], f"no plan within {options.time_limit:g} s", {}
        except EOFError:
            return ERROR, [], f"the {options.planner} process died (exit code {child.exitcode})", {}
        finally:
            _kill_tree(child)
            receiver.close()


def _child(problem: Problem, options: SymbolicOptions, sender: multiprocessing.connection.Connection,
           folder: str) -> None:
    os.chdir(folder)
    try:
        sender.send(_solve(problem, options, Path(folder)))
    except Exception as error:  # reported to the parent, which has no other way to see it
        # The first line only: unified-planning's messages quote whole action schemas.
        first = (str(error).splitlines() or [""])[0][:MAX_REASON]
        sender.send((ERROR, [], f"{type(error).__name__}: {first}", {}))


def _solve(problem: Problem, options: SymbolicOptions, folder: Path) -> Outcome:
    quiet_environment()
    if options.planner == "fast-downward":
        try:
            return _solve_ground(problem, options, folder)
        except NotGroundable:
            pass  # outside the fragment grounded here: Fast Downward's translator takes it
    lacks = engine_lacks(problem.kind.features, options.planner)
    if lacks:  # said in words: the engine's own refusal is a bare NotImplementedError
        return ERROR, [], f"{options.planner} takes no {', '.join(lacks)}", {}
    params = {}
    if options.planner == "fast-downward":
        params["fast_downward_search_time_limit"] = f"{max(1, int(options.time_limit))}s"
        params["fast_downward_search_config"] = SEARCHES[options.search]
    with OneshotPlanner(name=options.planner, params=params) as planner:
        result = planner.solve(problem, timeout=options.time_limit)
    status = _STATUS.get(result.status, ERROR)
    statistics = search_statistics("\n".join(m.message for m in result.log_messages or ()))
    if status == SOLVED:
        raw = [(a.action.name, tuple(p.object().name for p in a.actual_parameters))
               for a in result.plan.actions]
        return status, raw, None, statistics
    return status, [], f"{options.planner}: {result.status.name.lower()}", statistics


def _solve_ground(problem: Problem, options: SymbolicOptions, folder: Path) -> Outcome:
    """Ground `problem` here and run Fast Downward's search binary on it, both within the
    time limit (so the child answers by then, with no need of the grace); NotGroundable
    where the problem is outside the fragment."""
    start = time.monotonic()
    try:
        task = ground(problem, deadline=start + options.time_limit)
    except OutOfTime:
        return TIMEOUT, [], f"no plan within {options.time_limit:g} s", {}
    statistics = {"translator_seconds": time.monotonic() - start, "operators": float(len(task.operators))}
    if task.unsolvable:
        return UNSOLVABLE, [], "fast-downward: the goal is unreachable even with deletes ignored", statistics
    if not task.goal:  # every goal holds from the start, by facts that never change
        return SOLVED, [], None, statistics
    left = options.time_limit - (time.monotonic() - start)
    if left <= 0:
        return TIMEOUT, [], f"no plan within {options.time_limit:g} s", {}
    code, plan, log = run_search(task, SEARCHES[options.search], folder, left)
    statistics |= {k: v for k, v in search_statistics(log).items() if k not in statistics}
    if code == SUCCESS and plan:
        return SOLVED, [(op.action, op.args) for op in plan], None, statistics
    if code in (PROVEN_UNSOLVABLE, UNSOLVED_INCOMPLETE):
        return UNSOLVABLE, [], "fast-downward: unsolvable", statistics
    if code in (None, OUT_OF_TIME):
        return TIMEOUT, [], f"no plan within {options.time_limit:g} s", {}
    last = (log.strip().splitlines() or [""])[-1][:MAX_REASON]
    what = "out of memory" if code == OUT_OF_MEMORY else f"search exit code {code}"
    return ERROR, [], f"fast-downward: {what}: {last}", statistics


def engine_lacks(features: Iterable[str], engine: str) -> list[str]:
    """Of the problem features `features` (unified-planning's names, such as
    CONDITIONAL_EFFECTS), those the planning engine named `engine` cannot take, in words."""
    supported = get_environment().factory.engine(engine).supported_kind().features
    return [f.lower().replace("_", " ") for f in sorted(features) if f not in supported]


def search_statistics(log: str) -> dict[str, float]:
    """The figures of `_STATISTICS` that a planner's log states (Fast Downward's does)."""
    found = {}
    for name, pattern in _STATISTICS.items():
        match = pattern.search(log)
        if match:
            found[name] = float(match.group(1))
    return found


def _kill_tree(child: multiprocessing.process.BaseProcess) -> None:
    """End the child and every process under it: the planner drivers start sessions of
    their own, so killing the child alone would leave them running."""
    if child.is_alive() and child.pid is not None:  # a live child has a pid
        for pid in [*_descendants(child.pid), child.pid]:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    child.join()


def _descendants(pid: int) -> list[int]:
    """Every process below `pid`, read from /proc (none where there is no /proc)."""
    parents: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    found, frontier = [], [pid]
    while frontier:
        below = parents.get(frontier.pop(), [])
        found += below
        frontier += below
    return found


def _subgoal(compiled: CompiledProblem, action: str, args: tuple[str, ...]) -> Subgoal:
    schema = next(a for a in compiled.actions.values() if a.name == action)
    objects = {o.name: o for o in compiled.problem.all_objects}
    return compiled.subgoal_of(ActionInstance(schema, tuple(objects[name] for name in args)))

"""The approaches a study compares, and one task: an approach on a case, judged.

- `hybrid`: the proposer, the validator and repair (`plan_and_verify`);
- `proposer`: the proposer's greedy plan alone, unvalidated: what a learned planner with
  no verifier would hand the robot;
- `fd-lama`: Fast Downward's LAMA, first iteration (alias lama-first);
- `fd-ff`: Fast Downward, eager greedy best-first search on the FF heuristic with
  preferred operators (`verify.planner.SEARCHES["ff-greedy"]`);
- `pyperplan`: pyperplan's default (greedy best-first on h^FF), in Python;
- `lpg`: LPG through up-lpg, named so that its absence is a stated result: it takes none of
  the features the compiled recipes use (`LPG_LACKS`), and unified-planning's compilers
  that remove them did not finish on the club sandwich in 5 minutes (docs/study.md).

The planners get the case's compiled problem, and their time includes compiling it.
Every plan, of every approach, is judged the same way (`judge`): the validator's verdict
on the case's problem, the sense check's findings, and its progress-line success
against the gold plan. A planner that is out of time gives the reason "time limit".
"""

from __future__ import annotations

import importlib
import importlib.util
import time
from collections.abc import Sequence
from dataclasses import dataclass

from domains.core import Subgoal
from domains.errors import InvalidInputError
from hybridplan.study.cases import CaseSpec, Outcome, StudyCase, open_case
from verify.metrics import score
from verify.planner import TIMEOUT, SymbolicOptions, engine_lacks, plan_symbolic
from verify.sense import check_sense
from verify.symbolic import validate

HYBRID, PROPOSER, FD_LAMA, FD_FF, PYPERPLAN, LPG = (
    "hybrid", "proposer", "fd-lama", "fd-ff", "pyperplan", "lpg")
APPROACHES = (HYBRID, PROPOSER, FD_LAMA, FD_FF, PYPERPLAN, LPG)
PLANNERS = {FD_LAMA: SymbolicOptions(search="lama-first"), FD_FF: SymbolicOptions(search="ff-greedy"),
            PYPERPLAN: SymbolicOptions(planner="pyperplan")}
TIME_LIMIT = "time limit"


# What every compiled recipe's problem uses (tests/test_study.py holds this to a compiled
# recipe's problem kind), in unified-planning's names for problem features.
COMPILED_FEATURES = ("NEGATIVE_CONDITIONS", "DISJUNCTIVE_CONDITIONS", "CONDITIONAL_EFFECTS",
                     "FORALL_EFFECTS")


def unavailable(approach: str) -> str | None:
    """Why `approach` cannot run on this machine, or None when it can."""
    if approach == LPG:
        return _lpg_unavailable()
    return None


def _lpg_unavailable() -> str:
    """LPG (up-lpg, not a dependency) is unavailable: not installed, not loadable, or unable
    to take the features of the compiled problems."""
    if importlib.util.find_spec("up_lpg") is None:
        return "up-lpg is not installed"
    try:
        importlib.import_module("up_lpg")  # unified-planning's factory hides why it failed
        lacks = engine_lacks(COMPILED_FEATURES, "lpg")
    except Exception as error:  # an installed engine that fails to load says why
        return f"up-lpg does not load ({type(error).__name__}: {error})"[:200]
    return f"LPG takes no {', '.join(lacks)}, which every compiled recipe has" if lacks \
        else "the study has no LPG engine wired in"


def check_approaches(names: Sequence[str]) -> None:
    """InvalidInputError for an unknown approach or one that cannot run here."""
    for name in names:
        if name not in APPROACHES:
            raise InvalidInputError(f"unknown approach {name!r}: one of {', '.join(APPROACHES)}")
        why = unavailable(name)
        if why:
            raise InvalidInputError(f"approach {name!r} is unavailable: {why}")


def available_approaches() -> tuple[str, ...]:
    return tuple(a for a in APPROACHES if unavailable(a) is None)


@dataclass(frozen=True)
class Judgement:
    valid: bool
    reason: str | None
    sense_findings: tuple[str, ...]  # the kind of each finding, in step order
    progress_line_success: float


def judge(case: StudyCase, plan: Sequence[Subgoal]) -> Judgement:
    """The same checks for every plan: the validator on the case's problem (with the
    kitchen objects the plan names), the sense check, progress-line success."""
    compiled = case.problem(plan)
    verdict = validate(compiled, plan)
    findings = check_sense(compiled.world, plan, case.allowed, case.gold).findings
    success = score([(plan, case.gold)]).success_rate
    return Judgement(verdict.valid, verdict.reason, tuple(f.kind for f in findings), round(success, 4))


def run_task(approach: str, spec: CaseSpec, time_limit: float) -> dict:
    """One row of the study: `approach` on the case `spec`, within `time_limit` seconds."""
    case = open_case(spec)
    if approach in (HYBRID, PROPOSER):
        _warm()
    start = time.perf_counter()
    statistics: dict[str, float] = {}
    if approach == HYBRID:
        outcome = case.hybrid(time_limit)
    elif approach == PROPOSER:
        outcome = case.propose()
    elif approach in PLANNERS:
        options = PLANNERS[approach]
        compiled = case.problem()
        result = plan_symbolic(compiled, SymbolicOptions(options.planner, time_limit, search=options.search))
        reason = TIME_LIMIT if result.status == TIMEOUT else result.reason
        outcome, statistics = Outcome(result.subgoals, result.status, reason), dict(result.statistics)
    else:
        check_approaches([approach])
        raise InvalidInputError(f"approach {approach!r} cannot run")  # pragma: no cover
    seconds = time.perf_counter() - start
    verdict = judge(case, outcome.plan)
    return row(approach, spec, outcome, verdict, len(case.gold), seconds, statistics)


def _warm() -> None:
    """Load the proposer and the name resolver once per process, before any clock starts:
    a service keeps them warm, and their loading is no part of planning a case."""
    from hybridplan.pipeline import default_proposer, default_resolver

    default_resolver()
    default_proposer().candidates("omelette", ["egg"], beams=1)  # loads the text encoder too


def row(approach: str, spec: CaseSpec, outcome: Outcome, verdict: Judgement, gold_steps: int,
        seconds: float | None, statistics: dict[str, float]) -> dict:
    """A row of study.json (its fields: `hybridplan.study.schema`). `reason`: the
    approach's own where it gave no plan, else the validator's; none for a valid plan."""
    reason = None if verdict.valid else (outcome.reason if not outcome.plan else None) or verdict.reason
    return {"approach": approach, "workload": spec.workload, "case": spec.case, "seed": spec.seed,
            "steps": len(outcome.plan), "gold_steps": gold_steps, "valid": verdict.valid,
            "reason": reason, "progress_line_success": verdict.progress_line_success,
            "sense_findings": list(verdict.sense_findings),
            "seconds": None if seconds is None else round(seconds, 3),
            "status": outcome.status, "size": spec.size, "dishes": len(spec.dishes) or 1,
            "statistics": statistics}

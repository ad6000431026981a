"""`hybridplan foon check DIR`: how much of a FOON data set the planner can use.

For every subgraph in DIR/subgraphs/*.txt: does it parse, does it compile to a planning
problem, does its gold subgoal sequence validate, and does Fast Downward find a plan the
validator accepts. Where DIR/progress_lines/<name>.json holds gold progress lines, the
derived lines are compared with them. One bad file is a failure in the report, never a
crash of the whole check; slips the reader repaired are warnings (`--strict`: failures).
Every figure is also given for each part of the FOON split (`domains.foon.split`): the
recipes rules are developed on, and those kept untouched. Exits 0 when the check ran, 1
only when no file could be read.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from domains.cooking.catalogue import ingredient_names
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.errors import HybridPlanError, InvalidInputError
from domains.foon.format import read_subgraph
from domains.foon.model import Subgraph
from domains.foon.progress import Agreement, compare_progress_lines, progress_lines, read_gold_progress_lines
from domains.foon.split import split_names
from domains.motions import read_motion
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.recipe import Recipe
from hybridplan.commands.recipes import mark
from learned.foon_data import subgraph_files
from verify.symbolic import validate

DEFAULT_TIME_LIMIT = 10.0
PARSE, PROGRESS, COMPILE, GOLD, PLAN = "parse", "progress", "compile", "gold", "plan"


@dataclass(frozen=True)
class Failure:
    recipe: str
    stage: str
    reason: str


@dataclass
class RecipeCheck:
    """One subgraph's way through the stages; `planned` is None where planning was skipped
    or never reached."""

    name: str
    parsed: bool = False
    compiled: bool = False
    gold_valid: bool = False
    planned: bool | None = None
    agreement: Agreement | None = None
    failures: list[Failure] = field(default_factory=list)
    warnings: tuple[str, ...] = ()
    waits: tuple[str, ...] = ()
    unsupported: tuple[str, ...] = ()       # motions no skill covers
    nearest: tuple[tuple[str, str], ...] = ()  # (motion, lexicon verb it was read as)
    part: str = ""

    def fail(self, stage: str, reason: str) -> None:
        self.failures.append(Failure(self.name, stage, reason))


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan foon` to its parser."""
    p.description = __doc__
    actions = p.add_subparsers(dest="foon_command", required=True, metavar="ACTION",
                              title="actions")
    check = actions.add_parser("check", help="parse, compile, validate and plan every subgraph in DIR",
                               description=__doc__)
    check.add_argument("dir", type=Path, metavar="DIR", help="a folder holding subgraphs/*.txt")
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, metavar="S",
                       help=f"Fast Downward seconds per recipe (default {DEFAULT_TIME_LIMIT:g})")
    check.add_argument("--no-plan", action="store_true", help="skip planning")
    check.add_argument("--strict", action="store_true",
                       help="make every slip the reader would repair (a missing '//', a unit "
                            "without a motion) a failure")
    check.set_defaults(run=run_check)


def run_check(args: argparse.Namespace) -> int:
    if args.time_limit <= 0:
        raise InvalidInputError(f"--time-limit must be positive, not {args.time_limit}")
    paths = subgraph_files(args.dir)
    parts = split_names(path.name for path in paths)
    checks = [check_file(path, args.dir / "progress_lines",
                         None if args.no_plan else args.time_limit, args.strict)
              for path in tqdm(paths, desc="foon check", unit="recipe", file=sys.stderr)]
    for check, path in zip(checks, paths, strict=True):
        check.part = parts[path.name]
    summary = summarise(checks, planning=not args.no_plan)
    summary["parts"] = {part: _counts([c for c in checks if c.part == part], not args.no_plan)
                        for part in sorted(set(parts.values()))}
    print(json.dumps(summary, indent=2) if args.json else render(checks, summary))
    return 0 if summary["parsed"] else 1


def check_file(path: Path, progress_dir: Path, time_limit: float | None,
               strict: bool = False) -> RecipeCheck:
    """Every stage for one file; each stage's failure is recorded and ends the file's run."""
    check = RecipeCheck(path.stem)
    try:
        subgraph = read_subgraph(path, strict=strict)
    except HybridPlanError as error:
        check.fail(PARSE, str(error))
        return check
    check.parsed, check.warnings = True, subgraph.warnings
    readings = {u.motion: read_motion(u.motion) for u in subgraph.units}
    check.unsupported = tuple(u.motion for u in subgraph.units if readings[u.motion] is None)
    check.nearest = tuple(sorted({(m, r.nearest) for m, r in readings.items() if r and r.nearest}))
    gold_lines = progress_dir / f"{path.stem}.json"
    if gold_lines.is_file():
        check.agreement = _agreement(check, subgraph, gold_lines)
    recipe = Recipe(subgraph.name, subgraph)
    try:
        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
    except HybridPlanError as error:
        check.fail(COMPILE, str(error))
        return check
    check.compiled, check.waits = True, recipe.reading.waits
    verdict = validate(compiled, recipe.subgoals)
    check.gold_valid = verdict.valid
    if not verdict.valid:
        check.fail(GOLD, verdict.reason)
    if time_limit is not None:
        check.planned, reason = plan_check(compiled, time_limit)
        if reason:
            check.fail(PLAN, reason)
    return check


def _agreement(check: RecipeCheck, subgraph: Subgraph, path: Path) -> Agreement | None:
    try:
        gold = read_gold_progress_lines(path)
    except HybridPlanError as error:
        check.fail(PROGRESS, str(error))
        return None
    labels = frozenset(n.label for u in subgraph.units for n in (*u.inputs, *u.outputs))
    return compare_progress_lines(progress_lines(subgraph, frozenset(ingredient_names())), gold, labels)


def plan_check(compiled: CompiledProblem, time_limit: float) -> tuple[bool, str | None]:
    """Whether Fast Downward finds a plan the validator accepts, and why not if not. The
    planner's own word is not enough: its plan is validated like any other."""
    from verify.planner import SymbolicOptions, plan_symbolic

    result = plan_symbolic(compiled, SymbolicOptions(planner="fast-downward", time_limit=time_limit))
    if not result.solved:
        return False, f"{result.status}: {result.reason}" if result.reason else result.status
    verdict = validate(compiled, result.subgoals)
    return verdict.valid, None if verdict.valid else f"planner's plan rejected: {verdict.reason}"


def _counts(checks: list[RecipeCheck], planning: bool) -> dict:
    agreements = [c.agreement for c in checks if c.agreement is not None]
    total = sum(agreements[1:], agreements[0]) if agreements else None
    return {
        "recipes": len(checks),
        "parsed": sum(c.parsed for c in checks),
        "compiled": sum(c.compiled for c in checks),
        "gold_valid": sum(c.gold_valid for c in checks),
        "planned": sum(bool(c.planned) for c in checks) if planning else None,
        "progress_line_agreement": None if total is None else round(total.rate, 4),
    }


def summarise(checks: list[RecipeCheck], planning: bool) -> dict:
    """The counts, then what the reader repaired, the motions nothing covers (with how often
    they occur), the units read as waits, the verbs read as their nearest lexicon verb, and
    every failure with its stage."""
    return {
        **_counts(checks, planning),
        "warnings": [w for c in checks for w in c.warnings],
        "unsupported": dict(Counter(m for c in checks for m in c.unsupported).most_common()),
        "waits": {c.name: list(c.waits) for c in checks if c.waits},
        "nearest": {c.name: [list(n) for n in c.nearest] for c in checks if c.nearest},
        "failures": [vars(f) for c in checks for f in c.failures],
    }


def render(checks: list[RecipeCheck], summary: dict) -> str:
    width = max(len(c.name) for c in checks)
    lines = [f"{'recipe':{width}s}  parsed compiled gold  planned"]
    for c in checks:
        lines.append(f"{c.name:{width}s}  {mark(c.parsed):6s} {mark(c.compiled):8s} "
                     f"{mark(c.gold_valid):5s} {mark(c.planned)}")
    planned = "skipped" if summary["planned"] is None else f"{summary['planned']}"
    agreement = summary["progress_line_agreement"]
    lines.append(f"total: {summary['recipes']} recipes, {summary['parsed']} parsed, "
                 f"{summary['compiled']} compiled, {summary['gold_valid']} gold valid, "
                 f"{planned} planned; progress-line agreement "
                 f"{'n/a' if agreement is None else f'{agreement:.1%}'}")
    for part, counts in summary.get("parts", {}).items():
        lines.append(f"  {part}: {counts['recipes']} recipes, {counts['compiled']} compiled, "
                     f"{counts['gold_valid']} gold valid, "
                     f"{'skipped' if counts['planned'] is None else counts['planned']} planned")
    lines += [f"  warning: {w}" for w in summary["warnings"]]
    lines += [f"  wait: {name}: {w}" for name, waits in summary["waits"].items() for w in waits]
    lines += [f"  {f['recipe']} [{f['stage']}] {f['reason']}" for f in summary["failures"]]
    return "\n".join(lines)

"""Verification suites: many plan_and_verify cases, a summary, and reports for CI.

A suite is a JSON list of cases: {"name", "recipe", "ingredients", "makeable" (default
true), "kitchen_without" (kitchen objects taken away, default none)}. A makeable case
passes when its plan is verified or repaired (and, where the case names the recipe a
title resolves to, resolved to it); an unmakeable one when it fails. Built in: "default"
(below) and "realistic" (`hybridplan.realistic`).
"""

from __future__ import annotations

import json
import os
import tempfile
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.cooking.recipes import load_recipes
from domains.cooking.substitutions import HELD_OUT, ROLES, training_alternatives
from domains.errors import HybridPlanError, InvalidInputError
from domains.recipe import UNSEEN
from hybridplan.report import PlanReport, suite_to_junit_xml
from hybridplan.workers import WorkerOptions, Workers

DEFAULT_SUITE = "default"
MAX_CASES = 5000
IN_THIS_PROCESS = WorkerOptions()  # one worker: the cases run here, one after another


@dataclass(frozen=True)
class Case:
    name: str
    recipe: str
    ingredients: tuple[str, ...]
    makeable: bool = True
    kitchen_without: tuple[str, ...] = ()
    family: str = ""               # which kind of request, for the report's breakdown
    why: str = ""                  # the expected outcome's reason, written before planning
    resolves_to: str | None = None  # the recipe a near title must resolve to

    def kitchen(self) -> Kitchen:
        if not self.kitchen_without:
            return DEFAULT_KITCHEN
        return Kitchen(tuple(o for o in DEFAULT_KITCHEN.objects if o.name not in self.kitchen_without),
                       DEFAULT_KITCHEN.pantry_slots)


@dataclass
class CaseResult:
    case: Case
    report: PlanReport | None
    error: str | None = None

    @property
    def passed(self) -> bool:
        if self.report is None:
            return False
        if not self.case.makeable:
            return not self.report.ok
        return self.report.ok and self.resolved_as_expected

    @property
    def resolved_as_expected(self) -> bool:
        if self.case.resolves_to is None or self.report is None:
            return True
        nearest = self.report.resolved.get("recipe", {}).get("name", self.report.recipe)
        return nearest == self.case.resolves_to

    @property
    def sense_flagged(self) -> bool:
        """A plan called verified or repaired that the sense check objects to somewhere:
        the pipeline should never let one through, so the report counts, not assumes, it."""
        return self.report is not None and self.report.ok and any(s.sense for s in self.report.steps)

    @property
    def failure(self) -> str | None:
        if self.passed:
            return None
        if self.report is None:
            return f"error: {self.error}"
        if self.case.makeable and not self.resolved_as_expected:
            return f"{self.report.status}, but resolved to {self.report.resolved.get('recipe')}, " \
                   f"not {self.case.resolves_to!r}"
        if self.case.makeable:
            return f"{self.report.status}: {self.report.reason}"
        return f"cannot be made, yet {self.report.status}"


@dataclass
class SuiteSummary:
    results: list[CaseResult] = field(default_factory=list)

    def to_dict(self) -> dict:
        makeable = [r for r in self.results if r.case.makeable]
        ok = [r for r in makeable if r.report is not None and r.report.ok]
        repaired = [r for r in ok if r.report.status == "repaired"]
        return {
            "cases": len(self.results), "makeable": len(makeable),
            "passed": sum(r.passed for r in self.results),
            "verified_or_repaired_rate": len(ok) / len(makeable) if makeable else None,
            "verified": sum(r.report.status == "verified" for r in ok),
            "repaired": len(repaired),
            "repaired_share": len(repaired) / len(ok) if ok else None,
            "mean_edits_when_repaired": (sum(len(r.report.repairs) for r in repaired) / len(repaired)
                                         if repaired else None),
            "unmakeable_rejected": sum(r.passed for r in self.results if not r.case.makeable),
            "unmakeable": sum(not r.case.makeable for r in self.results),
            "statuses": dict(Counter(r.report.status if r.report else "error" for r in self.results)),
            "sense_flagged": sum(r.sense_flagged for r in self.results),
            "by_family": self._by_family(),
            "failures": [{"case": r.case.name, "family": r.case.family, "expected": r.case.why,
                          "reason": r.failure} for r in self.results if not r.passed],
        }

    def _by_family(self) -> dict[str, dict]:
        """Per family of cases: how many, whether makeable, how many passed, the statuses."""
        families: dict[str, dict] = {}
        for r in self.results:
            entry = families.setdefault(r.case.family or "unnamed", {
                "cases": 0, "makeable": r.case.makeable, "passed": 0, "statuses": Counter()})
            entry["cases"] += 1
            entry["passed"] += r.passed
            entry["statuses"][r.report.status if r.report else "error"] += 1
        return {name: {**entry, "statuses": dict(entry["statuses"])} for name, entry in families.items()}

    def to_markdown(self) -> str:
        s = self.to_dict()
        rate = s["verified_or_repaired_rate"]
        lines = ["# hybridplan verification report", "",
                 f"- cases: {s['cases']} ({s['makeable']} makeable, {s['unmakeable']} that cannot be made)",
                 f"- verified or repaired: {rate:.1%} of makeable cases" if rate is not None
                 else "- no makeable cases",
                 f"- verified {s['verified']}, repaired {s['repaired']}, mean edits per repair "
                 f"{s['mean_edits_when_repaired'] or 0:.1f}",
                 f"- cannot-be-made cases rejected: {s['unmakeable_rejected']} of {s['unmakeable']}",
                 f"- statuses: {', '.join(f'{k} {v}' for k, v in s['statuses'].items())}; verified or "
                 f"repaired plans the sense check flags: {s['sense_flagged']}", "",
                 "| case | recipe | status | passed |", "|---|---|---|---|"]
        for r in self.results:
            status = r.report.status if r.report else "error"
            lines.append(f"| {r.case.name} | {r.case.recipe} | {status} | {'yes' if r.passed else 'NO'} |")
        lines += ["", "## Failures", ""] + [f"- {f['case']}: {f['reason']}" for f in s["failures"]]
        return "\n".join(lines) + "\n"

    def to_junit_xml(self) -> str:
        cases = [(r.case.name, r.report, r.failure) for r in self.results]
        return suite_to_junit_xml("hybridplan.suite", cases)


def default_suite() -> list[Case]:
    """Cases over the knowledge base: each training recipe as written, with a training
    substitute and with a held-out one; each unseen recipe; the paper's brownie with lemon;
    and recipes in kitchens that lack what they need."""
    cases: list[Case] = []
    for recipe in load_recipes():
        own = list(recipe.ingredients)
        cases.append(Case(f"{recipe.name}: as written", recipe.name, tuple(own)))
        if recipe.split == UNSEEN:
            continue
        training = training_alternatives(recipe.name)
        role = next((r for r in own if training.get(r)), None)
        if role:
            cases.append(Case(f"{recipe.name}: {role} -> {training[role][0]}", recipe.name,
                              tuple(training[role][0] if i == role else i for i in own)))
        roles = ROLES.get(recipe.name, {})
        held = next(((r, a) for r in own for a in roles.get(r, ()) if a in HELD_OUT), None)
        if held:
            cases.append(Case(f"{recipe.name}: held-out {held[0]} -> {held[1]}", recipe.name,
                              tuple(held[1] if i == held[0] else i for i in own)))
    cases.append(Case("chocolate brownie with lemon (the paper's example)", "chocolate brownie",
                      ("butter", "water", "brownie mix", "egg yolk", "sugar", "lemon")))
    for recipe, tool in (("club sandwich", "knife"), ("scrambled eggs", "stove"),
                         ("chocolate brownie", "oven"), ("greek salad", "cutting board")):
        cases.append(Case(f"{recipe} without a {tool}", recipe,
                          tuple(next(r for r in load_recipes() if r.name == recipe).ingredients),
                          makeable=False, kitchen_without=(tool,)))
    return cases


def load_suite(source: str) -> list[Case]:
    """A built-in suite ("default", "realistic") or a JSON file of cases."""
    if source == DEFAULT_SUITE:
        return default_suite()
    # Imported here: the realistic suite builds its cases of this module's Case.
    from hybridplan.realistic import REALISTIC_SUITE, realistic_suite

    if source == REALISTIC_SUITE:
        return realistic_suite()
    path = Path(source)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise InvalidInputError(f"suite {source!r}: no such file (or use {DEFAULT_SUITE!r})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise InvalidInputError(f"suite {source!r}: not JSON ({error})") from None
    if not isinstance(data, list) or not data:
        raise InvalidInputError(f"suite {source!r}: expected a non-empty JSON list of cases")
    if len(data) > MAX_CASES:
        raise InvalidInputError(f"suite {source!r}: {len(data)} cases, at most {MAX_CASES}")
    return [_case(source, index, item) for index, item in enumerate(data)]


def _case(source: str, index: int, item: object) -> Case:
    if not isinstance(item, dict) or not isinstance(item.get("recipe"), str) \
            or not isinstance(item.get("ingredients"), list):
        raise InvalidInputError(f"suite {source!r}, case {index}: needs \"recipe\" (text) and "
                                "\"ingredients\" (a list)")
    return Case(str(item.get("name", f"case {index}")), item["recipe"], tuple(item["ingredients"]),
                bool(item.get("makeable", True)), tuple(item.get("kitchen_without", ())))


def run_suite(cases: Sequence[Case], plan: Callable[..., PlanReport],
              progress: Callable[[Iterable, int], Iterable] = lambda results, total: results,
              workers: WorkerOptions = IN_THIS_PROCESS) -> SuiteSummary:
    """Plan every case with `plan` (a module's function, where `workers` run it in other
    processes), in the cases' order; `progress(results, total)` may wrap the results as
    they arrive (a progress bar)."""
    with Workers(workers) as run:
        arrived = run(_run_case, [(plan, index, case) for index, case in enumerate(cases)])
        results = sorted(progress(arrived, len(cases)), key=lambda pair: pair[0])
    return SuiteSummary([result for _, result in results])


def _run_case(plan: Callable[..., PlanReport], index: int, case: Case) -> tuple[int, CaseResult]:
    try:
        return index, CaseResult(case, plan(case.recipe, list(case.ingredients), kitchen=case.kitchen()))
    except HybridPlanError as error:
        return index, CaseResult(case, None, str(error))


# Reports are for people and CI to read: the usual rw-r--r--, not mkstemp's private 0600.
REPORT_MODE = 0o644


def write_atomic(path: Path, text: str) -> None:
    """Write `text` to `path` through a temporary file in the same folder, renamed over
    `path` only once complete, so no half-written report is ever left; InvalidInputError
    naming the path when it cannot be written."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    except OSError as error:
        raise InvalidInputError(f"cannot write {path} ({error.strerror})") from None
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
            os.fchmod(handle.fileno(), REPORT_MODE)
        os.replace(tmp, path)
    except OSError as error:
        Path(tmp).unlink(missing_ok=True)
        raise InvalidInputError(f"cannot write {path} ({error.strerror})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise

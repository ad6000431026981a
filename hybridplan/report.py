"""`PlanReport`: what `plan_and_verify` found, serialisable to JSON, Markdown and JUnit XML."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from xml.sax.saxutils import escape, quoteattr

SCHEMA = "hybridplan.plan_report/1"
VERIFIED, REPAIRED, FAILED = "verified", "repaired", "failed"


@dataclass(frozen=True)
class StepReport:
    subgoal: dict                  # {"actions", "object", "relation", "target"}
    pddl: str | None               # the grounded action, None when it could not ground
    valid: bool                    # applicable where it stands in the final plan
    unsatisfied: tuple[str, ...] = ()
    motion: dict | None = None     # {"feasible", "reason", "seconds"} when motion was checked
    repairs: tuple[int, ...] = ()  # indices into PlanReport.repairs that touched this step
    sense: tuple[str, ...] = ()    # what the sense check objects to in this step

    def to_dict(self) -> dict:
        return {**self.subgoal, "pddl": self.pddl,
                "symbolic": {"valid": self.valid, "unsatisfied": list(self.unsatisfied)},
                "sense": list(self.sense), "motion": self.motion, "repairs": list(self.repairs)}


@dataclass(frozen=True)
class PlanReport:
    recipe: str
    ingredients: tuple[str, ...]
    status: str                    # verified | repaired | failed
    steps: tuple[StepReport, ...]
    reason: str | None = None      # why it failed: the validator's, the motion check's, the time
                                   # limit spent, or none of the ingredients given fits the recipe
    repairs: tuple[dict, ...] = ()
    timings: dict = field(default_factory=dict)
    resolved: dict = field(default_factory=dict)  # names matched to the knowledge base; under
    # "normalised", each given name spelt otherwise than the catalogue -> its catalogue spelling
    candidates: int = 0

    @property
    def ok(self) -> bool:
        return self.status in (VERIFIED, REPAIRED)

    def to_dict(self) -> dict:
        return {"schema": SCHEMA, "recipe": self.recipe, "ingredients": list(self.ingredients),
                "status": self.status, "reason": self.reason, "resolved": self.resolved,
                "candidates": self.candidates, "steps": [s.to_dict() for s in self.steps],
                "repairs": list(self.repairs), "timings": self.timings}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)

    def to_junit_xml(self) -> str:
        """A one-case JUnit suite: the case fails unless the plan is verified or repaired."""
        failure = None if self.ok else f"{self.status}: {self.reason}"
        return suite_to_junit_xml("hybridplan.plan", [(self.recipe, self, failure)])

    def to_markdown(self) -> str:
        lines = [f"## {self.recipe}: {self.status}", "",
                 f"Ingredients: {', '.join(self.ingredients)}", ""]
        if self.reason:
            lines += [f"Reason: {self.reason}", ""]
        for kind, match in self.resolved.items():
            lines.append(f"- {kind}: {match}")
        lines += ["", "| # | subgoal | action | symbolic | motion |", "|---|---|---|---|---|"]
        for index, step in enumerate(self.steps):
            s = step.subgoal
            motion = "-" if step.motion is None else (
                "ok" if step.motion["feasible"] else step.motion["reason"])
            symbolic = "ok" if step.valid else "; ".join(step.unsatisfied) or "invalid"
            if step.sense:
                symbolic += "; sense: " + "; ".join(step.sense)
            lines.append(f"| {index} | ({'+'.join(s['actions'])}, {s['object']}, {s['relation']}, "
                         f"{s['target']}) | `{step.pddl}` | {symbolic} | {motion} |")
        if self.repairs:
            lines += ["", "Repairs:"] + [f"- {r['kind']} at step {r['step']}: {r['subgoal']} ({r['reason']})"
                                         for r in self.repairs]
        timing = ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items())
        return "\n".join(lines + ["", f"Timings: {timing}", ""])


def suite_to_junit_xml(name: str, reports: list[tuple[str, PlanReport | None, str | None]]) -> str:
    """One testcase per case; a case fails when its report is not verified or repaired,
    unless the case is one that cannot be made and the report says failed."""
    cases = []
    failures = 0
    for case_name, report, failure in reports:
        seconds = sum(report.timings.values()) if report else 0.0
        body = ""
        if failure:
            failures += 1
            detail = escape(report.to_markdown() if report else failure)
            body = f"<failure message={quoteattr(failure)}>{detail}</failure>"
        cases.append(f'  <testcase classname={quoteattr(name)} name={quoteattr(case_name)} '
                     f'time="{seconds:.3f}">{body}</testcase>')
    return (f'<?xml version="1.0" encoding="utf-8"?>\n<testsuite name={quoteattr(name)} '
            f'tests="{len(reports)}" failures="{failures}">\n' + "\n".join(cases) + "\n</testsuite>\n")

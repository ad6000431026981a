"""Comparison study: the hybrid (learned proposer + validator + repair) against pure
symbolic planning (Fast Downward on the same compiled problem), recipe by recipe."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import load_recipes
from domains.pddl.compile import compile_recipe
from hybridplan.pipeline import default_resolver, fit_recipe, plan_and_verify
from verify.planner import SymbolicOptions, plan_symbolic
from verify.symbolic import validate


@dataclass(frozen=True)
class StudyRow:
    recipe: str
    split: str
    gold_steps: int
    hybrid_status: str
    hybrid_steps: int
    hybrid_edits: int
    hybrid_seconds: float
    symbolic_status: str
    symbolic_valid: bool
    symbolic_steps: int
    symbolic_seconds: float


def run_study(time_limit: float = 60.0, recipes: Sequence[str] | None = None,
              progress: Callable = lambda items: items) -> list[StudyRow]:
    rows = []
    for recipe in progress([r for r in load_recipes() if recipes is None or r.name in recipes]):
        ingredients = list(recipe.ingredients)
        start = time.perf_counter()
        report = plan_and_verify(recipe.name, ingredients, time_limit=time_limit)
        hybrid_seconds = time.perf_counter() - start
        fitted = fit_recipe(recipe.name, ingredients, default_resolver())
        compiled = compile_recipe(fitted.recipe, DEFAULT_KITCHEN, fitted.affordances)
        symbolic = plan_symbolic(compiled, SymbolicOptions(time_limit=time_limit))
        valid = bool(symbolic.subgoals) and validate(compiled, symbolic.subgoals).valid
        rows.append(StudyRow(recipe.name, recipe.split, len(recipe.subgoals), report.status,
                             len(report.steps),
                             len(report.repairs), round(hybrid_seconds, 3), symbolic.status, valid,
                             len(symbolic.subgoals), round(symbolic.seconds, 3)))
    return rows


def summary(rows: Sequence[StudyRow]) -> dict:
    def share(pred) -> float:
        return sum(1 for r in rows if pred(r)) / len(rows) if rows else 0.0

    def median(values) -> float:
        ordered = sorted(values)
        return ordered[len(ordered) // 2] if ordered else 0.0

    return {"recipes": len(rows),
            "hybrid_verified": share(lambda r: r.hybrid_status == "verified"),
            "hybrid_verified_or_repaired": share(lambda r: r.hybrid_status in ("verified", "repaired")),
            "symbolic_solved_valid": share(lambda r: r.symbolic_valid),
            "hybrid_median_seconds": median(r.hybrid_seconds for r in rows),
            "symbolic_median_seconds": median(r.symbolic_seconds for r in rows),
            "rows": [asdict(r) for r in rows]}


def to_markdown(rows: Sequence[StudyRow]) -> str:
    s = summary(rows)
    lines = ["| recipe | split | gold steps | hybrid | steps | edits | s | Fast Downward | steps | s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fd = "valid plan" if r.symbolic_valid else r.symbolic_status
        lines.append(f"| {r.recipe} | {r.split} | {r.gold_steps} | {r.hybrid_status} | {r.hybrid_steps} | "
                     f"{r.hybrid_edits} | {r.hybrid_seconds:.2f} | {fd} | {r.symbolic_steps} | "
                     f"{r.symbolic_seconds:.2f} |")
    lines += ["", f"Hybrid verified {s['hybrid_verified']:.0%}, verified or repaired "
                  f"{s['hybrid_verified_or_repaired']:.0%}; Fast Downward valid plans "
                  f"{s['symbolic_solved_valid']:.0%}. "
                  f"Median seconds: hybrid {s['hybrid_median_seconds']:.2f}, "
                  f"Fast Downward {s['symbolic_median_seconds']:.2f}."]
    return "\n".join(lines) + "\n"

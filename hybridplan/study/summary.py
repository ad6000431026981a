"""A study's rows summed up: per workload and approach, the horizon's sizes, each
approach's growth exponent, the per-recipe table; and study.md, which gives them all.

A plan is *sound* when the validator accepts it and the sense check finds nothing: what
the hybrid calls verified or repaired. The growth exponent b fits seconds = a * steps^b
(least squares on logs) over an approach's horizon rows that finished (not out of time,
no error),
against the gold plan's length: 1 is linear; it is given with the largest size it rests
on, since a planner that runs out of time on larger meals has no points there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from statistics import mean, median

from hybridplan.study.approaches import APPROACHES, TIME_LIMIT
from hybridplan.study.workloads import HORIZON, RECIPES, WORKLOADS


def sound(row: dict) -> bool:
    return row["valid"] and not row["sense_findings"]


def finished(row: dict) -> bool:
    """A row whose time measures planning: run, within the time limit, and not an
    approach's error (pyperplan refusing the problem's kind is no timing of a search)."""
    return row["seconds"] is not None and row["reason"] != TIME_LIMIT and row["status"] != "error"


def ordered(values: Sequence[str], order: Sequence[str]) -> list[str]:
    return sorted(set(values), key=lambda v: order.index(v) if v in order else len(order))


def growth(rows: Sequence[dict], approach: str) -> tuple[float, int] | None:
    """(exponent, largest size fitted) of `approach` on the horizon, or None with fewer
    than two distinct sizes finished."""
    points = [(r["gold_steps"], r["seconds"], r["size"]) for r in rows
              if r["approach"] == approach and r["workload"] == HORIZON and finished(r)
              and r["seconds"] > 0 and r["gold_steps"] > 0]
    if len({p[2] for p in points}) < 2:
        return None
    xs = [math.log(p[0]) for p in points]
    ys = [math.log(p[1]) for p in points]
    mx, my = mean(xs), mean(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum((x - mx) ** 2 for x in xs)
    return slope, max(p[2] for p in points)


def _cell(rows: Sequence[dict]) -> dict:
    seconds = [r["seconds"] for r in rows if r["seconds"] is not None]
    ratios = [r["steps"] / r["gold_steps"] for r in rows if r["valid"] and r["gold_steps"]]
    return {"cases": len(rows), "valid": sum(r["valid"] for r in rows), "sound": sum(map(sound, rows)),
            "time_limit": sum(r["reason"] == TIME_LIMIT for r in rows),
            "median_seconds": median(seconds) if seconds else None,
            "progress_line_success": mean(r["progress_line_success"] for r in rows) if rows else None,
            "median_length_ratio": median(ratios) if ratios else None}


def summarise(rows: Sequence[dict]) -> dict:
    """The figures study.md shows, as data."""
    approaches = ordered([r["approach"] for r in rows], APPROACHES)
    workloads = ordered([r["workload"] for r in rows], WORKLOADS)
    table = {w: {a: _cell([r for r in rows if r["workload"] == w and r["approach"] == a])
                 for a in approaches if any(r["workload"] == w and r["approach"] == a for r in rows)}
             for w in workloads}
    sizes = sorted({r["size"] for r in rows if r["workload"] == HORIZON})
    horizon = {a: {s: _cell([r for r in rows if r["workload"] == HORIZON and r["approach"] == a
                             and r["size"] == s]) for s in sizes} for a in approaches
               if any(r["workload"] == HORIZON and r["approach"] == a for r in rows)}
    return {"approaches": approaches, "workloads": table, "sizes": sizes, "horizon": horizon,
            "growth": {a: growth(rows, a) for a in horizon}}


def _pct(part: int, whole: int) -> str:
    return f"{part} ({part / whole:.0%})" if whole else "0"


def _num(value: float | None, spec: str = ".2f") -> str:
    return "n/a" if value is None else format(value, spec)


def to_markdown(rows: Sequence[dict], time_limit: float, unavailable: dict[str, str],
                figures: Sequence[str] = ()) -> str:
    s = summarise(rows)
    lines = ["# Study: the hybrid against pure symbolic planning", "",
             f"{len(rows)} rows; time limit {time_limit:g} s per approach and case. A plan is *valid* "
             "when the validator accepts it, *sound* when the sense check also finds nothing.", ""]
    lines += [f"- `{a}`: unavailable ({why})" for a, why in unavailable.items()]
    for workload, cells in s["workloads"].items():
        lines += ["", f"## {workload}", "",
                  "| approach | cases | valid | sound | out of time | median s | progress-line success "
                  "| median length / gold (valid) |", "|---|---|---|---|---|---|---|---|"]
        for a, c in cells.items():
            lines.append(f"| {a} | {c['cases']} | {_pct(c['valid'], c['cases'])} | "
                         f"{_pct(c['sound'], c['cases'])} | {c['time_limit']} | "
                         f"{_num(c['median_seconds'])} | "
                         f"{_num(c['progress_line_success'], '.1%')} | {_num(c['median_length_ratio'])} |")
    if s["horizon"]:
        lines += ["", "## Horizon: sound plans and median seconds by meal size", "",
                  "| approach | " + " | ".join(f"~{size} steps" for size in s["sizes"])
                  + " | growth exponent |", "|---|" + "---|" * (len(s["sizes"]) + 1)]
        for a, by_size in s["horizon"].items():
            fit = s["growth"][a]
            exponent = "n/a (fewer than two sizes finished)" if fit is None \
                else f"{fit[0]:.2f} (sizes up to {fit[1]})"
            cells = [f"{c['sound']}/{c['cases']}, " + (
                "not run" if c["median_seconds"] is None else f"{c['median_seconds']:.1f} s")
                if c["cases"] else "" for c in by_size.values()]
            lines.append(f"| {a} | " + " | ".join(cells) + f" | {exponent} |")
    recipe_rows = [r for r in rows if r["workload"] == RECIPES]
    if recipe_rows:
        lines += ["", "## Per recipe", "", per_recipe_markdown(recipe_rows, s["approaches"])]
    if figures:
        lines += ["", "## Figures", ""] + [f"![{name}]({name})" for name in figures]
    return "\n".join(lines) + "\n"


def mark(row: dict | None) -> str:
    """One cell of the per-recipe table."""
    if row is None:
        return ""
    if sound(row):
        return "sound"
    if row["valid"]:
        return f"valid, {len(row['sense_findings'])} sense"
    if row["reason"] == TIME_LIMIT:
        return "out of time"
    return "invalid" if row["steps"] else "error" if row["status"] == "error" else "no plan"


def per_recipe(rows: Sequence[dict], approaches: Sequence[str]) -> list[list[str]]:
    """Recipe x approach marks, with the gold length: the per-recipe table."""
    by = {(r["case"], r["approach"]): r for r in rows}
    cases = sorted({r["case"] for r in rows})
    return [[case, str(next(r["gold_steps"] for r in rows if r["case"] == case)),
             *(mark(by.get((case, a))) for a in approaches)] for case in cases]


def per_recipe_markdown(rows: Sequence[dict], approaches: Sequence[str]) -> str:
    present = [a for a in approaches if any(r["approach"] == a for r in rows)]
    lines = ["| recipe | gold steps | " + " | ".join(present) + " |", "|---|---|" + "---|" * len(present)]
    lines += ["| " + " | ".join(cells) + " |" for cells in per_recipe(rows, present)]
    return "\n".join(lines)

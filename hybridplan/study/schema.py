"""The versioned schema of study.json (documented in docs/study.md).

    {"schema": "hybridplan.study/1", "time_limit": S, "unavailable": {approach: why},
     "rows": [ROW, ...]}

A ROW is one approach on one case:

| field | meaning |
|---|---|
| approach, workload, case, seed | which task (together, the row's key) |
| steps, gold_steps | the plan's length and the gold plan's |
| valid | the validator's verdict on the plan, on the case's problem |
| reason | why not valid: the approach's own where it gave no plan ("time limit"), else the validator's; null when valid |
| progress_line_success | the share of the plan's subgoals on their place of the gold progress line of their object |
| sense_findings | the sense check's finding kinds, one per flagged step |
| seconds | wall time of the approach (planners: compiling included); null when not run |
| status | the approach's own word: verified, repaired or failed (hybrid), proposed, solved, timeout, unsolvable, error, not run |
| size, dishes | the steps a horizon meal was drawn for (0 elsewhere), its dishes (1 elsewhere) |
| statistics | the planner's search statistics where its log gives them: expanded, generated, operators, translator_seconds, search_seconds |

A change that renames or drops a field, or changes its meaning, raises the version.
"""

from __future__ import annotations

SCHEMA = "hybridplan.study/1"
ROW_FIELDS = ("approach", "workload", "case", "seed", "steps", "gold_steps", "valid", "reason",
              "progress_line_success", "sense_findings", "seconds", "status", "size", "dishes",
              "statistics")


def row_key(row: dict) -> tuple:
    return (row["approach"], row["workload"], row["case"], row["seed"])

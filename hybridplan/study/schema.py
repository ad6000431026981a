"""The versioned schema of study.json (documented in docs/study.md).

    {"schema": "hybridplan.study/1", "time_limit": S, "unavailable": {approach: why},
     "rows": [ROW, ...]}

A ROW is one approach on one case; its fields are ROW_FIELDS, each explained in
docs/study.md: the key (approach, workload, case, seed), steps and gold_steps, valid (the
validator's verdict), reason, progress_line_success, sense_findings, seconds, and the
extras status, size, dishes and statistics (the planner's search statistics).

A change that renames or drops a field, or changes its meaning, raises the version.
"""

from __future__ import annotations

SCHEMA = "hybridplan.study/1"
ROW_FIELDS = ("approach", "workload", "case", "seed", "steps", "gold_steps", "valid", "reason",
              "progress_line_success", "sense_findings", "seconds", "status", "size", "dishes",
              "statistics")


def row_key(row: dict) -> tuple:
    return (row["approach"], row["workload"], row["case"], row["seed"])

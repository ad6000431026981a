"""hybridplan: a learned subgoal proposer checked by a classical validator.

    from hybridplan import plan_and_verify
    report = plan_and_verify("chocolate brownie", ["butter", "water", "brownie mix", "egg yolk", "sugar"])
"""

from __future__ import annotations

from hybridplan import errors
from hybridplan.report import PlanReport

__all__ = ["PlanReport", "errors", "plan_and_verify"]


def __getattr__(name: str):
    # plan_and_verify loads on first use: it brings in torch and unified-planning, which
    # the command line (`hybridplan --help`, `hybridplan recipes`) need not wait for.
    if name == "plan_and_verify":
        from hybridplan.pipeline import plan_and_verify

        return plan_and_verify
    raise AttributeError(f"module 'hybridplan' has no attribute {name!r}")

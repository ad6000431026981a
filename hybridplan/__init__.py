"""hybridplan: a learned subgoal proposer checked by a classical validator.

    from hybridplan import plan_and_verify
    report = plan_and_verify("chocolate brownie", ["butter", "water", "brownie mix", "egg yolk", "sugar"])
"""

from hybridplan import errors
from hybridplan.pipeline import plan_and_verify
from hybridplan.report import PlanReport

__all__ = ["PlanReport", "errors", "plan_and_verify"]

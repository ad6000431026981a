"""Pruning: drop the steps of a valid plan that a cook would object to, while it stays valid.

Repair mends a proposal by the recipe's own steps, but keeps the proposal's steps that the
planning model allows and a kitchen does not: butter put back on the board after it went
into the soup base, a batter heated a second time. The sense check (`verify.sense`) names
such a step; when the plan without it is still valid, the step did nothing the dish needs,
and it goes. Steps are only ever removed, one finding at a time, so the plan stays a
sub-sequence of the repaired one, and nothing is dropped that the validator needs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from domains.core import Subgoal
from domains.pddl.compile import CompiledProblem
from verify.repair import Edit
from verify.sense import NO_OP, REPEATED_PRODUCT, USED_AFTER_CONSUMED, WRONG_FOOD, SenseReport
from verify.symbolic import validate

# The findings a dropped step can answer: a step that acts on what is gone, repeats what is
# made, changes nothing, or does to a food what no food of its kind undergoes (butter in the
# toaster). A finding of another kind (a name the request does not know, a pan set on food)
# is not the plan's surplus but its error, and stays for the caller.
PRUNABLE = frozenset({USED_AFTER_CONSUMED, REPEATED_PRODUCT, NO_OP, WRONG_FOOD})


def prune_senseless(compiled: CompiledProblem, plan: Sequence[Subgoal],
                    judge: Callable[[Sequence[Subgoal]], SenseReport],
                    max_drops: int = 20) -> tuple[tuple[Subgoal, ...], tuple[Edit, ...]]:
    """`plan` (valid) without the steps the sense check objects to whose removal keeps it
    valid, and the drops as edits. Stops at the first finding it cannot answer by a drop."""
    kept = list(plan)
    edits: list[Edit] = []
    while len(edits) < max_drops:
        finding = next((f for f in judge(kept).findings if f.kind in PRUNABLE), None)
        if finding is None:
            break
        drops = _droppable(compiled, kept, finding.step)
        if drops is None:
            break
        reason = f"the sense check: {finding.message}"
        edits += [Edit("drop", i, kept[i], reason if i == finding.step else
                       f"acts on {kept[i].object!r} after step {finding.step}, dropped: {reason}")
                  for i in drops]
        kept = [s for i, s in enumerate(kept) if i not in drops]
    return tuple(kept), tuple(edits)


def _droppable(compiled: CompiledProblem, plan: list[Subgoal], step: int) -> list[int] | None:
    """The steps to drop for the objection at `step`: that step alone if the plan stays
    valid without it, else with the later steps on the same object (a spent ingredient
    carried to the board is then cut and carried on: the whole errand goes), or None."""
    thing = plan[step].object
    for drops in ([step], [step] + [i for i in range(step + 1, len(plan)) if plan[i].object == thing]):
        if validate(compiled, [s for i, s in enumerate(plan) if i not in drops]).valid:
            return drops
    return None

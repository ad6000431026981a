"""Repair by alignment: the fewest drops and inserts that turn a plan into the recipe's own.

The step-by-step repair (`verify.repair`) mends a plan where it breaks and keeps the rest,
which for a poor proposal can mean many edits. The recipe's own subgoal sequence is a
valid plan; the longest common subsequence of the proposal and it (difflib's matching
blocks) keeps every proposed step that the recipe takes in the same order, and the edit
script from the proposal to the recipe (drop what it lacks, insert what it misses, and
replace a proposed step by the recipe's where one stands in the other's place) is the
shortest sequence of such edits. The caller keeps whichever repair is valid, sensible and
shortest.
"""

from __future__ import annotations

from collections.abc import Sequence
from difflib import SequenceMatcher

from domains.core import Subgoal
from domains.pddl.compile import CompiledProblem
from verify.repair import Edit, RepairResult
from verify.symbolic import validate


def align_to_suggestions(compiled: CompiledProblem, plan: Sequence[Subgoal],
                         suggestions: Sequence[Subgoal]) -> RepairResult:
    """`suggestions` reached from `plan` by drops and inserts, with those edits, in the
    order they apply (a drop's index is where the step stood in the plan being built)."""
    edits: list[Edit] = []
    built = 0  # steps of the result so far
    matcher = SequenceMatcher(a=list(plan), b=list(suggestions), autojunk=False)
    for tag, i1, i2, j1, j2 in matcher.get_opcodes():
        if tag == "equal":
            built += i2 - i1
            continue
        dropped, inserted = list(plan[i1:i2]), list(suggestions[j1:j2])
        paired = min(len(dropped), len(inserted)) if tag == "replace" else 0
        for old, new in zip(dropped[:paired], inserted[:paired], strict=True):
            edits.append(Edit("replace", built, new, f"the recipe's own step in place of {old}"))
            built += 1
        edits += [Edit("drop", built, step, "not among the recipe's own steps here")
                  for step in dropped[paired:]]
        for step in inserted[paired:]:
            edits.append(Edit("insert", built, step, "a step of the recipe the plan lacks"))
            built += 1
    return RepairResult(tuple(suggestions), tuple(edits), None, validate(compiled, suggestions))

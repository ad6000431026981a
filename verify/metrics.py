"""The paper's success measure: progress-line alignment of generated subgoals.

The progress line of an object in a plan is the ordered list of what happens to it: the
(actions, relation, target) of every subgoal whose object it is. A generated subgoal
succeeds when it equals, exactly, the entry at the same position of its object's gold
progress line: the k-th generated subgoal on "onion" must be the k-th gold step on
"onion". So a subgoal with a wrong object lands on the wrong line (or on none), a wrong
action, relation or target fails its own entry, and an extra subgoal past the end of the
gold line fails. Lines are compared per object, so interleaving independent objects'
steps differently (what order replacement does) costs nothing.

The success rate is the share of generated subgoals that succeed, pooled over all plans
(the paper's measure); `whole_plan_exact` is the share of plans whose every progress line
equals gold's (so the same steps, in an order that differs only between objects).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from domains.core import Subgoal

Step = tuple[tuple[str, ...], str, str]
Plan = Sequence[Subgoal]


def progress_lines(plan: Plan) -> dict[str, list[Step]]:
    """Object name -> the ordered (actions, relation, target) of its subgoals."""
    lines: dict[str, list[Step]] = {}
    for sg in plan:
        lines.setdefault(sg.object, []).append((sg.actions, sg.relation, sg.target))
    return lines


def subgoal_successes(generated: Plan, gold: Plan) -> list[bool]:
    """One verdict per generated subgoal, in order: does it align with its gold entry?"""
    gold_lines = progress_lines(gold)
    position: dict[str, int] = {}
    verdicts = []
    for sg in generated:
        k = position.get(sg.object, 0)
        position[sg.object] = k + 1
        line = gold_lines.get(sg.object, [])
        verdicts.append(k < len(line) and line[k] == (sg.actions, sg.relation, sg.target))
    return verdicts


def plan_exact(generated: Plan, gold: Plan) -> bool:
    return progress_lines(generated) == progress_lines(gold)


@dataclass(frozen=True)
class Score:
    success_rate: float       # succeeded generated subgoals / generated subgoals
    whole_plan_exact: float   # plans equal to gold line by line / plans
    generated: int
    succeeded: int
    gold: int
    plans: int


def score(pairs: Iterable[tuple[Plan, Plan]]) -> Score:
    """Pool (generated, gold) pairs; an empty generation adds no subgoal but is not exact."""
    generated = succeeded = gold_total = plans = exact = 0
    for gen, gold in pairs:
        verdicts = subgoal_successes(gen, gold)
        generated += len(verdicts)
        succeeded += sum(verdicts)
        gold_total += len(gold)
        plans += 1
        exact += plan_exact(gen, gold)
    return Score(succeeded / generated if generated else 0.0, exact / plans if plans else 0.0,
                 generated, succeeded, gold_total, plans)


def success_rate(pairs: Iterable[tuple[Plan, Plan]]) -> float:
    return score(pairs).success_rate


def whole_plan_exact(pairs: Iterable[tuple[Plan, Plan]]) -> float:
    return score(pairs).whole_plan_exact

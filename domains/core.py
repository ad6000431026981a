"""The small, stable records every layer shares: subgoals and symbolic verdicts."""

from __future__ import annotations

from dataclasses import dataclass, field

RELATIONS = ("in", "on")
# A request names at most this many ingredients: the proposer attends over all of them.
MAX_INGREDIENTS = 500


@dataclass(frozen=True)
class Subgoal:
    """One object-oriented subgoal: apply `actions` to `object` so it ends `relation` `target`.

    `actions` are robot skill names (see `domains.skills.SKILLS`), sorted; most subgoals
    have one, a FOON motion such as "cook and stir" gives two. Example:
    Subgoal(("pick-and-place",), "onion", "on", "cutting board").
    """

    actions: tuple[str, ...]
    object: str
    relation: str
    target: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "actions", tuple(sorted(set(self.actions))))

    def to_dict(self) -> dict:
        return {"actions": list(self.actions), "object": self.object,
                "relation": self.relation, "target": self.target}

    @classmethod
    def from_dict(cls, data: dict) -> Subgoal:
        return cls(tuple(data["actions"]), data["object"], data["relation"], data["target"])

    def __str__(self) -> str:
        return f"({'+'.join(self.actions)}, {self.object}, {self.relation}, {self.target})"


@dataclass(frozen=True)
class Verdict:
    """The symbolic validator's answer for one plan.

    `failing_step` is the 0-based index of the first inapplicable step (None when every
    step applied); `unsatisfied` lists that step's unmet preconditions and
    `unsatisfied_goals` the goals left unmet after the last step.
    """

    valid: bool
    failing_step: int | None = None
    action: str | None = None
    unsatisfied: tuple[str, ...] = ()
    unsatisfied_goals: tuple[str, ...] = ()
    steps: tuple[str, ...] = field(default=(), compare=False)

    @property
    def reason(self) -> str | None:
        if self.valid:
            return None
        if self.failing_step is not None:
            conds = "; ".join(self.unsatisfied) or "not applicable"
            return f"step {self.failing_step} {self.action} is not applicable: {conds}"
        return "goals not reached: " + "; ".join(self.unsatisfied_goals)

"""Benchmark: what a proposer's plans look like where it fails, beside the gold.

A success rate says how many subgoals land on their gold progress line; this says what
the rest are. For each checkpoint, over the project's unseen recipes (120 requests) and
the hand-checked unseen recipes (the Pseudo column's 28 requests; the 22 web golds only
where `../shared/recipes-web` is present), greedy plans are counted:

- `subgoals` (the gold's count beside), `right` (aligned with the gold's progress line,
  the success metric's numerator), `repeats` (a subgoal already in the same plan: it
  changes nothing), `capped` (plans that ran to the step limit without stopping);
- `target_ingredient`: subgoals whose target is one of the request's ingredients (the
  gold does this for a sprinkle over a dish's food, not for putting a tool on a tomato);
- `targets`: the five targets most chosen.

    python tests/benchmarks/bench_plan_shape.py [CHECKPOINT ...]   (default: the shipped two)

Prints one JSON object, checkpoint -> set -> figures.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from collections.abc import Sequence
from pathlib import Path

import torch

from domains.core import Subgoal
from hybridplan.checked import authored_samples, web_samples
from hybridplan.pseudo import WEB_FILE
from learned.checkpoint import DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT, load_checkpoint
from learned.dataset import DatasetOptions, Sample, build_dataset
from learned.decode import Proposer
from learned.evaluate import generate
from learned.knowledge import cooking_knowledge
from verify.metrics import subgoal_successes

MAX_STEPS = 80  # generate's limit: a plan this long did not stop


def repeats(plan: Sequence[Subgoal]) -> int:
    """Subgoals of `plan` that an earlier one of the same plan already asked."""
    return len(plan) - len(set(plan))


def shape(plans: Sequence[Sequence[Subgoal]], samples: Sequence[Sample]) -> dict:
    """The counts of the module docstring, for greedy `plans` of `samples`."""
    targets = Counter(s.target for plan in plans for s in plan)
    pairs = list(zip(plans, samples, strict=True))
    return {"requests": len(samples),
            "gold_subgoals": sum(len(s.subgoals) for s in samples),
            "subgoals": sum(len(plan) for plan in plans),
            "right": sum(sum(subgoal_successes(plan, s.subgoals)) for plan, s in pairs),
            "repeats": sum(repeats(plan) for plan in plans),
            "capped": sum(len(plan) >= MAX_STEPS for plan in plans),
            "target_ingredient": sum(g.target in s.ingredients for plan, s in pairs for g in plan),
            "gold_target_ingredient": sum(g.target in s.ingredients for s in samples for g in s.subgoals),
            "targets": dict(targets.most_common(5))}


def request_sets() -> dict[str, list[Sample]]:
    """The project's unseen recipes and the hand-checked unseen recipes."""
    checked = authored_samples()
    if WEB_FILE.is_file():
        checked += web_samples()
    project = build_dataset(*cooking_knowledge(), DatasetOptions())
    return {"unseen_recipes": project.splits["unseen"], "hand_checked": checked}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoints", type=Path, nargs="*", default=[DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT])
    args = parser.parse_args()
    torch.set_num_threads(1)
    sets = request_sets()
    result = {}
    for path in args.checkpoints:
        proposer = Proposer(load_checkpoint(path), compiled=False)
        result[str(path)] = {name: shape(generate(proposer, samples, max_steps=MAX_STEPS), samples)
                             for name, samples in sets.items()}
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()

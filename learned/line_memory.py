"""The line memory: what was done to each object in the recipes a proposer trained on.

An object's progress line is what a plan does to it, in order (`verify.metrics`): milk is
poured into the bowl; an onion is placed on the cutting board, then sliced there. The
decoder learns whole plans. Asked for a recipe unlike any it trained on, it answers with
the plan of a recipe it knows (learned/known_recipes.py), and that plan's steps seldom fit
the request's objects: 6.5% success on FOON-111's held-out recipes. What carries over from
one recipe to another is what is done to one object. So the memory keeps every training
recipe's progress lines by object. A request's own object then gets the line that most of
its nearest object's lines agree on, step by step (`recall`). A line stops before a step
whose target the request lacks, since a cook cannot pour into a pot the recipe never sets
out.

`compose` puts the recalled lines into the decoder's plan when the request's title is unlike
every trained title (nearest below UNLIKE_TITLE). A title the model knows, or one near it,
keeps the decoder's plan: the decoder knows that recipe's own steps, and the memory only
knows what recipes usually do. docs/results.md gives the figures.
"""

from __future__ import annotations

import argparse
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import torch
import torch.nn.functional as F

from domains.core import Subgoal
from domains.errors import InvalidInputError
from learned.checkpoint import load_checkpoint, set_meta
from learned.dataset import Dataset, Sample, load_dataset

Step = tuple[tuple[str, ...], str, str]  # (actions, relation, target), as verify.metrics
Line = tuple[Step, ...]
Embed = Callable[[list[str]], torch.Tensor]  # names -> (len(names), dim) text embeddings

SELF = "<self>"  # the target of a step on its own object: the stove is switched on at the stove
# A training object's lines speak for a request's object only when the two names embed this
# near: "red onion" for "onion", never "onion" for "garlic".
NEAR_OBJECT = 0.9
# A title this far from every trained title shares a word or two with the nearest at most.
# It is the reading of 0.6 that chose the pseudo-data's unseen recipes (hybridplan.pseudo).
UNLIKE_TITLE = 0.6
TABLE = "table"  # where a kitchen always has room, so a step may target it in any request


@dataclass(frozen=True)
class LineMemory:
    """`lines`: object name -> each distinct progress line it had, with how many training
    recipes gave it that line (a recipe drawn many times counts once)."""

    lines: Mapping[str, Mapping[Line, int]]

    def to_dict(self) -> dict:
        return {name: [[[list(a), r, t] for a, r, t in line] + [count] for line, count in lines.items()]
                for name, lines in sorted(self.lines.items())}

    @classmethod
    def from_dict(cls, d: dict) -> LineMemory:
        return cls({name: {tuple((tuple(a), r, t) for a, r, t in entry[:-1]): int(entry[-1])
                           for entry in entries} for name, entries in d.items()})

    def merged(self, other: LineMemory) -> LineMemory:
        """Both memories; a line in both keeps the larger count, since a fine-tune replays
        the recipes its first training had and they must not count twice."""
        lines = {name: dict(lines) for name, lines in self.lines.items()}
        for name, theirs in other.lines.items():
            mine = lines.setdefault(name, {})
            for line, count in theirs.items():
                mine[line] = max(count, mine.get(line, 0))
        return LineMemory(lines)

    def recall(self, objects: Sequence[str], names: Iterable[str], embed: Embed) -> dict[str, list[Step]]:
        """Object -> the line recalled for it, for each of `objects` with a near object in
        memory; a step's target must be among `names` (what the request has), the table or
        the object itself."""
        known = sorted(self.lines)
        if not objects or not known:
            return {}
        have = set(names) | set(objects) | {TABLE}
        similarity = _unit(embed, list(objects)) @ _unit(embed, known).T
        recalled = {}
        for row, name in zip(similarity, objects, strict=True):
            top = float(row.max())
            if top < NEAR_OBJECT:
                continue
            nearest = [known[j] for j in torch.nonzero(row >= top - 1e-6).flatten().tolist()]
            votes: Counter[Line] = Counter()
            for line, count in (entry for near in nearest for entry in self.lines[near].items()):
                votes[_fitted(line, name, have)] += count
            if agreed := _agreed(votes):
                recalled[name] = agreed
        return recalled


def line_memory(train: Iterable[Sample], init: LineMemory | None = None) -> LineMemory:
    """The progress lines of `train`, by object; with `init`'s (a fine-tuned model's first
    training) where given."""
    seen: set[tuple[str, str, Line]] = set()
    for sample in train:
        for name, line in _lines(sample.subgoals).items():
            seen.add((sample.recipe, name, line))
    counts: dict[str, Counter[Line]] = {}
    for _, name, line in sorted(seen):  # sorted: the same memory, ties and all, in every process
        counts.setdefault(name, Counter())[line] += 1
    memory = LineMemory({name: dict(c) for name, c in counts.items()})
    return memory if init is None else init.merged(memory)


def unlike_titles(recipes: Sequence[str], trained: Iterable[str], embed: Embed) -> list[bool]:
    """Per recipe: is its title unlike every trained title (nearest below UNLIKE_TITLE)? A
    trained title is not, and costs no embedding."""
    titles = sorted(set(trained))
    if not titles:
        return [True] * len(recipes)
    new = sorted(set(recipes) - set(titles))
    if not new:
        return [False] * len(recipes)
    nearest = (_unit(embed, new) @ _unit(embed, titles).T).max(-1).values
    unlike = {name: float(s) < UNLIKE_TITLE for name, s in zip(new, nearest, strict=True)}
    return [unlike.get(r, False) for r in recipes]


def compose(plan: Sequence[Subgoal], recalled: Mapping[str, Sequence[Step]]) -> tuple[Subgoal, ...]:
    """`plan` with each recalled object's subgoals replaced by its recalled line. The line
    goes where the plan first acts on the object; the lines of objects the plan never acts on
    go first, since what a recipe's own ingredients go through comes before what is made of
    them."""
    def line(name: str) -> list[Subgoal]:
        return [Subgoal(a, name, r, t) for a, r, t in recalled[name]]

    acted = {sg.object for sg in plan}
    composed = [sg for name in recalled if name not in acted for sg in line(name)]
    placed: set[str] = set()
    for sg in plan:
        if sg.object not in recalled:
            composed.append(sg)
        elif sg.object not in placed:
            placed.add(sg.object)
            composed.extend(line(sg.object))
    return tuple(composed)


def _lines(plan: Sequence[Subgoal]) -> dict[str, Line]:
    lines: dict[str, list[Step]] = {}
    for sg in plan:
        target = SELF if sg.target == sg.object else sg.target
        lines.setdefault(sg.object, []).append((sg.actions, sg.relation, target))
    return {name: tuple(line) for name, line in lines.items()}


def _fitted(line: Line, name: str, have: set[str]) -> Line:
    """`line` for the object `name`, up to the first step whose target the request lacks."""
    fitted = []
    for actions, relation, target in line:
        target = name if target == SELF else target
        if target not in have:
            break
        fitted.append((actions, relation, target))
    return tuple(fitted)


def _agreed(votes: Mapping[Line, int]) -> list[Step]:
    """The line the votes agree on a step at a time: each next step (or the end) is the one
    most of the lines that agree so far take; a tie goes to the line first in the memory's
    (sorted) order."""
    line: list[Step] = []
    while True:
        step_votes: Counter[Step | None] = Counter()
        for candidate, count in votes.items():
            if candidate[:len(line)] == tuple(line):
                step_votes[candidate[len(line)] if len(candidate) > len(line) else None] += count
        step = step_votes.most_common(1)[0][0] if step_votes else None
        if step is None:
            return line
        line.append(step)


def _unit(embed: Embed, names: list[str]) -> torch.Tensor:
    return F.normalize(embed(names), dim=-1)


def remember(checkpoint: Path, dataset: Dataset) -> LineMemory:
    """Give a checkpoint saved before line memories the memory training now records: that of
    `dataset`'s training samples of the recipes the checkpoint trained on (its data, where
    `dataset` is the one it was trained on, or holds it)."""
    stored = load_checkpoint(checkpoint)
    if "recipes" not in stored.meta:
        raise InvalidInputError(f"{checkpoint}: no record of the recipes it trained on to remember")
    trained = set(stored.meta["recipes"]["trained"])
    memory = line_memory(s for s in dataset.splits["train"] if s.recipe in trained)
    set_meta(checkpoint, "lines", memory.to_dict())
    return memory


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m learned.line_memory", description=remember.__doc__)
    parser.add_argument("checkpoint", type=Path)
    parser.add_argument("--dataset", type=Path, required=True, metavar="DIR",
                        help="a cached dataset folder (data/cache/datasets/<seed>)")
    args = parser.parse_args(argv)
    memory = remember(args.checkpoint, load_dataset(args.dataset))
    print(f"{args.checkpoint}: {sum(map(len, memory.lines.values()))} lines of {len(memory.lines)} objects")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Decoding held to the step-line grammar and to the names a recipe allows.

A small model, left alone, writes prose, verbs outside the list and swapped fields
(REFERENCE.md). Here it only ever chooses: at each field of a line the decoder lists the
strings the grammar allows there (the verbs; the names that are live now; "in" or "on";
the delimiter that follows), puts their tokens in a trie, and lets the model pick one
token at a time among the trie's branches. Where a branch is the only one, its token is
fed without asking the model, so a forward pass is spent only on real choices. A product
name (`=> name`) is the one free field: lower-case word tokens, bounded in number, ended
by a newline only once the name is new.

The cook's instructions guide it one at a time: each is fed as a comment line
("# 3. Chop the onion.", which `parse_steps` skips) before the lines the model writes for
it, and the model chooses when to move on to the next (at most
`max_lines_per_instruction` lines each).

What is live follows the grammar's meaning: the ingredients and the kitchen's objects at
first; a line that makes a product uses up its food objects (and a food target) and adds
the product. The model may end the method only when every ingredient has been named, and
must end it at the line budget. Attempt 0 takes the most likely branch at every choice;
a sampled attempt draws from the branches' probabilities with a seeded generator.
"""

from __future__ import annotations

import inspect
import re
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import torch

from domains.errors import InvalidInputError
from domains.steps import MAX_NAME_CHARS, MAX_OBJECTS, ConversionTask, normal_name, parse_step

# Product names are plain lower-case words: a subset of what the grammar reads.
_PRODUCT = re.compile(r"^[a-z]+(?: [a-z]+)*$")
_WORD_START = re.compile(r"^ [a-z]+$")
_WORD_PIECE = re.compile(r"^[a-z]+$")
# Word tokens longer than this are left out, so that a name started before
# `_LAST_WORD_BEFORE` characters still fits the grammar's MAX_NAME_CHARS.
_MAX_WORD_TOKEN_CHARS = 16
_LAST_WORD_BEFORE = MAX_NAME_CHARS - _MAX_WORD_TOKEN_CHARS
_MAX_COMMENT_CHARS = 200
# A product is a noun phrase: it does not end in an article, a preposition or a conjunction.
_FUNCTION_WORDS = frozenset({"a", "an", "the", "and", "or", "with", "of", "in", "on", "to", "for",
                             "at", "into", "onto", "from", "by"})


@dataclass
class DecodeOptions:
    """How far a constrained decoding may go, and how a sampled attempt samples."""

    temperature: float = 0.8       # for attempts after the first; attempt 0 is greedy
    max_lines: int = 40            # ceiling on the line budget `line_budget` gives a task
    max_lines_per_instruction: int = 4  # step lines under one of the cook's instructions
    max_product_tokens: int = 6    # a product name is at most this many tokens
    frequency_penalty: float = 1.0  # logit lowered per earlier pick of a verb or name token
    time_limit: float = 180.0      # seconds for one recipe, prompt included (checked per line)


@dataclass
class DecodeStats:
    """What the last decoding cost: tokens the model read, tokens it chose, seconds."""

    prompt_tokens: int = 0
    output_tokens: int = 0
    forward_passes: int = 0
    seconds: float = 0.0


def line_budget(task: ConversionTask, ceiling: int) -> int:
    """Lines a method may take: an ingredient's move each, two actions a cook's step, two
    to serve; never more than `ceiling`."""
    return max(1, min(ceiling, len(task.ingredients) + 2 * len(task.instructions) + 2))


def _comment(number: int, instruction: str) -> str:
    """An instruction as the comment line that heads its step lines."""
    text = " ".join(instruction.split())
    return f"# {number}. {text[:_MAX_COMMENT_CHARS]}"


def spellable(name: str) -> bool:
    """Whether the step-line grammar can write `name` as an object (its own check)."""
    try:
        return parse_step(f"x | {name} | in | x").objects == (name,)
    except InvalidInputError:
        return False


def allowed_verbs(verbs: Iterable[str]) -> list[str]:
    """`verbs` as the grammar spells them, unspellable ones dropped, duplicates once."""
    kept: dict[str, None] = {}
    for verb in map(normal_name, verbs):
        try:
            if parse_step(f"{verb} | x | in | x").verb == verb:
                kept[verb] = None
        except InvalidInputError:
            continue
    return list(kept)


@dataclass
class _Node:
    children: dict[int, _Node] = field(default_factory=dict)
    value: Any = None
    terminal: bool = False


def build_trie(candidates: Iterable[tuple[tuple[int, ...], Any]]) -> _Node:
    """A token trie whose leaves carry the candidates' values. Every candidate ends in a
    delimiter token, so none is a proper prefix of another; one that is, is a bug."""
    root = _Node()
    for tokens, value in candidates:
        node = root
        for token in tokens:
            if node.terminal:
                raise ValueError(f"candidate {value!r} extends another candidate")
            node = node.children.setdefault(token, _Node())
        if node.children or node.terminal:
            raise ValueError(f"candidate {value!r} is a prefix of another or repeated")
        node.value, node.terminal = value, True
    if not root.children:
        raise ValueError("no candidates")
    return root


class ModelRun:
    """One growing token sequence and the model's key-value cache over it.

    Tokens are queued by `feed` and read by the model only when `logits` is asked for, so
    a run of forced tokens costs one forward pass. `rewind` forgets the tail, keeping the
    cache of the prefix (a sampled attempt reuses the prompt's).
    """

    def __init__(self, model: Any, stats: DecodeStats) -> None:
        self.model = model
        self.stats = stats
        self.tokens: list[int] = []
        self.cache: Any = None
        self.cached = 0          # tokens the cache holds
        self.next_logits: torch.Tensor | None = None
        # transformers 5 renamed `past_key_values` to `cache` (5.2x); take what the model reads.
        parameters = inspect.signature(model.forward).parameters
        self.cache_keyword = "cache" if "cache" in parameters else "past_key_values"

    def feed(self, tokens: Iterable[int]) -> None:
        self.tokens.extend(tokens)
        self.next_logits = None

    def logits(self) -> torch.Tensor:
        """The model's next-token logits after every token fed so far."""
        if self.next_logits is None:
            pending = torch.tensor([self.tokens[self.cached:]], dtype=torch.long)
            out = self.model(input_ids=pending, use_cache=True, logits_to_keep=1,
                             **{self.cache_keyword: self.cache})
            self.cache, self.cached = getattr(out, self.cache_keyword), len(self.tokens)
            self.next_logits = out.logits[0, -1].float()
            self.stats.forward_passes += 1
        return self.next_logits

    def rewind(self, length: int) -> None:
        """Keep the first `length` tokens (at least one): the cache up to the one before
        the last, so the last is read again and its logits come back."""
        if length < 1 or length > len(self.tokens):
            raise ValueError(f"cannot rewind {len(self.tokens)} tokens to {length}")
        del self.tokens[length:]
        keep = length - 1
        if self.cached > keep:
            self.cache.crop(keep - self.cached)
            self.cached = keep
        self.next_logits = None


class Chooser:
    """Picks one token among the allowed ones: the likeliest (generator None) or drawn
    from their renormalised probabilities at `temperature`."""

    def __init__(self, generator: torch.Generator | None, temperature: float,
                 frequency_penalty: float = 0.0) -> None:
        if generator is not None and temperature <= 0:
            raise ValueError("a sampled attempt needs a temperature above 0")
        self.generator = generator
        self.temperature = temperature
        self.frequency_penalty = frequency_penalty
        self.counts: dict[int, int] = {}
        # Delimiter tokens: the choice between them (another object or not, a product or
        # not) is the grammar's, and a penalty on them would grow lists and products.
        self.unpenalised: set[int] = set()

    def pick(self, logits: torch.Tensor, allowed: torch.Tensor, penalised: bool = False) -> int:
        """One of `allowed`; with `penalised`, each earlier penalised pick of a token lowers
        its logit by `frequency_penalty` (OpenAI's frequency penalty), and this pick counts."""
        scores = logits[allowed]
        if penalised and self.counts:
            scores = scores - self.frequency_penalty * torch.tensor(
                [self.counts.get(int(t), 0) for t in allowed], dtype=scores.dtype)
        penalised = penalised and not self.unpenalised.intersection(map(int, allowed))
        if self.generator is None:
            token = int(allowed[int(scores.argmax())])
        else:
            probs = torch.softmax(scores / self.temperature, dim=0)
            token = int(allowed[int(torch.multinomial(probs, 1, generator=self.generator))])
        if penalised:
            self.counts[token] = self.counts.get(token, 0) + 1
        return token


class Vocabulary:
    """A tokenizer's view for the decoder: strings' tokens (cached), the delimiters, and
    the tokens a product name may be made of."""

    def __init__(self, tokenizer: Any) -> None:
        self.tokenizer = tokenizer
        self._ids: dict[str, tuple[int, ...]] = {}
        self.separator = self.ids(" |")
        self.comma = self.ids(",")
        self.arrow = self.ids(" =>")
        newline = self.ids("\n")
        if len(newline) != 1 or tokenizer.eos_token_id is None:
            raise ValueError("the tokenizer needs a one-token newline and an end-of-text token")
        self.newline, self.eos = newline[0], int(tokenizer.eos_token_id)
        texts = [(i, t) for i, t in enumerate(tokenizer.batch_decode([[i] for i in range(len(tokenizer))]))
                 if len(t) <= _MAX_WORD_TOKEN_CHARS]
        self.word_start = torch.tensor([i for i, t in texts if _WORD_START.match(t)], dtype=torch.long)
        pieces = [i for i, t in texts if _WORD_PIECE.match(t)]
        self.word_any = torch.cat([self.word_start, torch.tensor(pieces, dtype=torch.long)])
        if not len(self.word_start):
            raise ValueError("the tokenizer has no token for a space and a lower-case word")

    def ids(self, text: str) -> tuple[int, ...]:
        if text not in self._ids:
            self._ids[text] = tuple(self.tokenizer.encode(text, add_special_tokens=False))
        return self._ids[text]

    def text(self, tokens: list[int]) -> str:
        return str(self.tokenizer.decode(tokens))


class _Names:
    """The names a line may use now, and the ingredients not named yet."""

    def __init__(self, task: ConversionTask) -> None:
        self.kitchen = {normal_name(k) for k in task.kitchen}
        self.live = list(dict.fromkeys(n for n in map(normal_name, task.allowed_names())
                                       if spellable(n)))
        self.taken = set(self.live)
        self.unnamed = {n for n in map(normal_name, task.ingredients) if n in self.taken}
        if not self.live:
            raise ValueError("the task allows no name the grammar can spell")

    def record(self, objects: list[str], target: str, product: str | None) -> None:
        self.unnamed -= {*objects, target}
        if product is None:
            return
        used = {o for o in (*objects, target) if o not in self.kitchen}
        self.live = [n for n in self.live if n not in used] + [product]
        self.taken.add(product)


def walk(trie: _Node, run: ModelRun, chooser: Chooser, penalised: bool = False) -> Any:
    """Descend `trie` feeding `run` the chosen tokens; the value of the leaf reached.
    `penalised`: the choices count toward the chooser's frequency penalty (verbs, names)."""
    node = trie
    while not node.terminal:
        branches = list(node.children)
        token = branches[0] if len(branches) == 1 else chooser.pick(
            run.logits(), torch.tensor(branches, dtype=torch.long), penalised)
        run.feed((token,))
        node = node.children[token]
    return node.value


class StepDecoder:
    """Writes a task's step lines with a causal LM, one grammar field at a time."""

    def __init__(self, model: Any, tokenizer: Any, options: DecodeOptions | None = None) -> None:
        self.model = model
        self.vocab = Vocabulary(tokenizer)
        self.options = options or DecodeOptions()
        self.run: ModelRun | None = None
        self.stats = DecodeStats()

    def decode(self, prompt: list[int], task: ConversionTask,
               generator: torch.Generator | None = None) -> str:
        """The step lines, as text ending in a newline. When the time limit stops the
        method early the last line is a '#' comment saying so (`parse_steps` skips it)."""
        began = time.perf_counter()
        self.stats = DecodeStats(prompt_tokens=len(prompt))
        run = self._start(prompt)
        chooser = Chooser(generator, self.options.temperature, self.options.frequency_penalty)
        v = self.vocab
        chooser.unpenalised = {v.separator[0], v.comma[0], v.arrow[0], v.newline, v.eos, *v.ids("#")[:1]}
        verbs = allowed_verbs(task.verbs)
        if not verbs:
            raise ValueError("the task allows no verb the grammar can spell")
        names = _Names(task)
        lines: list[str] = []
        seen: dict[tuple[str, tuple[str, ...], str], set[str]] = {}
        budget = line_budget(task, self.options.max_lines)
        pending = [_comment(number, text) for number, text in enumerate(task.instructions, start=1)]
        steps, here = 0, 0  # step lines in all, and under the current instruction
        while steps < budget:
            if time.perf_counter() - began > self.options.time_limit:
                lines.append(f"# stopped: the time limit of {self.options.time_limit:g} s was reached")
                break
            if pending and (not lines or here >= self.options.max_lines_per_instruction):
                run.feed(self.vocab.ids(pending[0] + "\n"))  # the first instruction, or a full one
                lines.append(pending.pop(0))
                here = 0
            may_end = steps > 0 and not pending and not names.unnamed
            if may_end and here >= self.options.max_lines_per_instruction and task.instructions:
                break  # the last instruction is full and nothing is left unnamed
            line = self._line(run, chooser, verbs, names, seen, may_end=may_end,
                              may_move_on=bool(pending) and here > 0,
                              comment=pending[0] if pending else "")
            if line is None:
                break
            if line.startswith("#"):
                lines.append(pending.pop(0))
                here = 0
                continue
            lines.append(line)
            steps, here = steps + 1, here + 1
        self.stats.output_tokens = len(run.tokens) - len(prompt)
        self.stats.seconds = time.perf_counter() - began
        return "".join(f"{line}\n" for line in lines)

    def _start(self, prompt: list[int]) -> ModelRun:
        """A run over `prompt`, reusing the last run's cache when it began the same way."""
        if self.run is not None and self.run.tokens[:len(prompt)] == prompt:
            self.run.rewind(len(prompt))
            self.run.stats = self.stats
        else:
            self.run = ModelRun(self.model, self.stats)
            self.run.feed(prompt)
        return self.run

    def _line(self, run: ModelRun, chooser: Chooser, verbs: list[str], names: _Names,
              seen: dict[tuple[str, tuple[str, ...], str], set[str]], may_end: bool,
              may_move_on: bool, comment: str = "") -> str | None:
        """One step line chosen field by field; "#" where the model moves on to the next
        instruction (`comment`, fed here), None where it ends the method."""
        v = self.vocab
        verb = walk(build_trie([(v.ids(verb) + v.separator, verb) for verb in verbs]
                               + ([((v.eos,), None)] if may_end else [])
                               + ([(v.ids("#"), "#")] if may_move_on else [])), run, chooser, True)
        if verb is None:
            return None
        if verb == "#":
            run.feed(v.ids(comment[1:] + "\n"))
            return comment
        objects: list[str] = []
        last = False
        while not last:
            foods = [n for n in names.live if n not in names.kitchen and n not in objects]
            candidates = foods if objects else [n for n in names.live if n not in objects]
            more = len(objects) + 1 < MAX_OBJECTS and len(foods) > 1  # one left after this
            # One action moves one utensil, but may take several foods: a kitchen object
            # stands alone, and a list goes on only while foods are left to add.
            name, last = walk(build_trie(
                (v.ids(" " + n) + d, (n, end)) for n in candidates
                for d, end in [(v.separator, True)] + ([(v.comma, False)] if more and n not in
                                                       names.kitchen else [])), run, chooser, True)
            objects.append(name)
        relation = walk(build_trie([(v.ids(" in") + v.separator, "in"),
                                    (v.ids(" on") + v.separator, "on")]), run, chooser)
        key = (verb, tuple(objects), relation)
        targets = [n for n in names.live if n not in seen.get(key, set())
                   and (n not in objects or (objects == [n] and n in names.kitchen))]
        if not targets:  # every target this line could name repeats an earlier line
            targets = [n for n in names.live if n not in objects] or names.live
        target, makes = walk(build_trie(
            (v.ids(" " + n) + d, (n, makes)) for n in targets
            for d, makes in (((v.newline,), False), (v.arrow, True))), run, chooser, True)
        product = None
        if makes:
            product = self._product(run, chooser, names.taken | {*objects, target})
            if product is None:  # no new name fitted: take the line back to its target
                run.rewind(len(run.tokens) - len(v.arrow))
                run.feed((v.newline,))
        seen.setdefault(key, set()).add(target)
        names.record(objects, target, product)
        line = f"{verb} | {', '.join(objects)} | {relation} | {target}"
        return line + (f" => {product}" if product else "")

    def _product(self, run: ModelRun, chooser: Chooser, taken: set[str]) -> str | None:
        """A new product name from word tokens, ended by the newline it feeds; None when
        no new name fits the token bound."""
        v, pieces = self.vocab, list[int]()
        newline = torch.tensor([v.newline], dtype=torch.long)
        while True:
            text = v.text(pieces).strip()
            allowed = []
            if len(pieces) < self.options.max_product_tokens and len(text) < _LAST_WORD_BEFORE:
                allowed.append(v.word_any if pieces else v.word_start)
            if pieces and _PRODUCT.match(text) and text not in taken \
                    and text.rsplit(" ", 1)[-1] not in _FUNCTION_WORDS:
                allowed.append(newline)
            if not allowed:
                run.rewind(len(run.tokens) - len(pieces))
                return None
            token = chooser.pick(run.logits(), torch.cat(allowed))
            run.feed((token,))
            if token == v.newline:
                return text
            pieces.append(token)

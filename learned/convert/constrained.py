"""Decoding held to the step-line grammar and to the names each instruction allows.

A small model, left alone, writes prose, verbs outside the list and swapped fields
(REFERENCE.md). Here it only ever chooses: at each field of a line the decoder lists the
strings allowed there, puts their tokens in a trie, and lets the model pick one token at a
time among the trie's branches, scoring only those tokens. Where a branch is the only
one, its token is fed without asking the model, so a forward pass is spent only on a real
choice.

The cook's instructions guide it one at a time: each is fed as a comment line
("# 3. Chop the onion.", which `parse_steps` skips), and the lines under it may use only
what that instruction talks about (`mentions`): its verbs and the moves its work needs;
the ingredients it names (or the products they went into), the products made so far, and
the kitchen objects it names or its work needs. Within that the model decides the
structure: which thing is the object and which the target, the relation, how many lines,
whether a line makes a product and which of the names the text offers it takes. Kitchen
facts narrow each field: a switch line names one appliance as object and target; a
utensil moves alone, onto an appliance; a cut is on a board, heat is in a pan, pot or
tray, a mix in a vessel; the relation is the one the targets allow.

An instruction's lines end when its own verb has been written and every ingredient it
names has been named, when the model moves on (once every ingredient it names has been
named), or at `max_lines_per_instruction`. Ingredients no instruction names are added at the end, one
line each, with the model choosing the verb and the target. Attempt 0 takes the most
likely branch at every choice; a sampled attempt draws from the branches' probabilities
with a seeded generator.
"""

from __future__ import annotations

import inspect
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import torch

from domains.errors import InvalidInputError
from domains.skills import MOVING_SKILLS
from domains.steps import MAX_NAME_CHARS, MAX_OBJECTS, ConversionTask, normal_name, parse_step
from learned.convert.kitchen_words import (
    APPLIANCES,
    HEATED_IN_OVEN,
    HEATED_ON_STOVE,
    category,
    relation_to,
)
from learned.convert.mentions import Mentions, read_instruction, skills_of
from learned.convert.names import add_verb
from learned.convert.rules import clean_name
from learned.convert.words import followed, name_words

_MAX_COMMENT_CHARS = 200
_MIXED_IN = frozenset({"bowl", "pot", "pan", "tray", "cup", "blender", "container"})


@dataclass
class DecodeOptions:
    """How far a constrained decoding may go, and how a sampled attempt samples."""

    temperature: float = 0.8       # for attempts after the first; attempt 0 is greedy
    max_lines: int = 40            # ceiling on the line budget `line_budget` gives a task
    max_lines_per_instruction: int = 5  # step lines under one of the cook's instructions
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
    cache of the prefix (a sampled attempt, or the next recipe, reuses the prompt's).
    `logits(allowed)` scores only the allowed tokens: the body's last hidden state times
    their rows of the output layer, not the whole vocabulary's.
    """

    def __init__(self, model: Any, stats: DecodeStats) -> None:
        self.model = model
        self.stats = stats
        self.tokens: list[int] = []
        self.cache: Any = None
        self.cached = 0          # tokens the cache holds
        self.hidden: torch.Tensor | None = None
        # transformers 5 renamed `past_key_values` to `cache` (5.2x); take what the model reads.
        parameters = inspect.signature(model.forward).parameters
        self.cache_keyword = "cache" if "cache" in parameters else "past_key_values"
        body = getattr(model, "base_model", model)
        head = model.get_output_embeddings() if hasattr(model, "get_output_embeddings") else None
        self.body, self.head = (body, head) if body is not model and head is not None else (None, None)

    def feed(self, tokens: Iterable[int]) -> None:
        self.tokens.extend(tokens)
        self.hidden = None

    def logits(self, allowed: torch.Tensor | None = None) -> torch.Tensor:
        """The model's next-token logits after every token fed so far: of `allowed` (in
        its order), or of the whole vocabulary."""
        if self.hidden is None:
            pending = torch.tensor([self.tokens[self.cached:]], dtype=torch.long)
            if self.body is not None:
                out = self.body(input_ids=pending, use_cache=True, **{self.cache_keyword: self.cache})
                self.hidden = out.last_hidden_state[0, -1]
            else:
                out = self.model(input_ids=pending, use_cache=True, logits_to_keep=1,
                                 **{self.cache_keyword: self.cache})
                self.hidden = out.logits[0, -1].float()
            self.cache, self.cached = getattr(out, self.cache_keyword), len(self.tokens)
            self.stats.forward_passes += 1
        if self.head is None:
            return self.hidden if allowed is None else self.hidden[allowed]
        weight, bias = self.head.weight, getattr(self.head, "bias", None)
        if allowed is not None:
            weight, bias = weight[allowed], bias[allowed] if bias is not None else None
        return torch.nn.functional.linear(self.hidden, weight, bias).float()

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
        self.hidden = None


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

    def pick(self, scores: torch.Tensor, allowed: torch.Tensor, penalised: bool = False) -> int:
        """One of `allowed`, whose logits are `scores`; with `penalised`, each earlier
        penalised pick of a token lowers its logit by `frequency_penalty` (OpenAI's
        frequency penalty), and this pick counts."""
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
    """A tokenizer's view for the decoder: strings' tokens (cached) and the delimiters."""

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

    def ids(self, text: str) -> tuple[int, ...]:
        if text not in self._ids:
            self._ids[text] = tuple(self.tokenizer.encode(text, add_special_tokens=False))
        return self._ids[text]


class _Names:
    """The names a line may use now, what each ingredient became, the ones not named yet."""

    def __init__(self, task: ConversionTask) -> None:
        self.kitchen = {normal_name(k) for k in task.kitchen}
        self.live = list(dict.fromkeys(n for n in map(normal_name, task.allowed_names())
                                       if spellable(n)))
        self.taken = set(self.live)
        self.unnamed = [n for n in dict.fromkeys(map(normal_name, task.ingredients)) if n in self.taken]
        self.products: list[str] = []
        self.became: dict[str, str] = {}
        self.where: dict[str, str] = {}   # thing -> the place a line moved it to
        self.on: set[str] = set()         # appliances switched on
        if not self.live:
            raise ValueError("the task allows no name the grammar can spell")

    def now(self, name: str) -> str:
        """What `name` is now: the product it went into, followed to the end."""
        return followed(name, self.became)

    def record(self, verb: str, objects: list[str], target: str, product: str | None) -> None:
        self.unnamed = [n for n in self.unnamed if n not in {*objects, target}]
        skills = skills_of(verb)
        if skills == ("switch",):
            self.on.update(objects)
        elif set(skills) & MOVING_SKILLS:
            self.where.update((o, target) for o in objects)
        if product is None:
            return
        self.where[product] = target if target in self.kitchen else self.where.get(target, target)
        used = {o for o in (*objects, target) if o not in self.kitchen}
        self.live = [n for n in self.live if n not in used] + [product]
        self.became.update((u, product) for u in used)
        self.taken.add(product)
        self.products.append(product)


@dataclass
class _Scope:
    """What the lines under one instruction may name, and what they have named."""

    verbs: list[str]
    own: set[str]
    foods: list[str]         # ingredients it names
    kitchen: list[str]
    refers_back: bool
    product_words: tuple[str, ...] = ()
    closing: bool = False    # the closing lines: their objects are the unnamed ingredients
    named: set[str] = field(default_factory=set)
    own_done: bool = False
    lines: int = 0

    @classmethod
    def of(cls, mentions: Mentions, verbs: list[str], kitchen: set[str]) -> _Scope:
        allowed = [v for v in mentions.verbs if v in verbs] or verbs
        return cls(allowed, set(mentions.own) & set(allowed) or set(allowed), list(mentions.foods),
                   [k for k in mentions.kitchen if k in kitchen], mentions.refers_back,
                   mentions.product_words)

    def named_all(self, names: _Names) -> bool:
        """Every ingredient it names has been named under it (or what it became)."""
        return all(f in self.named or names.now(f) in self.named for f in self.foods)

    def done(self, names: _Names) -> bool:
        """Its own verb is written and every ingredient it names has been named."""
        return self.own_done and self.named_all(names)


def walk(trie: _Node, run: ModelRun, chooser: Chooser, penalised: bool = False) -> Any:
    """Descend `trie` feeding `run` the chosen tokens; the value of the leaf reached.
    `penalised`: the choices count toward the chooser's frequency penalty (verbs, names)."""
    node = trie
    while not node.terminal:
        branches = list(node.children)
        if len(branches) == 1:
            token = branches[0]
        else:
            allowed = torch.tensor(branches, dtype=torch.long)
            token = chooser.pick(run.logits(allowed), allowed, penalised)
        run.feed((token,))
        node = node.children[token]
    return node.value


def _only(names: list[str], keep: Any) -> list[str]:
    """The names `keep` accepts, else all of them: a kitchen fact narrows, never empties."""
    return [n for n in names if keep(n)] or names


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
        kitchen = set(names.kitchen)
        scopes = [(_comment(n, text), _Scope.of(read_instruction(text, task), verbs, kitchen))
                  for n, text in enumerate(task.instructions, start=1)]
        lines: list[str] = []
        seen: dict[tuple[str, tuple[str, ...], str], set[str]] = {}
        budget = line_budget(task, self.options.max_lines)
        steps = 0
        for index, (comment, scope) in enumerate([*scopes, (None, None)]):
            if scope is None:  # the ingredients no instruction named
                if not names.unnamed:
                    break
                comment, scope = "# the ingredients the steps did not name", self._rest(names, verbs)
            run.feed(v.ids(comment + "\n"))
            lines.append(comment)
            limit = len(scope.foods) + 1 if index == len(scopes) else self.options.max_lines_per_instruction
            while steps < budget and scope.lines < limit and not scope.done(names) \
                    and time.perf_counter() - began <= self.options.time_limit:
                line = self._line(run, chooser, scope, names, seen, task.title,
                                  may_move_on=scope.lines > 0 and index < len(scopes)
                                  and scope.named_all(names))
                if line is None:
                    break
                lines.append(line)
                steps, scope.lines = steps + 1, scope.lines + 1
            if time.perf_counter() - began > self.options.time_limit:
                lines.append(f"# stopped: the time limit of {self.options.time_limit:g} s was reached")
                break
            if steps >= budget:
                break
        self.stats.output_tokens = len(run.tokens) - len(prompt)
        self.stats.seconds = time.perf_counter() - began
        return "".join(f"{line}\n" for line in lines)

    def _rest(self, names: _Names, verbs: list[str]) -> _Scope:
        """The scope of the closing lines: the unnamed ingredients, moved as each asks (or
        placed) into a vessel or onto a product already there."""
        moves = [add_verb(n, False, False) for n in names.unnamed] + ["place"]
        allowed = [m for m in dict.fromkeys(moves) if m in verbs] or verbs
        vessels = [k for k in names.kitchen if category(k) not in APPLIANCES | {"board"}
                   and k not in ("knife", "spoon", "ladle", "whisk", "spatula", "grater", "peeler",
                                 "fork", "bread knife")]
        return _Scope(allowed, set(allowed), list(names.unnamed), vessels, False, closing=True)

    def _start(self, prompt: list[int]) -> ModelRun:
        """A run over `prompt`, reusing the last run's cache over the prefix they share
        (a sampled attempt shares the whole prompt, the next recipe the system message)."""
        if self.run is not None:
            shared = 0
            for mine, theirs in zip(self.run.tokens, prompt, strict=False):
                if mine != theirs:
                    break
                shared += 1
            if shared > 1:
                self.run.rewind(shared)
                self.run.stats = self.stats
                self.run.feed(prompt[shared:])
                return self.run
        self.run = ModelRun(self.model, self.stats)
        self.run.feed(prompt)
        return self.run

    def _foods(self, scope: _Scope, names: _Names) -> list[str]:
        """The food names a line under `scope` may use: the ingredients it names (or what
        they became), the products made so far, and where it names none of those, every
        live food."""
        live = set(names.live)
        mentioned = [names.now(f) for f in scope.foods if names.now(f) in live]
        if scope.closing:
            return [n for n in names.unnamed if n in live]
        made = [p for p in reversed(names.products) if p in live]
        found = list(dict.fromkeys(mentioned + made))
        return found or [n for n in names.live if n not in names.kitchen]

    def _line(self, run: ModelRun, chooser: Chooser, scope: _Scope, names: _Names,
              seen: dict[tuple[str, tuple[str, ...], str], set[str]], title: str,
              may_move_on: bool) -> str | None:
        """One step line chosen field by field; None where the model moves on."""
        v = self.vocab
        kitchen = [k for k in scope.kitchen if k in names.live]
        off = [k for k in kitchen or names.kitchen if category(k) in APPLIANCES and k not in names.on]
        verbs = [verb for verb in scope.verbs if skills_of(verb) != ("switch",) or off] or scope.verbs
        verb = walk(build_trie([(v.ids(verb) + v.separator, verb) for verb in verbs]
                               + ([(v.ids("#"), None)] if may_move_on else [])), run, chooser, True)
        if verb is None:
            run.rewind(len(run.tokens) - len(v.ids("#")))
            return None
        skills = skills_of(verb)
        foods = self._foods(scope, names)
        if skills == ("switch",):
            appliances = off or [k for k in names.kitchen if category(k) in APPLIANCES]
            objects = [walk(build_trie((v.ids(" " + a) + v.separator, a) for a in appliances), run, chooser)]
            return self._finish(run, chooser, verb, objects, "on", objects, (), names, seen, scope, title)
        utensils = [k for k in kitchen if category(k) not in APPLIANCES] if "pick-and-place" in skills else []
        moves = bool(set(skills) & {"pick-and-place", "pour", "scoop", "sprinkle"})
        # a list goes on with foods not yet placed anywhere (a move must move each thing)
        later = [f for f in foods if not moves or names.where.get(f) is None]
        objects: list[str] = []
        last = False
        while not last:
            candidates = [n for n in (later if objects else foods + utensils) if n not in objects] \
                or [n for n in names.live if n not in objects]
            more = len(objects) + 1 < MAX_OBJECTS and len([f for f in later if f not in objects]) > 1
            name, last = walk(build_trie(
                (v.ids(" " + n) + d, (n, end)) for n in candidates
                for d, end in [(v.separator, True)] + ([(v.comma, False)] if more and n not in
                                                       names.kitchen else [])), run, chooser, True)
            objects.append(name)
        targets = self._targets(skills, objects, foods, kitchen, names) \
            or [n for n in names.live if n not in objects] or names.live
        if moves:  # a move must move
            targets = _only(targets, lambda t: all(names.where.get(o) != t for o in objects))
        key_targets = {t: relation for t in targets
                       for relation in [relation_to(t) if t in names.kitchen else "on"]}
        relation = walk(build_trie((v.ids(" " + r) + v.separator, r)
                                   for r in sorted(set(key_targets.values()))), run, chooser)
        targets = [t for t in targets if key_targets[t] == relation]
        fresh = [t for t in targets if t not in seen.get((verb, tuple(objects), relation), set())]
        return self._finish(run, chooser, verb, objects, relation, fresh or targets,
                            scope.product_words if set(skills) & {"mix", "heat"} else None,
                            names, seen, scope, title)

    def _targets(self, skills: tuple[str, ...], objects: list[str], foods: list[str],
                 kitchen: list[str], names: _Names) -> list[str]:
        """Where a line's objects may go, by kitchen facts (see the module's docstring)."""
        if objects[0] in names.kitchen:  # a utensil goes onto or into an appliance
            places = [k for k in kitchen if category(k) in APPLIANCES and k != objects[0]]
            return places or [k for k in names.kitchen if category(k) in ("stove", "oven")] or kitchen
        vessels = [k for k in kitchen if category(k) not in APPLIANCES]
        if not vessels:
            vessels = [k for k in names.kitchen if category(k) in _MIXED_IN]
        if "cut" in skills:
            return _only(vessels, lambda k: category(k) == "board")
        if "heat" in skills:  # a pan, a pot, a tray, or an appliance that holds the food
            held = [k for k in kitchen if category(k) in ("toaster", "microwave")]
            return _only(vessels + held, lambda k: category(k) in HEATED_ON_STOVE | HEATED_IN_OVEN
                         | {"toaster", "microwave"})
        if "mix" in skills:
            return _only(vessels, lambda k: category(k) in _MIXED_IN)
        return vessels + [f for f in foods if f not in objects]

    def _finish(self, run: ModelRun, chooser: Chooser, verb: str, objects: list[str], relation: str,
                targets: list[str], product_words: tuple[str, ...] | None, names: _Names,
                seen: dict[tuple[str, tuple[str, ...], str], set[str]], scope: _Scope,
                title: str) -> str:
        """The line's target, and its product where the line may make one, then the
        bookkeeping: what is live, what the instruction has named."""
        v = self.vocab
        products = self._products(objects, product_words, names, title) if product_words is not None else []
        target, makes = walk(build_trie(
            (v.ids(" " + t) + d, (t, makes)) for t in targets
            for d, makes in [((v.newline,), False)] + ([(v.arrow, True)] if products else [])),
            run, chooser, True)
        product = None
        if makes:
            product = walk(build_trie((v.ids(" " + p) + (v.newline,), p) for p in products), run, chooser)
        seen.setdefault((verb, tuple(objects), relation), set()).add(target)
        names.record(verb, objects, target, product)
        scope.named |= {*objects, target}
        scope.own_done = scope.own_done or verb in scope.own
        line = f"{verb} | {', '.join(objects)} | {relation} | {target}"
        return line + (f" => {product}" if product else "")

    @staticmethod
    def _products(objects: list[str], words: tuple[str, ...], names: _Names, title: str) -> list[str]:
        """The names a product of `objects` may take: the dish's (from the title), the
        main object's with each product word the instruction says, "<main> mixture";
        never one already taken."""
        main = " ".join(w for w in objects[0].split() if w != "mixture") or objects[0]
        offered = [clean_name(title), *(f"{main} {w}" for w in words
                                        if w not in name_words(main)), f"{main} mixture"]
        return [p for p in dict.fromkeys(offered) if p and spellable(p) and len(p) <= MAX_NAME_CHARS
                and p not in names.taken and p not in objects]

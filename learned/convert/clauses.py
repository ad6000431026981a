"""A recipe's steps cut into clauses, each one cooking verb and the words it governs.

A sentence is cut at ";" and then before every verb that starts a verb phrase: the first
word of the sentence, or a word after ",", "and", "then", "or", "to" or an adverb ("When
hot, stir in the garlic and cook until soft" is "stir in the garlic" and "cook until soft").
A verb is a word of the motion lexicon (`domains.motions`, lemmatised) in its base form, so
that "chopped onion" and "over medium heat" name no step, or a cook's verb the lexicon lacks
(`EXTRA_VERBS`), or a phrase ("bring to a boil", "let the dough rest", "set aside").
Words after "until", "for", "while", ... describe when to stop, not what to do: they stay
in the clause's `tail` (where "until a dough forms" names a product) but are no objects.
A step's heading ("Brown the butter: Place the butter in a pan ...") names the work the
step then describes, so it is read past; a step that is an aside ("Note: ...", "Tip:
...", "Optional: ...") is no work of the recipe and is left out.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from domains.motions import LEXICON, WAITS, lemma, read_motion
from learned.convert.words import sentences, tokens

# Cooks' verbs the lexicon lacks or reads otherwise, and the lexicon verb each is written as.
EXTRA_VERBS = {
    "puree": "blend", "pulse": "blend", "whip": "beat", "cream": "beat", "incorporate": "mix",
    "scatter": "sprinkle", "dredge": "coat", "top": "top", "lay": "place", "return": "place",
    "drop": "place", "reheat": "heat", "brown": "cook", "blanch": "boil", "braise": "simmer",
    "caramelize": "cook", "char": "cook", "grease": "brush", "crumble": "break",
    "chill": "refrigerate", "stand": "sit", "remove": "remove", "set": "set",
    "divide": "divide", "stir-fry": "stir-fry", "deep-fry": "fry", "pan-fry": "fry",
    "spray": "spray", "zest": "zest", "halve": "halve", "quarter": "quarter", "cube": "cube",
    "shred": "shred", "trim": "trim", "core": "core", "crush": "crush", "layer": "layer",
    "rub": "rub", "glaze": "glaze", "frost": "frost", "flatten": "flatten", "skim": "skim",
    "scrape": "scrape", "poach": "poach", "scramble": "scramble", "julienne": "julienne",
}
# Words that start a verb phrase without naming a robot step: they end the clause before.
NON_STEP_VERBS = frozenset("""reduce continue repeat taste adjust enjoy use make let allow
leave bring discard lift swirl dissolve line mist check keep turn wipe pat flip""".split())
WAIT_VERBS = WAITS | {"chill", "stand"}
# After these a word is a verb only if it is one (never a noun of a phrase before).
_BEFORE_VERB = frozenset({",", ";", ":", "and", "then", "or", "to", "also", "just", "please",
                          "immediately", "carefully", "gently", "slowly", "quickly", "again",
                          "now", "next", "finally", "first", "lightly", "constantly"})
# Words that end what a verb acts on: the rest says when or how, not what.
TAIL_WORDS = frozenset("""until for while when if so before after as at about because
unless till""".split())
_PHRASES: tuple[tuple[tuple[str, ...], str], ...] = (
    (("bring", "to", "a", "boil"), "boil"), (("bring", "to", "boil"), "boil"),
    (("bring", "to", "a", "simmer"), "simmer"), (("bring", "to", "simmer"), "simmer"),
    (("set", "aside"), "set aside"), (("turn", "on"), "turn on"),
    (("stir", "fry"), "stir-fry"), (("deep", "fry"), "fry"), (("pan", "fry"), "fry"),
)
# Nouns that are verbs too ("add the milk and cream"): after "and", "or" or "," such a word
# is a verb only when an object or a preposition follows it ("and cream the butter").
AMBIGUOUS = frozenset("""cream top core cube quarter roll toast rest dust brush spray layer
drop set return stand pit zest season cover heat""".split())
_AFTER_AMBIGUOUS_VERB = frozenset("""the a an it them this these everything all in into with
on onto over until together""".split())
# Fillers that would read as a verb phrase ("season to taste").
_FILLERS = re.compile(r"\b(?:to taste|as needed|if needed|if desired|if using|as desired)\b")
_LET = frozenset({"let", "allow", "leave"})
# "bring a pot of water to a boil": the heating and, between, what it heats
_BRING_ENDS = ((("to", "a", "boil"), "boil"), (("to", "boil"), "boil"),
               (("to", "a", "simmer"), "simmer"), (("to", "simmer"), "simmer"))
_BRING_REACH = 8
# Places that end an object in a gapped pair ("the lettuce on the bread and the tomato on ...").
_GAP_PLACES = frozenset({"on", "onto", "over", "atop", "in", "into"})
# Where the objects two verbs share end: the rest of the phrase is the second verb's own.
_SHARED_ENDS = frozenset({"in", "into", "on", "onto", "over", "to", "with", "from", "using",
                          "by", ","})
# Words that open a sentence with the place its first step works in.
OPENERS = frozenset({"in", "into", "on", "using", "with"})
_LET_REACH = 5  # "let the dough rest": the wait verb within this many words of "let"
# A step's leading heading: a few plain words and a colon ("For the dressing:").
_HEADING = re.compile(r"^\s*([A-Za-z][A-Za-z&'\- ]{0,40}):\s+(?=\S)")
_HEADING_WORDS = 6
_ASIDES = frozenset({"note", "notes", "tip", "tips", "optional", "optional step", "variation", "variations",
                     "storage", "make ahead", "to store", "serving suggestion"})


@dataclass(frozen=True)
class Clause:
    """One verb phrase: `verb` (a lexicon verb, a wait or an extra verb), `words` it acts on
    (objects and prepositional phrases, with "," and "and"), `tail` (words after "until"
    and the like), `sentence` (the whole sentence, for products it names)."""

    verb: str
    words: tuple[str, ...]
    tail: tuple[str, ...] = ()
    sentence: str = ""

    @property
    def is_wait(self) -> bool:
        return self.verb in WAIT_VERBS or self.verb == "set aside"


def verb_of(word: str) -> str | None:
    """The verb `word` is in its base form, or None: "whisk" -> "whisk", "stir" -> "stir",
    "chopped" -> None (a participle names a state, not a step)."""
    if word in EXTRA_VERBS:
        return EXTRA_VERBS[word]
    if word in NON_STEP_VERBS:
        return ""
    if lemma(word) != word:
        return None
    if word in LEXICON or word in WAITS:
        return word if read_motion(word) is not None else None
    return None


def _verb_at(words: list[str], i: int, loose: bool = False, tail: bool = False
             ) -> tuple[str, int, tuple[str, ...]] | None:
    """(verb, words it spans, words it carries as objects) for a verb starting at `i`;
    `loose`: any word before it will do (after an opening place); `tail`: the words
    before it since the last verb say when to stop ("until the butter begins to melt"),
    where a verb after "to" or right after "until" is the state awaited, not a step
    ("until just set")."""
    before = words[i - 1] if i > 0 else ""
    if i > 0 and not loose and before not in _BEFORE_VERB and not before.endswith("ly"):
        return None
    if tail and before in _AWAITING:
        return None
    for phrase, meaning in _PHRASES:
        if tuple(words[i:i + len(phrase)]) == phrase:
            return meaning, len(phrase), ()
    if i > 0 and words[i] in AMBIGUOUS and words[i - 1] in ("and", "or", ",") \
            and (i + 1 >= len(words) or words[i + 1] not in _AFTER_AMBIGUOUS_VERB):
        return None
    if words[i] == "bring":
        for j in range(i + 1, min(i + 1 + _BRING_REACH, len(words))):
            for end, meaning in _BRING_ENDS:
                if tuple(words[j:j + len(end)]) == end:
                    return meaning, j + len(end) - i, tuple(words[i + 1:j])
            if words[j] in (",", ";"):
                break
    if words[i] in _LET:
        for j in range(i + 1, min(i + 1 + _LET_REACH, len(words))):
            waits = verb_of(words[j])
            if waits and (waits in WAIT_VERBS or waits == "sit"):
                return waits, j + 1 - i, tuple(words[i + 1:j])
            if words[j] in (",", ";"):
                break
    verb = verb_of(words[i])
    return (verb, 1, ()) if verb is not None else None


# Words after which a tail's verb names the state awaited: "begins to melt", "until set".
_AWAITING = frozenset({"to", "until", "just", "almost", "barely", "nearly"})


def _in_tail(words: list[str]) -> bool:
    """The clause's words end in a tail ("until it begins"): a tail word after the last
    comma."""
    comma = max((k for k, w in enumerate(words) if w == ","), default=-1)
    return any(w in TAIL_WORDS for w in words[comma + 1:])


def split_sentence(sentence: str) -> list[Clause]:
    """The clauses of one sentence (see the module's docstring); a verb in NON_STEP_VERBS
    ends the clause before it and starts none. A sentence that opens with a place ("In a
    large bowl, whisk ...", "In a skillet combine ...") gives that place to its first
    clause, and its first verb needs no comma before it."""
    clauses: list[Clause] = []
    for part in _FILLERS.sub(" ", " ".join(tokens(sentence))).split(";"):
        words = part.split()
        opener: list[str] = []
        current: tuple[str, list[str], tuple[str, ...]] | None = None
        sharing: list[int] = []  # clauses whose object is the next one's ("peel and chop")
        start = len(clauses)
        i = 0
        while i < len(words):
            tail = current is not None and _in_tail(current[1])
            found = _verb_at(words, i, loose=bool(opener) and current is None and not clauses,
                             tail=tail)
            if found is None:
                if current is not None:
                    current[1].append(words[i])
                elif not clauses and (opener or words[i] in OPENERS):
                    opener.append(words[i])
                i += 1
                continue
            if current is not None:
                if current[1] in (["and"], ["or"]):
                    sharing.append(len(clauses))
                clauses.append(_clause(current, sentence, opener))
                opener = []
            verb, span, carried = found
            current = (verb, list(carried), ()) if verb else None
            i += span
        if current is not None:
            clauses.append(_clause(current, sentence, opener))
        for index in reversed(sharing):  # right to left: "peel, core and slice" chains
            if index + 1 < len(clauses) and index >= start and not clauses[index].words:
                clauses[index] = _shared(clauses[index], clauses[index + 1])
    return clauses


def _shared(clause: Clause, following: Clause) -> Clause:
    """A verb joined by "and" to the next one, with nothing of its own, acts on the next
    one's objects ("peel and chop the onion" peels the onion): its words up to the first
    preposition that names a place or a partner."""
    cut = next((k for k, w in enumerate(following.words) if w in _SHARED_ENDS), len(following.words))
    return Clause(clause.verb, following.words[:cut], clause.tail, clause.sentence)


def _clause(current: tuple[str, list[str], tuple[str, ...]], sentence: str,
            opener: list[str]) -> Clause:
    """The clause, its opening place (if any) set after its objects as one more phrase."""
    verb, words, _ = current
    while words and words[-1] in (",", "and", "then", "or", "to"):
        words.pop()
    cut = next((k for k, w in enumerate(words) if w in TAIL_WORDS), len(words))
    place = [",", *(w for w in opener if w != ",")] if opener else []
    return Clause(verb, tuple(words[:cut] + place), tuple(words[cut:]), sentence)


def gapped(clause: Clause) -> list[Clause]:
    """A clause whose verb governs two object-and-place pairs joined by "and" ("lay the
    lettuce on the bread and the tomato on the lettuce"): one clause a pair, the verb
    understood in the second (gapping); the clause itself when it has no such pair."""
    words = clause.words
    for k, word in enumerate(words):
        if word != "and" or k + 2 >= len(words):
            continue
        before = [w for w in words[1:k] if w in _GAP_PLACES]
        after = [i for i, w in enumerate(words[k + 1:], start=k + 1) if w in _GAP_PLACES]
        if before and after and after[0] > k + 1 and "," not in words[k + 1:after[0]]:
            first = Clause(clause.verb, words[:k], (), clause.sentence)
            return [first, *gapped(Clause(clause.verb, words[k + 1:], clause.tail, clause.sentence))]
    return [clause]


def split_clauses(steps: tuple[str, ...]) -> list[Clause]:
    """Every clause of a recipe's steps, in order (a gapped pair split, `gapped`), headings
    read past and asides left out (`without_heading`)."""
    steps = tuple(filter(None, map(without_heading, steps)))
    return [part for sentence in sentences(steps) for clause in split_sentence(sentence)
            for part in gapped(clause)]


def without_heading(step: str) -> str:
    """`step` less its heading ("Brown the butter: ..."); "" for an aside ("Tip: ...")."""
    found = _HEADING.match(step)
    if found is None or len(found.group(1).split()) > _HEADING_WORDS:
        return step
    if " ".join(found.group(1).lower().split()) in _ASIDES:
        return ""
    return step[found.end():]

"""The work an ingredient line asks before the steps begin: "1 onion, diced".

A recipe's ingredient list says how each ingredient comes to the steps ("chopped",
"peeled and diced", "cut into strips"), and its steps then take that for done ("add the
onion"). A kitchen starts from whole ingredients, so a cook does that work first, on the
cutting board, and melts or toasts what the list says is melted or toasted.
`note_cuts` reads a line's note into the cuts it asks, in the note's
order, each as the lexicon verbs that can do it, best first: "shredded" is grating for a
carrot or cheese, tearing for cooked chicken, cutting for a cabbage, whichever the
ingredient affords; `note_heat` reads the heating. Words that name a state rather than
work ("softened", "drained", "divided") ask none; "crushed" (garlic pressed, tomatoes
bought crushed) is read as none, since it names no one cut.
"""

from __future__ import annotations

from learned.convert.words import tokens

# participle in a note -> the cutting verbs that do it, best first
_CUT_WORDS: dict[str, tuple[str, ...]] = {
    "chopped": ("chop", "cut"), "diced": ("dice", "chop", "cut"), "cubed": ("dice", "cut"),
    "minced": ("mince", "chop"), "sliced": ("slice", "cut"), "julienned": ("slice", "cut"),
    "grated": ("grate",), "zested": ("grate",), "shredded": ("grate", "tear", "cut"),
    "cut": ("cut",), "halved": ("cut",), "quartered": ("cut",), "peeled": ("peel",),
    "torn": ("tear",), "broken": ("break",), "crumbled": ("break", "tear"),
}

# participle in a note -> the heating verb that does it
_HEAT_WORDS = {"melted": "melt", "toasted": "toast", "warmed": "warm"}


def note_cuts(note: str | None) -> tuple[tuple[str, ...], ...]:
    """The cuts `note` asks for, in its order, each as candidate verbs best first
    (`(("peel",), ("dice", "chop", "cut"))` for "peeled and diced"); empty for none."""
    found: list[tuple[str, ...]] = []
    for word in tokens(note or ""):
        verbs = _CUT_WORDS.get(word)
        if verbs is not None and verbs not in found:
            found.append(verbs)
    return tuple(found)


def note_heat(note: str | None) -> str | None:
    """The heating `note` asks for, done after its cuts ("chopped and toasted"), or None."""
    return next((_HEAT_WORDS[w] for w in tokens(note or "") if w in _HEAT_WORDS), None)

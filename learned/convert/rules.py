"""The rule-based converter: a recipe's text to step lines, by lexicon and kitchen facts.

The baseline the language-model backends are measured against. It reads the steps clause
by clause (`learned.convert.clauses`), follows where every thing is as a cook would (what
lies in which bowl, what is on the stove, what was made last), and writes each clause as
the lines a robot needs:

- moving verbs ("add", "pour", "sprinkle", "transfer") move the named things to the named
  place, else into the vessel last worked in; "add" is written as the motion the thing
  asks for (an egg cracked, salt sprinkled, milk poured, butter placed);
- mixing verbs move what they name into the vessel, then mix all it holds; two things or
  more make a product, "<the text's word>" ("batter", "dough", "sauce") when the sentence
  names one, else "<first ingredient> mixture"; the last mixing is the dish, named for the
  title, unless a heating follows it;
- cutting works on the cutting board (the thing is placed there first); the cuts the
  ingredient list asks ("1 onion, diced") are done there before the ingredient's first
  use, unless the text cuts it itself, and what it says is melted or toasted is heated
  then too (`learned.convert.preparations`);
- heating works in the vessel the thing is in, else the one named, else the verb's own
  (a frying pan to fry, a pot to boil, a baking pan to bake); a pan or pot is set on the
  stove and the stove turned on, a baking pan goes into the preheated oven, bread into the
  toaster. "Preheat the oven" is a switch. A heating makes no new thing (the batter is
  baked under its name); a heating that names nothing cooks what is not cooked yet, and one
  that would change nothing is not written;
- waits ("let rest", "chill", "set aside") are wait lines where the thing lies; "chill" is
  written "refrigerate", since the motion lexicon reads "chill" as a move;
- "it", "them", "the mixture", "the batter", the dish's own words name the thing last
  made or moved; "the dry ingredients" the dry ones not yet used, or the mixture of them.

An ingredient the text never names is added where its kind suggests (a seasoning
sprinkled, a liquid poured, anything else placed, into the vessel the dish is made in)
with a `#` comment saying so. No line names anything outside the task's ingredients, its
kitchen and the products earlier lines define; a line that would not parse is dropped
(with a comment). The output is the same for every `attempt`: a rule has no second
reading, so a caller gains nothing from asking it again. A recipe with nothing to write
(no ingredient, and no step naming a thing) is refused with InvalidInputError naming it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from domains.cooking.catalogue import Ingredient
from domains.errors import InvalidInputError
from domains.kinds import VESSEL_WORDS
from domains.motions import LEXICON, WAITS, read_motion
from domains.skills import MOVING_SKILLS, SKILLS
from domains.steps import MAX_OBJECTS, ConversionTask, StepLine, format_steps, parse_step
from learned.convert.clauses import Clause, split_clauses
from learned.convert.kitchen_words import (
    APPLIANCES,
    HEATED_IN_OVEN,
    HEATED_INSIDE,
    HEATED_ON_STOVE,
    WORKED_IN,
    category,
    relation_to,
)
from learned.convert.names import (
    EXACT,
    KIND_WORDS,
    PLACE_WORDS,
    PRODUCT_WORDS,
    WHOLE_NAME,
    add_verb,
    affords,
    best_name,
    entry_of,
    is_dry,
    is_seasoning,
    kitchen_object,
)
from learned.convert.preparations import note_cuts, note_heat
from learned.convert.words import followed, name_words, tokens

MAX_TEXT_CHARS = 20_000  # longer instructions are cut here: the time a recipe takes is bounded
MAX_LINES = 400
# The vessel a kind of work is done in when the text names none, best first.
DEFAULT_VESSEL = {"mix": ("mixing bowl", "large bowl", "small bowl"),
                  "cut": ("cutting board",), "serve": ("plate", "serving plate"),
                  "fry": ("frying pan", "saucepan", "pot"), "boil": ("pot", "saucepan"),
                  "bake": ("baking pan", "baking dish"), "melt": ("saucepan", "frying pan"),
                  "microwave": ("mixing bowl", "small bowl")}
# What a stirring waits for that only heat brings about ("stir until set", "until thick").
DONE_WORDS = frozenset("set cooked thickened thick golden browned bubbly done tender melted "
                       "heated warm hot boiling simmering reduced crisp crispy opaque wilted".split())
# The kind of vessel each heating verb works in (a key of DEFAULT_VESSEL).
HEAT_DEFAULT = {"fry": "fry", "saute": "fry", "sear": "fry", "toast": "fry", "cook": "fry",
                "scramble": "fry", "stir-fry": "fry", "brown": "fry", "heat": "fry",
                "warm": "melt", "boil": "boil", "simmer": "boil", "poach": "boil",
                "steam": "boil", "bake": "bake", "roast": "bake", "broil": "bake",
                "melt": "melt", "microwave": "microwave", "grill": "fry"}
_MOVE_VERBS = frozenset({"add", "place", "put", "transfer", "move", "layer", "arrange",
                         "stack", "remove", "set", "top", "divide"})
_ON_FOOD_VERBS = frozenset({"sprinkle", "season", "garnish", "dust", "spread", "brush", "coat",
                            "drizzle", "top", "spray", "glaze", "frost", "rub", "layer"})
_TARGET_PREPS = ("into", "in", "to", "onto", "on", "over", "among", "between", "inside",
                 "atop", "across", "around", "through", "under", "throughout")
_PREPS = frozenset(_TARGET_PREPS) | {"with", "from", "off", "using", "by", "without", "like"}
_ON_PREPS = frozenset({"on", "onto", "over", "atop"})  # a thing laid on food, not in its vessel
_PARTICLES = frozenset({"in", "together", "up", "out", "off", "down"})
_PRONOUNS = frozenset({"it", "them", "this", "these", "that", "everything", "mixture"})
_REST_WORDS = frozenset({"remaining", "rest", "other", "else", "all"})  # "everything else"
_DANGLING = frozenset({"and", "with", "or", "of", "in", "on", "for", "a", "the", "to", "de", "&"})
_INDEFINITE = frozenset({"a", "an", "another", "second", "separate", "clean", "new"})


def _is_name(name: str) -> bool:
    """The grammar can write `name` (lower-case words, at most MAX_NAME_CHARS)."""
    try:
        parse_step(f"mix | {name} | in | {name}")
    except InvalidInputError:
        return False
    return True


def clean_name(text: str, words: int = 5) -> str:
    """A product or dish name the grammar can write, from free text (a title)."""
    kept = [w for w in tokens(text.split("(")[0]) if w.isalpha() or "-" in w or "'" in w]
    if "recipe" in kept[1:]:
        kept = kept[:kept.index("recipe", 1)]
    kept = kept[:words]
    while len(kept) > 1 and kept[-1] in _DANGLING:  # "pasta with eggplant and" -> "... eggplant"
        kept.pop()
    name = " ".join(kept).strip(" '-")
    return name if name and _is_name(name) else ""


@dataclass
class _Scene:
    """Where every thing is while the recipe is read: the converter's model of the kitchen."""

    where: dict[str, str] = field(default_factory=dict)        # thing -> place it lies at
    contents: dict[str, list[str]] = field(default_factory=dict)  # place -> things, in order
    made_of: dict[str, tuple[str, ...]] = field(default_factory=dict)  # product -> inputs
    merged: dict[str, str] = field(default_factory=dict)       # thing -> product it went into
    powered: set[str] = field(default_factory=set)
    cracked: set[str] = field(default_factory=set)
    heated: set[str] = field(default_factory=set)  # what a heat line worked (a melted solid pours)
    melted: set[str] = field(default_factory=set)  # what a melt line worked: "add" pours it

    def live(self, name: str) -> str:
        """What `name` is now: the product it went into, followed to the end."""
        return followed(name, self.merged)

    def put(self, thing: str, place: str) -> None:
        old = self.where.get(thing)
        if old is not None and thing in self.contents.get(old, []):
            self.contents[old].remove(thing)
        self.where[thing] = place
        self.contents.setdefault(place, []).append(thing)

    def merge(self, things: list[str], product: str, place: str) -> None:
        for thing in things:
            self.merged[thing] = product
            if thing in self.contents.get(place, []):
                self.contents[place].remove(thing)
            self.where.pop(thing, None)
        self.made_of[product] = tuple(things)
        self.put(product, place)

    def ingredients_in(self, name: str) -> set[str]:
        """The ingredients a product is made of, at any depth (a thing is its own)."""
        found: set[str] = set()
        todo = [name]
        while todo:
            current = todo.pop()
            if current in self.made_of:
                todo.extend(self.made_of[current])
            else:
                found.add(current)
        return found


class _Writer:
    """Writes one task's lines; one instance a conversion (it holds the scene)."""

    def __init__(self, task: ConversionTask, extra: dict[int, list[str]] | None = None):
        self.task = task
        self.kitchen = tuple(dict.fromkeys(task.kitchen))
        self.ingredients = tuple(n for n in dict.fromkeys(task.ingredients) if _is_name(n))
        self.typed = task.typing()
        self.verbs = set(task.verbs)
        self.extra = extra or {}
        self.scene = _Scene()
        self.lines: list[StepLine | str] = []
        self.used: set[str] = set()
        self.products: list[str] = []
        self.last: list[str] = []
        self.vessel: str | None = None  # the kitchen object last worked in or on
        self.bowl: str | None = None  # the vessel last filled that is no board or plate
        self.dish = clean_name(task.title) or "dish"
        self.first_work: dict[str, int] = {}  # vessel -> clause that first mixed or heated in it
        self.clause_index = 0
        self.main_vessel: str | None = None  # where unnamed ingredients go (second reading)
        self.clause_direct: list[str] = []  # what the clause at hand names as its objects
        self.moving = False  # the clause at hand moves things (its "everything" is all there is)
        self.laid_on = False  # the clause's food target follows "on", "onto", "over"
        self.injected: set[str] = set()  # ingredients added unnamed (`inject`)
        # what an ingredient's line notes is done before its first use (`prepare`), unless
        # the text does it itself: its cuts, its heating
        noted = {name: note for name, note in task.noted().items() if name in self.ingredients}
        self.noted_cuts = {name: cuts for name, note in noted.items() if (cuts := note_cuts(note))}
        self.noted_heat = {name: verb for name, note in noted.items() if (verb := note_heat(note))}

    # ------------------------------------------------------------------ names and lines

    def taken(self, name: str) -> bool:
        return name in self.ingredients or name in self.kitchen or name in self.products

    def new_product(self, base: str) -> str:
        """A product name not yet taken: `base`, else `base` with a number."""
        base = base if _is_name(base) else "mixture"
        name, number = base, 2
        while self.taken(name):
            name, number = f"{base} {number}", number + 1
        return name

    def verb(self, verb: str) -> str | None:
        """`verb` as the task allows it: itself, else another allowed verb of its skill."""
        if not self.verbs or verb in self.verbs:
            return verb
        reading = read_motion(verb)
        if reading is None:
            return None
        for allowed in sorted(self.verbs):
            other = read_motion(allowed)
            if other is not None and other.wait == reading.wait and other.skills == reading.skills:
                return allowed
        skill = reading.skills[0] if len(reading.skills) == 1 else ""
        return skill if skill in self.verbs else None

    def emit(self, verb: str, objects: list[str], relation: str, target: str,
             product: str | None = None) -> None:
        written = self.verb(verb)
        objects = list(dict.fromkeys(o for o in objects if o != target or objects == [target]))
        if written is None or not objects or len(self.lines) >= MAX_LINES:
            return
        if not product and self.heats(written):
            # heat only what the heating changes: a thing cooked since anything went in
            # stays as it is ("bake 15 minutes, then bake 25 more" bakes the pie once)
            objects = [o for o in objects if not self.worked_since(written, [o], target)]
        if not objects or not product and (self.repeats(written, objects, relation, target)
                                           or self.worked_since(written, objects, target)):
            return
        if len(objects) > MAX_OBJECTS:
            objects = self.within_limit(written, objects, relation, target)
        self.lines.append(StepLine(written, tuple(objects), relation, target, product))
        reading = read_motion(written)
        if reading is not None and "heat" in reading.skills:
            self.scene.heated.update(objects, self.scene.contents.get(target, []))
        if written == "melt":
            self.scene.melted.update(objects)
        self.used.update(o for o in objects if o in self.ingredients)
        if product:
            self.products.append(product)

    @staticmethod
    def heats(verb: str) -> bool:
        reading = read_motion(verb)
        return reading is not None and "heat" in reading.skills

    def within_limit(self, verb: str, objects: list[str], relation: str, target: str) -> list[str]:
        """The objects of a line over more things than the grammar lists, made few enough:
        a move goes in rounds (the earlier rounds written here, the last returned); a mix
        names the first ones, since mixing works the whole vessel (all it holds goes into
        its product); a heat over what a vessel holds first stirs it into one mixture and
        heats that; any other work names the first ones."""
        reading = read_motion(verb)
        skills = set(reading.skills) if reading is not None else set()
        if skills & MOVING_SKILLS:
            while len(objects) > MAX_OBJECTS:
                head, objects = objects[:MAX_OBJECTS], objects[MAX_OBJECTS:]
                self.lines.append(StepLine(verb, tuple(head), relation, target))
                self.used.update(o for o in head if o in self.ingredients)
            return objects
        held = [t for t in self.scene.contents.get(target, []) if t not in self.kitchen]
        if "heat" in skills and set(objects) <= set(held) and self.verb("stir") is not None:
            part = self.new_product(f"{objects[0]} mixture")
            self.emit("stir", objects[:MAX_OBJECTS], relation, target, part)
            self.scene.merge(held, part, target)
            return [part]
        return objects[:MAX_OBJECTS]

    def repeats(self, verb: str, objects: list[str], relation: str, target: str) -> bool:
        """The line would do again what the line before it did (cook, then simmer the same
        things in the same pan; whisk a mixture just whisked): a step that changes nothing."""
        before = next((s for s in reversed(self.lines) if isinstance(s, StepLine)), None)
        if before is None or (before.relation, before.target) != (relation, target):
            return False
        now, then = read_motion(verb), read_motion(before.verb)
        if now is None or then is None or now.skills != then.skills or now.wait != then.wait:
            return False
        same = set(objects) == set(before.objects) and (now.skills != ("cut",) or verb == before.verb)
        remixed = now.skills == ("mix",) and objects == [before.product]
        return (same and not before.product) or remixed

    def worked_since(self, verb: str, objects: list[str], target: str) -> bool:
        """Whether heating or stirring `objects` in `target` again would change nothing:
        each was last given that work in `target`, and since then nothing went into the
        vessel or onto them and the vessel did not move (the kitchen fact the sense check
        holds a plan to)."""
        reading = read_motion(verb)
        work = set(reading.skills) & {"heat", "mix"} if reading is not None else set()
        if not work:
            return False
        for line in reversed(self.lines):
            if not isinstance(line, StepLine):
                continue
            done = read_motion(line.verb)
            skills = set(done.skills) if done is not None else set()
            made = {line.product} if line.product and "mix" in skills else set()
            if work <= skills and line.target == target and set(objects) <= set(line.objects) | made:
                return True  # a mixture is stirred as it is made: stirring it again alone is none
            if skills & MOVING_SKILLS and (line.target == target or line.target in objects
                                           or target in line.objects):
                return False
            if line.product and set(objects) & {line.product, *line.objects}:
                return False
        return False

    def comment(self, text: str) -> None:
        self.lines.append("# " + " ".join(text.split())[:200])

    def default_vessel(self, kind: str) -> str:
        for name in DEFAULT_VESSEL.get(kind, ()):
            if name in self.kitchen:
                return name
        containers = [k for k in self.kitchen if category(k) not in APPLIANCES]
        if not containers:
            raise InvalidInputError(f"recipe {self.task.title!r}: the kitchen has no vessel "
                                    "to work in")
        return containers[0]

    # ------------------------------------------------------------------ reading phrases

    def resolve(self, words: list[str], direct: bool = False) -> list[str]:
        """What a noun phrase names: kitchen objects, ingredients or products (live). An
        ingredient named in full as a `direct` object once it went into a mixture is a
        second portion ("toss the apples with flour" after the crust took the flour): the
        scene cannot hold it twice, so it names nothing; anywhere else ("stir them into the
        eggs") it names the mixture."""
        plain = [w for w in words if w.isalpha() or "-" in w]
        content = [w for w in name_words(" ".join(plain)) if w not in PLACE_WORDS]
        if not plain:
            return []
        group = self.group(plain)
        if group is not None:
            return group
        candidates = list(self.ingredients) + [p for p in self.products if p not in self.ingredients]
        found = best_name(content, candidates, self.used, self.typed) if content else None
        kin = self.of_kind(content)
        if kin and (found is None or found[1] < WHOLE_NAME):
            return kin
        place = kitchen_object(plain, self.kitchen)
        if place is not None and (found is None or found[1] < WHOLE_NAME):
            if place[1]:
                return [self.pan()]
            if set(plain) & _INDEFINITE:
                return [self.free_like(place[0])]
            return [self.in_use(place[0], plain)]
        if found is not None:
            name, how_well = found
            if direct and how_well >= EXACT and name in self.scene.merged and name in self.ingredients:
                return []  # a product named after it went into another is that one: "the egg mixture"
            return [self.scene.live(name)]
        if set(plain) & _PRONOUNS or (content and set(content) <= PRODUCT_WORDS | self.dish_words()):
            return self.recent(content)
        return self.worked_by(content)

    def of_kind(self, content: list[str]) -> list[str]:
        """The ingredients a kind word names ("the pasta" is the spaghetti, "the herbs" the
        parsley and the dill), as they are now; empty when the phrase is no kind word."""
        kind = KIND_WORDS.get(content[0]) if len(content) == 1 else None
        if kind is None:
            return []
        return list(dict.fromkeys(self.scene.live(i) for i in self.ingredients
                                  if getattr(self.entry(i), "kind", None) == kind))

    def worked_by(self, content: list[str]) -> list[str]:
        """A thing named by the work done to it ("the toast" is the bread toasted): the
        things of the last line whose verb is the phrase's noun, as they are now."""
        if len(content) != 1 or content[0] not in LEXICON:
            return []
        line = next((s for s in reversed(self.lines) if isinstance(s, StepLine)
                     and s.verb == content[0]), None)
        if line is None:
            return []
        return list(dict.fromkeys(self.scene.live(o) for o in line.objects if o not in self.kitchen))

    def in_use(self, vessel: str, plain: list[str]) -> str:
        """The vessel "the bowl" means: the one of its kind that holds food, when the one
        the word names first holds none (a definite article names a vessel in use: the
        bowl the penne was drained into); `vessel` when the phrase says more ("the mixing
        bowl") or none of its kind is in use."""
        kind = category(vessel)
        if [w for w in plain if w not in ("the", "this", "that")] != [kind] or self.holds_food(vessel):
            return vessel
        used = [k for k in self.kitchen if category(k) == kind and self.holds_food(k)]
        return self.bowl if self.bowl in used else (used[0] if used else vessel)

    def holds_food(self, vessel: str) -> bool:
        return any(t not in self.kitchen for t in self.scene.contents.get(vessel, []))

    def free_like(self, vessel: str) -> str:
        """The vessel "a bowl" means: `vessel` when it holds no food, else the first one of
        its kind that holds none (an indefinite article names a vessel not yet in use: the
        icing's bowl is not the cake's), else `vessel` itself. What the second reading
        added unnamed is waiting there for the text's first use of the vessel: no food."""
        kind = category(vessel)
        for name in (vessel, *(k for k in self.kitchen if category(k) == kind)):
            if not any(t not in self.kitchen and t not in self.injected for t in self.inside(name)):
                return name
        return vessel

    def pan(self) -> str:
        """What a bare "pan" is: the pan last worked in, else the baking pan once the oven
        is on and the stove is not, else the frying pan."""
        for line in reversed(self.lines):
            if isinstance(line, StepLine) and category(line.target) in ("pan", "tray"):
                return line.target
        if "oven" in self.scene.powered and "stove" not in self.scene.powered:
            return self.default_vessel("bake")
        return self.default_vessel("fry")

    def dish_words(self) -> set[str]:
        return set(name_words(self.dish))

    def recent(self, content: list[str]) -> list[str]:
        """The thing a pronoun or a product word means: the latest live product that has
        the word; for the dish's own word, the dish, else the dish as it stands (what the
        vessel holding the most ingredients holds); else the latest product, else what
        the last line worked."""
        live = [p for p in reversed(self.products) if self.scene.live(p) == p]
        for product in live:
            if set(content) & set(name_words(product)) - {"mixture"}:
                return [product]
        if set(content) & self.dish_words():
            cooked = self.dish_now()
            if cooked:
                return cooked
            standing = self.dish_so_far()
            if standing:
                return standing
        if live and (not self.last or self.last[-1] in self.scene.merged or
                     set(content) & PRODUCT_WORDS):
            return [live[0]]
        return [self.scene.live(t) for t in self.last]

    def dish_so_far(self) -> list[str]:
        """The dish before it is finished ("pour the dressing over the salad"): what the
        vessel holding the most ingredients holds, a vessel that holds what the clause
        moves aside (the dressing is not the salad)."""
        skip = {self.vessel_of(d) for d in self.clause_direct}
        best: tuple[int, list[str]] = (0, [])
        for vessel in self.kitchen:
            if vessel in skip or category(vessel) in APPLIANCES:
                continue
            held = [t for t in self.scene.contents.get(vessel, []) if t not in self.kitchen]
            count = len({i for t in held for i in self.scene.ingredients_in(t)})
            if count > best[0]:
                best = (count, held)
        return best[1]

    def dish_now(self) -> list[str]:
        """What the text means by the dish ("the omelette", "the cake") once a heat line
        has cooked it: what the last heat line worked, while all of it is still there under
        its own name. A heating makes no new thing (the project's recipes bake the banana
        bread batter, and slice and serve it under that name), so the dish is the mixture
        or food that was cooked. Empty when nothing stands so."""
        for line in reversed(self.lines):
            if not isinstance(line, StepLine):
                continue
            reading = read_motion(line.verb)
            if reading is None or reading.skills != ("heat",):
                continue
            live = [o for o in line.objects if self.scene.live(o) == o]
            if len(live) != len(line.objects) or any(self.place_of(o) != line.target for o in live):
                return []  # what it heated went on since: it is no dish yet
            return live
        return []

    def group(self, plain: list[str]) -> list[str] | None:
        """"the dry ingredients", "the wet ingredients", "the remaining ingredients"."""
        words = set(plain)
        if not words & {"ingredient", "ingredients", "everything"}:
            return None
        unused = [i for i in self.ingredients if i not in self.used]
        live = [p for p in reversed(self.products) if self.scene.live(p) == p]
        if "dry" in words or "wet" in words or "liquid" in words:
            dry = "dry" in words
            made = [p for p in live if (self.dry_share(p) > 0.5) == dry]
            fresh = [i for i in unused if is_dry(i, self.typed.get(i)) == dry]
            return made[:1] or fresh or None
        if words & _REST_WORDS:
            return unused or live[:1] or None
        if "everything" in words and self.moving:
            # "put everything in a salad bowl": all there is now that no product took in
            placed = [t for t in self.scene.where if t not in self.kitchen and self.scene.live(t) == t]
            return list(dict.fromkeys(placed + unused)) or []
        return []  # "whisk the ingredients together": what the vessel holds

    def dry_share(self, product: str) -> float:
        made_of = self.scene.ingredients_in(product)
        return sum(is_dry(i, self.typed.get(i)) for i in made_of) / max(len(made_of), 1)

    def segments(self, words: tuple[str, ...], particles: bool) -> list[tuple[str, list[str]]]:
        """(preposition, words) pieces of a clause; "" for the direct objects. With
        `particles` (a mixing or moving verb) a first "in" that names no kitchen object
        after it is part of the verb ("stir in the garlic", "sprinkle in the salt", "crack
        in the egg"); before a vessel ("put in the oven") or after any other verb
        ("dredge in the flour") it is a place."""
        pieces: list[tuple[str, list[str]]] = [("", [])]
        for i, word in enumerate(words):
            if word in _PREPS and not (i == 0 and word in _PARTICLES and particles
                                       and not self.names_vessel(words[1:])):
                pieces.append((word, []))
            else:
                pieces[-1][1].append(word)
        return pieces

    def names_vessel(self, words: tuple[str, ...]) -> bool:
        """Whether the words up to the next preposition or comma name a kitchen object."""
        cut = next((k for k, w in enumerate(words) if w in _PREPS or w in (",", ";")), len(words))
        return kitchen_object(list(words[:cut]), self.kitchen) is not None

    def phrases(self, words: list[str], direct: bool = False) -> list[str]:
        """Every name the comma- and and-separated phrases of `words` mean, in order."""
        found: list[str] = []
        current: list[str] = []
        for word in [*words, ","]:
            if word in (",", "and", "or", "&", ";", ":"):
                found.extend(n for n in self.resolve(current, direct) if n not in found)
                current = []
            else:
                current.append(word)
        return found

    # ------------------------------------------------------------------ the scene's moves

    def place_of(self, thing: str) -> str | None:
        return self.scene.where.get(thing)

    def vessel_of(self, thing: str) -> str | None:
        """The kitchen object `thing` lies in or on, through the food it lies on."""
        place = self.place_of(thing)
        seen: set[str] = set()
        while place is not None and place not in self.kitchen and place not in seen:
            seen.add(place)
            place = self.place_of(place)
        return place

    def move(self, verb: str, things: list[str], target: str, relation: str | None = None) -> None:
        """Move each thing to `target` (skipped where it already is), one line a verb."""
        relation = relation or (relation_to(target) if target in self.kitchen else "on")
        for thing in things:
            noted = thing in self.noted_cuts or thing in self.noted_heat
            if noted and target != self.default_vessel("cut"):
                self.prepare(thing)
        batch: list[str] = []
        batch_verb = ""
        for thing in things:
            if thing == target or self.place_of(thing) == target or target in self.inside(thing):
                continue
            written = verb
            if verb in ("add", "combine", "mix", "stir", "whisk", "fold", "beat", "toss"):
                written = add_verb(thing, thing in self.products, thing in self.scene.cracked,
                                   self.typed.get(thing), thing in self.scene.melted)
            elif verb in ("place", "put", "transfer", "return", "top", "layer", "set") and \
                    thing in self.products and category(self.vessel_of(thing) or "") != "board":
                written = "pour" if category(self.vessel_of(thing) or "") in ("bowl", "pot") else verb
            elif verb in ("place", "put", "transfer", "return", "set") and self.pours(thing) \
                    and target in self.kitchen and category(target) not in APPLIANCES:
                written = "pour"  # "put everything in the bowl": the oil among it is poured
            written = self.fit(written, thing)
            if batch and written != batch_verb:
                self.flush_move(batch_verb, batch, target, relation)
                batch = []
            batch.append(thing)
            batch_verb = written
        if batch:
            self.flush_move(batch_verb, batch, target, relation)

    def prepare(self, thing: str) -> None:
        """The work the ingredient list asks of `thing`, before it is first used: its cuts
        on the board, then its heating where the verb heats (butter melted in the saucepan
        on the stove). The steps take that work for done. A cut the thing does not afford
        is left out (no cheese is torn), and what the steps worked with already is left as
        it is. What was worked last stays so: "add it" after the cut means what it meant."""
        noted_cuts, heat = self.noted_cuts.pop(thing, ()), self.noted_heat.pop(thing, None)
        if self.place_of(thing) is not None:
            return
        last, vessel, bowl = self.last, self.vessel, self.bowl
        cuts = [v for options in noted_cuts if (v := self.doable(options, thing)) is not None]
        if cuts:
            board = self.default_vessel("cut")
            self.move("place", [thing], board, relation_to(board))
            for verb in cuts:
                self.emit(verb, [thing], relation_to(board), board)
        if heat is not None and self.doable((heat,), thing):
            # in a vessel of its own: the butter is melted before the steps, not in their pan
            self.heat(heat, [thing], self.free_like(self.default_vessel(HEAT_DEFAULT.get(heat, "fry"))))
        self.last, self.vessel, self.bowl = last, vessel, bowl

    def doable(self, options: tuple[str, ...], thing: str) -> str | None:
        """The first of `options` the task allows and `thing` affords."""
        return next((v for v in options if self.verb(v) == v and self.allows(v, thing)), None)

    def entry(self, thing: str) -> Ingredient | None:
        """What an ingredient is typed as (None for a product or a kitchen object)."""
        if thing in self.products or thing in self.kitchen:
            return None
        return entry_of(thing, self.typed.get(thing))

    def pours(self, thing: str) -> bool:
        """Whether `thing` is a liquid ingredient (oil, milk): no cook carries it by hand."""
        entry = self.entry(thing)
        return entry is not None and "liquid" in entry.affordances

    def allows(self, verb: str, thing: str) -> bool:
        """Whether `thing` affords every skill of `verb` (the kitchen's typing of it)."""
        reading = read_motion(verb)
        entry = self.entry(thing)
        return reading is None or entry is None or all(
            affords(skill, entry, thing in self.scene.cracked, thing in self.scene.heated)
            for skill in reading.skills)

    def fit(self, verb: str, thing: str) -> str:
        """`verb` as `thing` allows it: a move that asks what the thing does not afford
        (butter scattered, a stick of butter poured) is the cook's plain placing of it."""
        return verb if self.allows(verb, thing) else "place"

    def inside(self, thing: str) -> set[str]:
        """Everything that lies in or on `thing`, at any depth (a pan holds its oil)."""
        found: set[str] = set()
        todo = list(self.scene.contents.get(thing, []))
        while todo:
            current = todo.pop()
            if current not in found:
                found.add(current)
                todo.extend(self.scene.contents.get(current, []))
        return found

    def flush_move(self, verb: str, things: list[str], target: str, relation: str) -> None:
        if verb == "place" and len(things) == 1 and things[0] in self.kitchen:
            verb = "place"
        self.emit(verb, things, relation, target)
        for thing in things:
            if verb == "crack":
                self.scene.cracked.add(thing)
            self.scene.put(thing, target)
        self.last = list(things)
        if target in self.kitchen and (category(target) not in APPLIANCES or category(target) in WORKED_IN):
            self.vessel = target
            if category(target) not in ("board", "plate"):
                self.bowl = target

    def to_heat(self, vessel: str) -> None:
        """Set `vessel` where it heats (a pan on the switched-on stove, a baking pan in the
        preheated oven), writing the lines a cook leaves unsaid."""
        kind = category(vessel)
        if kind in HEATED_ON_STOVE and "stove" in self.kitchen:
            if self.place_of(vessel) != "stove":
                self.emit("place", [vessel], "on", "stove")
                self.scene.put(vessel, "stove")
            self.switch_on("stove")
        elif kind in HEATED_IN_OVEN and "oven" in self.kitchen:
            self.switch_on("oven")
            if self.place_of(vessel) != "oven":
                self.emit("place", [vessel], "in", "oven")
                self.scene.put(vessel, "oven")
        elif vessel in self.kitchen and category(vessel) in ("bowl", "cup") \
                and "microwave" in self.kitchen and self.place_of(vessel) != "microwave":
            self.emit("place", [vessel], "in", "microwave")
            self.scene.put(vessel, "microwave")
            self.switch_on("microwave")

    def switch_on(self, appliance: str) -> None:
        if appliance in self.scene.powered:
            return
        self.emit("preheat" if appliance == "oven" else "turn on", [appliance], "on", appliance)
        self.scene.powered.add(appliance)

    # ------------------------------------------------------------------ one clause

    def clause(self, clause: Clause) -> None:
        verb = clause.verb
        reading = read_motion(verb)
        skills = reading.skills if reading is not None else ()
        self.moving = bool(skills) and set(skills) <= MOVING_SKILLS  # "put everything in"
        pieces = self.segments(clause.words, skills == ("mix",) or verb == "add" or self.moving)
        direct = self.phrases(pieces[0][1], direct=True)
        self.clause_direct = direct
        with_names = [n for prep, ws in pieces if prep == "with"
                      for n in self.phrases(ws, direct=True)]
        self.laid_on = False
        target, onto_food = self.target(pieces)
        if clause.is_wait:
            self.wait(verb, direct)
        elif verb in ("preheat", "turn on") or (skills == ("heat",) and direct and
                                                 all(category(d) in APPLIANCES for d in direct)):
            for appliance in [d for d in direct if category(d) in APPLIANCES] or ["oven"]:
                if appliance in self.kitchen:
                    self.switch_on(appliance)
        elif verb == "open":
            self.open_package(verb, direct, clause.words)
        elif skills == ("heat",) or verb == "stir-fry":
            self.heat(verb, direct + [w for w in with_names if w not in direct], target)
        elif skills == ("mix",):
            self.mix(verb, direct + [w for w in with_names if w not in direct], target,
                     onto_food, clause)
            self.cook_until_done(clause)
        elif skills == ("cut",) and verb != "divide":
            self.cut(verb, direct)
        elif verb in ("serve", "divide") or (verb in ("remove", "set", "transfer") and
                                              target is not None and category(target) == "plate"):
            self.serve(direct, with_names, target)
        elif verb in _ON_FOOD_VERBS or skills in (("sprinkle",), ("spread",)):
            self.cover(verb, direct, with_names, target, onto_food)
        elif verb in _MOVE_VERBS or skills in (("pick-and-place",), ("pour",), ("scoop",)):
            self.add(verb, direct + [w for w in with_names if w not in direct], target, onto_food)

    def target(self, pieces: list[tuple[str, list[str]]]) -> tuple[str | None, str | None]:
        """(the kitchen object a clause moves things to, the food it puts them on)."""
        for prep, words in pieces[1:]:
            if prep not in _TARGET_PREPS:
                continue
            content = name_words(" ".join(w for w in words if w.isalpha()))
            if content and set(content) <= PLACE_WORDS and self.last:
                words = ["it"]  # "over the top": the top of what was just worked
            for name in self.phrases(words):
                if name in self.kitchen:
                    return name, None
                if name in self.ingredients or name in self.products:
                    self.laid_on = prep in _ON_PREPS
                    place = self.vessel_of(name)
                    return place, name
        return None, None

    def things(self, named: list[str]) -> list[str]:
        """What a verb acts on: what it names (kitchen vessels aside), else the last thing."""
        food = [n for n in named if n not in self.kitchen]
        return food or list(dict.fromkeys(self.scene.live(t) for t in self.last if t not in self.kitchen))

    def add(self, verb: str, named: list[str], target: str | None, onto_food: str | None) -> None:
        vessels = [n for n in named if n in self.kitchen and category(n) not in APPLIANCES]
        things = self.things(named)
        if verb in ("remove", "set") and target is None:
            return  # "remove from the heat", "set over medium heat": no move of its own
        if vessels and not [n for n in named if n not in self.kitchen]:
            if target is not None and target != vessels[0]:
                self.move("place", vessels, target)  # "place the pan in the oven"
            self.vessel = vessels[0]
            if target in ("stove", "oven"):
                self.to_heat(vessels[0])
            return
        held_in = {self.vessel_of(t) for t in things}
        if target in ("stove", "oven") and things and len(held_in) == 1:
            vessel = held_in.pop()
            if vessel is not None and category(vessel) not in APPLIANCES:
                self.to_heat(vessel)  # "pour the water into a pot, set it on the stove": the pot
                return
        if onto_food is not None and verb in _ON_FOOD_VERBS:
            self.move(verb if verb != "top" else "place", things, onto_food, "on")
            return
        if onto_food is not None and verb in _MOVE_VERBS:
            if self.loose_in(onto_food):
                target = self.loose_in(onto_food)
            elif self.laid_on and not set(things) & self.inside_all(onto_food):
                # "lay the cheese on the bread": onto the food, as it lies on its board
                self.take_out(onto_food)
                self.move("place", [t for t in things if t != onto_food], onto_food, "on")
                return
        place = target or self.work_vessel() or self.default_vessel("mix")
        if category(place) in APPLIANCES and place in ("oven", "microwave"):
            # food goes into the oven in its vessel: "place the bars in the oven"
            for thing in things:
                vessel = self.vessel_of(thing)
                if vessel is None or category(vessel) not in HEATED_IN_OVEN | {"bowl"}:
                    vessel = self.default_vessel("bake" if place == "oven" else "microwave")
                    self.move("add", [thing], vessel)
                self.to_heat(vessel)
            return
        if category(place) in HEATED_ON_STOVE:
            self.to_heat(place)
        if category(place) not in APPLIANCES or category(place) in WORKED_IN:
            self.vessel = place
        if category(place) in ("plate", "board"):
            things = list(dict.fromkeys(map(self.bottom, things)))  # a stack moves whole
        self.move(verb, things, place)

    def take_out(self, food: str) -> None:
        """Food in an appliance that heats it (bread in the toaster) comes out onto the
        board before anything is laid on it."""
        if category(self.place_of(food) or "") in HEATED_INSIDE:
            self.move("place", [food], self.default_vessel("cut"))

    def dish_with(self, thing: str) -> str:
        """What is served of `thing`: the dish its vessel holds where `thing` went in loose
        after it, or what it seasons there ("season with salt and serve": the salt goes out
        in the eggs, not alone)."""
        vessel = self.place_of(thing)
        if thing in self.scene.made_of or vessel not in self.kitchen:
            return thing
        held = [c for c in self.scene.contents.get(vessel, []) if c != thing]
        made = [c for c in held if c in self.scene.made_of]
        seasoned = [c for c in held if not is_seasoning(c, self.typed.get(c))]
        if made:
            return made[-1]
        return seasoned[0] if seasoned and is_seasoning(thing, self.typed.get(thing)) else thing

    def bottom(self, thing: str) -> str:
        """What carries `thing`: the food at the bottom of the stack it lies in (the
        toast under the tomato is what is served)."""
        seen = {thing}
        place = self.place_of(thing)
        while place is not None and place not in self.kitchen and place not in seen:
            thing = place
            seen.add(thing)
            place = self.place_of(thing)
        return thing

    def inside_all(self, food: str) -> set[str]:
        """`food` and what it lies on, down to its vessel (the bread under the cheese)."""
        found = {food}
        place = self.place_of(food)
        while place is not None and place not in self.kitchen and place not in found:
            found.add(place)
            place = self.place_of(place)
        return found

    def work_vessel(self) -> str | None:
        """Where a step that names no place moves things: the vessel last worked in, but
        the vessel last filled after a cut (the board is where things are cut, not where
        "add it too" puts them)."""
        if self.vessel is not None and category(self.vessel) == "board" and self.bowl is not None:
            return self.bowl
        return self.vessel

    def loose_in(self, food: str) -> str | None:
        """The vessel `food` lies in among other food (the penne in the bowl with the
        pesto, the onion in the pan): what is put over it goes into that vessel, as the
        project's recipes write it; None for food on a board or a plate, or alone, or on
        other food (the bananas laid on the wafers are topped as they lie)."""
        place = self.place_of(food)
        if place is None or place not in self.kitchen or category(place) in ("board", "plate"):
            return None
        others = [t for t in self.scene.contents.get(place, []) if t != food and t not in self.kitchen]
        return place if others else None

    def open_package(self, verb: str, named: list[str], words: tuple[str, ...]) -> None:
        """"Open the jar of pesto": an ingredient not yet used is opened in its package,
        named as the text names it ("jar", "can", "box"), else as the catalogue packs it."""
        said = next((w for w in words if w in VESSEL_WORDS), None)
        for thing in named:
            entry = self.entry(thing)
            if thing in self.used or thing not in self.ingredients or entry is None:
                continue
            self.emit(verb, [thing], "in", said or entry.package)
            self.last = [thing]

    def cover(self, verb: str, direct: list[str], with_names: list[str], target: str | None,
              onto_food: str | None) -> None:
        """Sprinkle, season, spread, brush, top: what goes on (the "with" things, or the
        direct ones) onto what it covers (the direct thing, the food named, the vessel)."""
        seasonings = [i for i in self.ingredients if i not in self.used
                      and is_seasoning(i, self.typed.get(i))]
        if with_names:
            moved, covered = with_names, [d for d in direct if d not in with_names]
        elif verb == "season" and seasonings and not [d for d in direct if d in seasonings]:
            # "season the soup", "season and serve": the seasonings not used yet go on it
            moved, covered = seasonings, [d for d in direct if d not in self.kitchen]
            with_names = moved
        else:
            moved, covered = self.things(direct), []
        food = next((c for c in covered if c not in self.kitchen), None) or onto_food
        if food is not None and self.loose_in(food):
            target, food = self.loose_in(food), None
        if food is None and with_names and not covered and self.last:
            # "dust with sugar": onto the thing last worked where it lies on a board or a
            # plate, into its vessel where it is one of what a bowl or a pan holds; "top
            # with the tomato", "garnish with parsley": onto the food, wherever it lies
            last = self.scene.live(self.last[-1])
            stacked = self.place_of(last) is not None and self.place_of(last) not in self.kitchen
            if last not in self.kitchen and (verb in ("top", "garnish") or stacked or
                                             category(self.vessel_of(last) or "") in ("board", "plate")):
                food = last  # the top of a stack is what is seasoned, wherever the stack is
        written = {"top": "place", "season": "sprinkle", "layer": "place"}.get(verb, verb)
        if food is not None:
            self.move(written, [m for m in moved if m != food], food, "on")
            # what is worked next: the dredged chicken, but the omelette under the cheese
            self.last = moved if verb in ("coat", "roll") else [food]
            return
        place = next((c for c in covered if c in self.kitchen), None) or target or self.work_vessel()
        place = place or self.default_vessel("mix")
        self.move(written, moved, place)

    def mix(self, verb: str, named: list[str], target: str | None, onto_food: str | None,
            clause: Clause) -> None:
        things = [n for n in named if n not in self.kitchen]
        vessel = target or next((n for n in named if n in self.kitchen and
                                 category(n) not in APPLIANCES), None)
        if vessel is None:
            placed = [v for v in map(self.vessel_of, things) if v is not None]
            vessel = placed[0] if placed else self.vessel or self.default_vessel("mix")
        if category(vessel) == "board" and not things:
            things = self.things([])
        if category(vessel) in HEATED_ON_STOVE:
            self.to_heat(vessel)
        self.move(verb, [t for t in things if self.vessel_of(t) != vessel or
                         self.place_of(t) != vessel], vessel)
        held = [t for t in self.scene.contents.get(vessel, []) if t not in self.kitchen]
        if not held:
            return
        product = None
        if len(held) > 1:
            product = self.new_product(self.product_name(held, clause))
        self.first_work.setdefault(vessel, self.clause_index)
        self.emit(verb, held, relation_to(vessel), vessel, product)
        if product:
            self.scene.merge(held, product, vessel)
            self.last = [product]
        else:
            self.last = held
        self.vessel = vessel

    def product_name(self, held: list[str], clause: Clause) -> str:
        """"<dish> batter"/"dough" or "<main> sauce" when the sentence names one, else
        "<main ingredient> mixture"."""
        taken = {w for n in self.ingredients for w in name_words(n)} | self.dish_words() | \
            {w for p in self.products for w in name_words(p)}
        said = [w for w in name_words(" ".join(clause.words + clause.tail) + " " + clause.sentence)
                if w in PRODUCT_WORDS and w not in taken]
        main = next((h for h in held if h in self.ingredients), held[0])
        main = self.scene.live(main)
        base = " ".join(w for w in main.split() if w != "mixture") or main
        if said and said[0] in ("batter", "dough") and len(self.dish.split()) <= 3:
            return f"{self.dish} {said[0]}"
        if said and said[0] not in ("mixture", "liquid", "base"):
            return f"{base} {said[0]}"
        return f"{base} mixture"

    def cut(self, verb: str, named: list[str]) -> None:
        board = self.default_vessel("cut")
        things = self.things(named)
        for thing in things:
            self.noted_cuts.pop(thing, None)  # the text says how it is cut
        uncut = [t for t in things if not self.allows(verb, t)]
        if uncut:
            self.comment(f"{', '.join(uncut)}: the kitchen cannot {verb} it; left whole")
            things = [t for t in things if t not in uncut]
            if not things:
                return
        for thing in things:
            if self.place_of(thing) != board:
                self.move("place", [thing], board, relation_to(board))
        self.emit(verb, things, relation_to(board), board)
        self.last = things

    def heat(self, verb: str, named: list[str], target: str | None) -> None:
        vessels = [n for n in named if n in self.kitchen and category(n) not in APPLIANCES]
        things = [n for n in named if n not in self.kitchen]
        for thing in things:
            self.noted_heat.pop(thing, None)  # the text says how it is heated
        kind = HEAT_DEFAULT.get(verb, "fry")
        vessel = target if target is not None and category(target) not in APPLIANCES else None
        vessel = vessel or (vessels[0] if vessels else None)
        if vessel is None and verb == "toast" and things and "toaster" in self.kitchen and \
                all(getattr(self.entry(t), "kind", None) == "bread" for t in things):
            self.move("place", things, "toaster")  # bread is toasted in the toaster
            vessel = "toaster"
        if vessel is None:
            placed = [self.vessel_of(t) for t in things or self.last if self.vessel_of(t)]
            vessel = placed[0] if placed else self.vessel
        heats = HEATED_IN_OVEN if kind == "bake" else HEATED_ON_STOVE | HEATED_IN_OVEN
        if kind == "microwave":
            heats = frozenset({"bowl", "cup", "plate"})
        if vessel is not None and category(vessel) in HEATED_INSIDE:
            # bread put in the toaster is toasted there: the appliance is its own vessel
            self.emit(verb, things or [t for t in self.scene.contents.get(vessel, [])
                                       if t not in self.kitchen], "in", vessel)
            self.last = things or self.last
            return
        if vessel is None or category(vessel) not in heats:
            source = vessel
            vessel = self.default_vessel(kind)
            if not things and source is not None:
                things = [t for t in self.scene.contents.get(source, []) if t not in self.kitchen]
        if not things and not self.to_cook(vessel):
            # "spread it on the bread; bake until golden": what was just worked is baked
            things = [t for t in self.things([]) if t not in self.kitchen]
        if category(vessel) in HEATED_ON_STOVE:
            self.to_heat(vessel)
        self.move("add", [t for t in things if self.place_of(t) != vessel], vessel)
        if category(vessel) not in HEATED_ON_STOVE:
            self.to_heat(vessel)
        held = things or self.to_cook(vessel)
        if held:
            self.first_work.setdefault(vessel, self.clause_index)
            self.emit(verb, held, relation_to(vessel), vessel)
            self.last = held
        self.vessel = vessel

    def cook_until_done(self, clause: Clause) -> None:
        """"Stir until just set" in a pan on the lit stove cooks what was stirred: the
        doneness the stirring waits for is the heat's doing."""
        if not set(clause.tail) & DONE_WORDS or not self.last:
            return
        vessel = self.vessel_of(self.last[-1])
        if vessel is not None and self.place_of(vessel) in self.scene.powered:
            self.heat("cook", [self.last[-1]], vessel)

    def to_cook(self, vessel: str) -> list[str]:
        """What a heating that names nothing cooks in `vessel`: what it holds that no line
        heated yet, less the oil it is cooked in ("add the onion to the melted butter and
        cook until soft" cooks the onion; the garlic fried in the oil), else all it holds."""
        held = [t for t in self.scene.contents.get(vessel, []) if t not in self.kitchen]
        fresh = [t for t in held if t not in self.scene.heated and not self.is_fat(t)]
        return fresh or held

    def is_fat(self, thing: str) -> bool:
        entry = self.entry(thing)
        return entry is not None and entry.kind == "oil"

    def serve(self, named: list[str], with_names: list[str], target: str | None) -> None:
        named_things = self.things([n for n in named if n not in with_names])
        things = list(dict.fromkeys(self.dish_with(self.bottom(t)) for t in named_things))
        place = target if target is not None and category(target) in ("plate", "bowl", "cup") \
            else None
        for thing in things:
            source = category(self.vessel_of(thing) or "")
            if place is None and source == "plate":
                continue  # "move it to a serving plate and serve": it is served already
            if place is None and source in ("pot",):
                self.move("ladle", [thing], "small bowl" if "small bowl" in self.kitchen
                          else self.default_vessel("serve"))
            else:
                self.move("serve", [thing], place or self.default_vessel("serve"))
        if with_names and things:
            dish_place = self.place_of(things[0]) or self.default_vessel("serve")
            self.move("place", [w for w in with_names if w not in things], dish_place)

    def wait(self, verb: str, named: list[str]) -> None:
        """A wait over what it names where it lies; a vessel named ("let the pan cool")
        stands for what it holds."""
        written = {"chill": "refrigerate", "stand": "sit"}.get(verb, verb)
        things = [t for n in named if n in self.kitchen for t in self.scene.contents.get(n, [])
                  if t not in self.kitchen] or self.things(named)
        by_place: dict[str, list[str]] = {}
        for thing in things:
            place = self.place_of(thing)
            if place is not None:
                by_place.setdefault(place, []).append(thing)
        for place, here in by_place.items():
            self.emit(written, here, relation_to(place) if place in self.kitchen else "on", place)

    # ------------------------------------------------------------------ the whole recipe

    def write(self, clauses: list[Clause]) -> list[StepLine | str]:
        for index, clause in enumerate(clauses):
            self.clause_index = index
            if index in self.extra:
                self.inject(self.extra[index])
            self.clause(clause)
        if len(clauses) in self.extra:
            self.inject(self.extra[len(clauses)])
        self.name_dish()
        return self.without_repeats()

    def without_repeats(self) -> list[StepLine | str]:
        """The lines less any that repeats the step line just before it (renaming the dish
        can make two lines one)."""
        kept: list[StepLine | str] = []
        before: StepLine | None = None
        for line in self.lines:
            if isinstance(line, StepLine):
                if line == before:
                    continue
                before = line
            kept.append(line)
        return kept

    def inject(self, missing: list[str]) -> None:
        """Add the ingredients the text never names where their kind suggests."""
        vessel = self.main_vessel or self.default_vessel("mix")
        for name in missing:
            how = "sprinkled" if is_seasoning(name, self.typed.get(name)) else "added"
            self.comment(f"{name}: not named in the steps; {how} into the {vessel}")
            last = self.last
            self.move("add", [name], vessel)
            self.injected.add(name)
            self.last = last

    def name_dish(self) -> None:
        """The recipe's last mixing makes the dish, named for the title, when nothing heats
        what it made afterwards: a mixture that is then baked or cooked is the batter or
        mixture the text named, as the project's recipes keep it (a heating makes no new
        thing, see `dish_now`). The lines after it name the dish."""
        if self.dish in self.products:
            return
        for index in range(len(self.lines) - 1, -1, -1):
            line = self.lines[index]
            if not isinstance(line, StepLine):
                continue
            reading = read_motion(line.verb)
            skills = reading.skills if reading is not None else ()
            if line.product and "mix" in skills:
                if self.heated_later(line.product, index):
                    return
                gone, made = {line.product}, line
                break
        else:
            return
        dish = self.new_product(self.dish)
        self.lines[index] = StepLine(made.verb, made.objects, made.relation, made.target, dish)
        for later in range(index + 1, len(self.lines)):
            step = self.lines[later]
            if isinstance(step, StepLine) and gone & set(step.names()):
                self.lines[later] = self.renamed(step, gone, dish)
        self.products.append(dish)

    def heated_later(self, product: str, index: int) -> bool:
        """Whether a line after `index` heats `product`."""
        for line in self.lines[index + 1:]:
            if isinstance(line, StepLine) and product in line.objects:
                reading = read_motion(line.verb)
                if reading is not None and "heat" in reading.skills:
                    return True
        return False

    @staticmethod
    def renamed(line: StepLine, gone: set[str], dish: str) -> StepLine:
        objects = tuple(dict.fromkeys(dish if o in gone else o for o in line.objects))
        target = dish if line.target in gone else line.target
        product = dish if line.product in gone else line.product
        return StepLine(line.verb, objects, line.relation, target, product)


def convert(task: ConversionTask) -> list[StepLine | str]:
    """The task's lines (and `#` comments), read twice: the second reading adds the
    ingredients the first left unnamed before the first mixing or heating in the vessel
    the dish is made in, so that they join it (and a third, rarely, adds at the end what
    the second still left unused)."""
    if not task.ingredients and not task.instructions:
        raise InvalidInputError(f"recipe {task.title!r}: no ingredients and no steps to convert")
    text = tuple(task.instructions)
    if sum(len(s) for s in text) > MAX_TEXT_CHARS:
        text = (" ".join(text)[:MAX_TEXT_CHARS],)
    clauses = split_clauses(text)
    first = _Writer(task)
    written = first.write(clauses)
    missing = [i for i in first.ingredients if i not in first.used]
    if not missing:
        if not any(isinstance(s, StepLine) for s in written):
            raise InvalidInputError(f"recipe {task.title!r}: no step of its text names a thing "
                                    "this converter can write, and it has no ingredient to add")
        return written
    main = _main_vessel(first)
    at = first.first_work.get(main, len(clauses)) if main else len(clauses)
    second = _Writer(task, {at: missing})
    second.main_vessel = main
    lines = second.write(clauses)
    # Adding the unnamed ones can change what a later phrase means (the bowl they went
    # into is no longer free): a third reading adds what the second left unused at the end.
    still = [i for i in second.ingredients if i not in second.used]
    if still:
        extra = {at: missing}
        extra[len(clauses)] = extra.get(len(clauses), []) + still
        third = _Writer(task, extra)
        third.main_vessel = main
        lines = third.write(clauses)
    if not any(isinstance(s, StepLine) for s in lines):
        raise InvalidInputError(f"recipe {task.title!r}: none of its ingredients can be "
                                "written as a name")
    return lines


def _main_vessel(writer: _Writer) -> str | None:
    """The vessel the dish is made in: where the last mix or heat line worked."""
    for line in reversed(writer.lines):
        if isinstance(line, StepLine) and line.target in writer.kitchen and \
                category(line.target) not in APPLIANCES and category(line.target) != "plate":
            reading = read_motion(line.verb)
            if reading is not None and set(reading.skills) & {"mix", "heat"}:
                return line.target
    return None


class RulesConverter:
    """The rule-based backend: deterministic, offline, in milliseconds (see the module)."""

    name = "rules"

    def write_steps(self, task: ConversionTask, attempt: int = 0) -> str:
        """The task's step lines; every attempt gets the same answer."""
        del attempt  # a rule has no second reading (see the module's docstring)
        text: list[str] = []
        for line in convert(task):
            if isinstance(line, str):
                text.append(line + "\n")
                continue
            written = format_steps([line])
            try:
                parse_step(written.strip())
            except InvalidInputError as error:  # a name the grammar cannot hold
                text.append(f"# dropped: {error}"[:200] + "\n")
                continue
            text.append(written)
        return "".join(text)


# The verbs a task allows when it names none: the motion lexicon, its waits, the skills.
DEFAULT_VERBS = tuple(sorted(set(LEXICON) | set(WAITS) | set(SKILLS) | {"turn on"}))

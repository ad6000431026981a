"""FOON's text format: read it into the records of `domains.foon.model` and write it back.

Two variants exist. Recipe subgraphs tag lines with a bare letter (`O`, `S`, `M`); FOON's
universal files put the node's index number in the tag (`O12`, `S7`, `M3`). The reader
accepts both, line by line; the writer emits either, always in one canonical spelling that
reads back to an equal `Subgraph`. Every malformed line raises `FoonFormatError` naming the
file and the 1-based line, because annotation files are written by hand and a silent skip
would corrupt the state graph built on them.

Real files hold slips that the default reading repairs, each with a warning naming the
file and line (`Subgraph.warnings`), so that a user's file loads: a unit with no output
objects after its M line (FOON-111's 0018), a zero-padded flag `00` (ACT-0054), a second M
line where a `//` is missing (read as the start of the next unit), and a unit with no M
line (skipped). `strict=True` makes each of them an error.
"""

from __future__ import annotations

import os
import re
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

from domains.errors import FoonFormatError, InvalidInputError
from domains.foon.model import FunctionalUnit, ObjectNode, State, Subgraph

UNIT_END = "//"
_TAG = re.compile(r"([OSM])(\d*)")
_SPACED_FIELDS = re.compile(r" {2,}")  # a tab an editor or a web page turned into spaces
_ARG = re.compile(r"\[([^\[\]{}]*)\]|\{([^\[\]{}]*)\}")
_TRAILING_ARG = re.compile(r"^(.*?)\s*((?:\[[^\[\]]*\]|\{[^{}]*\})+)$")


# ----------------------------------------------------------------------------- reading


@dataclass
class _ObjectDraft:
    """An O line whose S lines are still being read."""

    label: str
    moves: bool
    node_id: int | None
    goal_mark: int | None
    states: list[State] = field(default_factory=list)

    def build(self) -> ObjectNode:
        return ObjectNode(self.label, tuple(self.states), self.moves, self.node_id,
                          self.goal_mark)


@dataclass
class _UnitDraft:
    """A functional unit between two `//` lines; `start` is its first line, for errors."""

    start: int = 0
    inputs: list[_ObjectDraft] = field(default_factory=list)
    outputs: list[_ObjectDraft] = field(default_factory=list)
    motion: str | None = None
    times: tuple[str, ...] = ()
    motion_id: int | None = None

    def is_empty(self) -> bool:
        return not self.inputs and self.motion is None

    def current(self) -> _ObjectDraft | None:
        objects = self.outputs if self.motion is not None else self.inputs
        return objects[-1] if objects else None


class _Reader:
    """Reads one text line by line; `fail` raises with the current file and line."""

    def __init__(self, source: str, strict: bool) -> None:
        self.source = source
        self.strict = strict
        self.line = 0
        self.units: list[FunctionalUnit] = []
        self.comments: list[str] = []
        self.unit = _UnitDraft()
        self.warnings: list[str] = []
        self.spaced = False  # a line's fields were parted by spaces: said once per text

    def fail(self, message: str, line: int | None = None) -> FoonFormatError:
        return FoonFormatError(self.source, self.line if line is None else line, message)

    def tolerate(self, message: str, line: int | None = None) -> None:
        """A slip the default reading repairs: an error when strict, else a warning."""
        if self.strict:
            raise self.fail(message, line)
        self.warnings.append(f"{self.source}:{self.line if line is None else line}: {message}")

    def feed(self, raw: str) -> None:
        self.line += 1
        text = raw.rstrip("\r\n")
        stripped = text.strip()
        if not stripped:
            return
        if stripped.startswith("#"):
            self.comments.append(stripped)
        elif stripped.startswith(UNIT_END):
            if stripped != UNIT_END:
                raise self.fail(f"unexpected text after '//': {stripped!r}")
            self.close_unit()
        elif "\t" not in text and _SPACED_FIELDS.search(text):
            if not self.spaced:
                self.tolerate("fields separated by spaces, not tabs: read as tabs here and after")
                self.spaced = True
            self.tagged(_SPACED_FIELDS.split(text.strip()))
        else:
            self.tagged(text.split("\t"))

    def tagged(self, fields: list[str]) -> None:
        match = _TAG.fullmatch(fields[0].strip())
        if match is None:
            raise self.fail(f"unknown line tag {fields[0]!r} (expected O, S, M, // or #)")
        if self.unit.is_empty():
            self.unit.start = self.line
        letter, number = match.group(1), match.group(2)
        item_id = int(number) if number else None
        {"O": self.object_line, "S": self.state_line, "M": self.motion_line}[letter](
            fields[1:], item_id)

    def object_line(self, fields: list[str], node_id: int | None) -> None:
        fields = _drop_trailing_blanks(fields)
        if len(fields) not in (2, 3):
            raise self.fail(f"an O line needs a label and a flag, got {len(fields)} fields")
        label, flag = fields[0].strip(), fields[1].strip()
        if not label:
            raise self.fail("empty object label")
        if flag not in ("0", "1"):
            if not flag.isdigit() or int(flag) > 1:
                raise self.fail(f"bad object flag {flag!r} for {label!r} (expected 0 or 1)")
            self.tolerate(f"bad object flag {flag!r} for {label!r}: read as {int(flag)}")
        goal_mark = self.number(fields[2], "goal mark") if len(fields) == 3 else None
        draft = _ObjectDraft(label, int(flag) == 1, node_id, goal_mark)
        target = self.unit.outputs if self.unit.motion is not None else self.unit.inputs
        target.append(draft)

    def state_line(self, fields: list[str], state_id: int | None) -> None:
        current = self.unit.current()
        if current is None:
            where = "after M" if self.unit.motion is not None else "in this unit"
            raise self.fail(f"S line before any O line {where}")
        fields = _drop_trailing_blanks(fields)
        if not fields or not fields[0].strip():
            raise self.fail("empty state name")
        name, args = self.split_name(fields[0].strip(), [f.strip() for f in fields[1:]])
        relative, contents = self.state_args("".join(args))
        current.states.append(State(name, relative, contents, state_id))

    def split_name(self, name: str, args: list[str]) -> tuple[str, list[str]]:
        """A few FOON files write the argument into the name field (`under [pan]`)."""
        if not args:
            match = _TRAILING_ARG.match(name)
            if match and match.group(1):
                return match.group(1), [match.group(2)]
        for bracket in "[]{}":
            if bracket in name:
                raise self.fail(f"unexpected {bracket!r} in state name {name!r}")
        return name, args

    def state_args(self, text: str) -> tuple[str | None, tuple[str, ...]]:
        relative: str | None = None
        contents: tuple[str, ...] | None = None
        position = 0
        for match in _ARG.finditer(text):
            if text[position:match.start()].strip():
                break
            position = match.end()
            if match.group(1) is not None:
                if relative is not None:
                    raise self.fail(f"two relative objects [..] in {text!r}")
                relative = match.group(1).strip()
                if not relative:
                    raise self.fail("empty relative object []")
            else:
                if contents is not None:
                    raise self.fail(f"two contents lists {{..}} in {text!r}")
                contents = tuple(c.strip() for c in match.group(2).split(",") if c.strip())
        rest = text[position:].strip()
        if rest:
            if rest[0] in "[{" and not _ARG.match(rest):
                raise self.fail(f"unterminated bracket in state argument {rest!r}")
            raise self.fail(f"state argument must be [object] or {{a,b}}, got {rest!r}")
        return relative, contents or ()

    def motion_line(self, fields: list[str], motion_id: int | None) -> None:
        if not self.unit.inputs:
            raise self.fail("M line before any input object")
        if self.unit.motion is not None:
            self.tolerate("second M line in one functional unit (missing '//'?): read as the "
                          "start of the next unit")
            self.split_at_second_motion()
        fields = _drop_trailing_blanks(fields)
        if not fields or not fields[0].strip():
            raise self.fail("M line without a motion name")
        self.unit.motion = fields[0]
        self.unit.motion_id = motion_id
        self.unit.times = self.times(fields[1:])

    def split_at_second_motion(self) -> None:
        outputs, inputs = _split_outputs(self.unit.outputs)
        self.unit.outputs = outputs
        self.close_unit()
        self.unit.inputs, self.unit.start = inputs, self.line

    def times(self, fields: list[str]) -> tuple[str, ...]:
        """`<a,b>`, `<Assumed>` or one or two bare fields. FOON-111 has a few `<Assumed`
        without the closing `>`; that is accepted, a stray `>` or `<` inside is not."""
        fields = [f.strip() for f in fields]
        if not fields:
            return ()
        if fields[0].startswith("<"):
            if len(fields) > 1:
                raise self.fail(f"text after the <..> timestamps: {fields[1]!r}")
            inner = fields[0][1:].removesuffix(">")
            if "<" in inner or ">" in inner:
                raise self.fail(f"malformed timestamps {fields[0]!r}")
            return tuple(t.strip() for t in inner.split(",") if t.strip())
        if len(fields) > 2:
            raise self.fail(f"an M line takes at most two timestamps, got {len(fields)}")
        if any(c in f for f in fields for c in "<>,"):
            raise self.fail(f"malformed timestamps {' '.join(fields)!r}")
        return tuple(fields)

    def number(self, text: str, what: str) -> int:
        text = text.strip()
        if not text.isdigit():
            raise self.fail(f"{what} must be a number, got {text!r}")
        return int(text)

    def close_unit(self) -> None:
        unit = self.unit
        if unit.is_empty():
            self.unit = _UnitDraft()
            return
        if unit.motion is None:
            self.tolerate(f"functional unit starting at line {unit.start} has no M line: skipped")
            self.unit = _UnitDraft()
            return
        if not unit.outputs:
            self.tolerate(f"functional unit starting at line {unit.start} has no output "
                          "objects after its M line")
        self.units.append(FunctionalUnit(
            tuple(o.build() for o in unit.inputs), unit.motion,
            tuple(o.build() for o in unit.outputs), unit.times, unit.motion_id))
        self.unit = _UnitDraft()


def _split_outputs(outputs: list[_ObjectDraft]) -> tuple[list[_ObjectDraft], list[_ObjectDraft]]:
    """The objects between two M lines of one unit, as the first unit's outputs and the next
    unit's inputs: the next unit restates what the first left, so its inputs start at the
    first label met twice; with none met twice, its inputs are the first unit's outputs."""
    labels = [draft.label for draft in outputs]
    split = next((i for i, label in enumerate(labels) if label in labels[:i]), None)
    if split is None:
        return outputs, [replace(draft, states=list(draft.states)) for draft in outputs]
    return outputs[:split], outputs[split:]


def _drop_trailing_blanks(fields: list[str]) -> list[str]:
    while fields and not fields[-1].strip():
        fields = fields[:-1]
    return fields


def parse_subgraph(text: str, source: str = "<string>", name: str | None = None, *,
                   strict: bool = False) -> Subgraph:
    """Read FOON text (either variant). `source` names the text in errors; `name` defaults
    to the source's file stem; `strict` makes every repaired slip an error."""
    reader = _Reader(source, strict)
    for raw in text.splitlines():
        reader.feed(raw)
    reader.close_unit()  # a missing final `//` is accepted
    if not reader.units:
        raise reader.fail("no functional units", max(reader.line, 1))
    return Subgraph(name if name is not None else Path(source).stem,
                    tuple(reader.units), tuple(reader.comments), tuple(reader.warnings))


def read_subgraph(path: Path | str, *, strict: bool = False) -> Subgraph:
    """One FOON text file; the subgraph is named after the file's stem."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InvalidInputError(f"cannot read FOON file {str(path)!r}: {exc.strerror}") from exc
    try:
        text = data.decode("utf-8-sig")  # a byte-order mark, as Windows editors write, is no text
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise FoonFormatError(str(path), line, "not UTF-8 text") from exc
    return parse_subgraph(text, source=str(path), name=path.stem, strict=strict)


def read_subgraphs(folder: Path | str, *, strict: bool = False) -> list[Subgraph]:
    """Every `*.txt` in `folder`, sorted by file name."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InvalidInputError(f"FOON folder not found: {str(folder)!r}")
    return [read_subgraph(p, strict=strict) for p in sorted(folder.glob("*.txt"))]


# ----------------------------------------------------------------------------- writing


class _Ids:
    """Index numbers for the ID'd variant: a node's own ID where it has one, otherwise one
    number per distinct label, state name or motion, counted on from the largest ID seen."""

    def __init__(self, known: dict[str, int]) -> None:
        self.known = dict(known)
        self.next = max(self.known.values(), default=-1) + 1

    def of(self, key: str, own: int | None) -> int:
        if own is not None:
            return own
        if key not in self.known:
            self.known[key] = self.next
            self.next += 1
        return self.known[key]


def _id_tables(subgraph: Subgraph) -> tuple[_Ids, _Ids, _Ids]:
    objects: dict[str, int] = {}
    states: dict[str, int] = {}
    motions: dict[str, int] = {}
    for unit in subgraph.units:
        if unit.motion_id is not None:
            motions.setdefault(unit.motion, unit.motion_id)
        for node in unit.inputs + unit.outputs:
            if node.node_id is not None:
                objects.setdefault(node.label, node.node_id)
            for s in node.states:
                if s.state_id is not None:
                    states.setdefault(s.name, s.state_id)
    return _Ids(objects), _Ids(states), _Ids(motions)


def _state_line(state: State, tag: str) -> str:
    parts = [tag, state.name]
    if state.relative is not None:
        parts.append(f"[{state.relative}]")
    if state.contents:
        parts.append("{" + ",".join(state.contents) + "}")
    return "\t".join(parts)


def _object_lines(node: ObjectNode, ids: tuple[_Ids, _Ids, _Ids] | None) -> list[str]:
    tag = f"O{ids[0].of(node.label, node.node_id)}" if ids else "O"
    head = [tag, node.label, "1" if node.moves else "0"]
    if node.goal_mark is not None:
        head.append(str(node.goal_mark))
    lines = ["\t".join(head)]
    for s in node.states:
        state_tag = f"S{ids[1].of(s.name, s.state_id)}" if ids else "S"
        lines.append(_state_line(s, state_tag))
    return lines


def _unit_lines(unit: FunctionalUnit, ids: tuple[_Ids, _Ids, _Ids] | None) -> list[str]:
    lines = [line for node in unit.inputs for line in _object_lines(node, ids)]
    tag = f"M{ids[2].of(unit.motion, unit.motion_id)}" if ids else "M"
    motion = [tag, unit.motion]
    if unit.times:
        motion.append("<" + ",".join(unit.times) + ">")
    lines.append("\t".join(motion))
    lines += [line for node in unit.outputs for line in _object_lines(node, ids)]
    lines.append(UNIT_END)
    return lines


def format_subgraph(subgraph: Subgraph, with_ids: bool = False) -> str:
    """Canonical FOON text: comments first, then each unit closed by `//`; one tab between
    fields, timestamps as `<a,b>`. `with_ids` writes the ID'd variant."""
    ids = _id_tables(subgraph) if with_ids else None
    lines = list(subgraph.comments)
    for unit in subgraph.units:
        lines += _unit_lines(unit, ids)
    return "\n".join(lines) + "\n"


def write_subgraph(subgraph: Subgraph, path: Path | str, with_ids: bool = False) -> None:
    """Write atomically: a temporary file beside `path`, then a rename, so a reader never
    sees half a file."""
    path = Path(path)
    text = format_subgraph(subgraph, with_ids)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise

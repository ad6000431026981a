"""FOON text: round trips over FOON-111 in both variants, and malformed input named by line."""

from __future__ import annotations

import pytest

from domains.errors import FoonFormatError, InvalidInputError
from domains.foon.format import format_subgraph, parse_subgraph, read_subgraph, read_subgraphs, write_subgraph
from domains.foon.model import State

# A made-up two-unit recipe (not FOON data): toast a slice of bread, then butter it.
TOAST = """# Source:\tmade up for the tests
//
O\ttoaster\t0
S\toff (ready)
O\tbread\t1
S\tsliced
S\tin\t[bag]
M\tpick-and-place*\t<0:01,0:03>
O\ttoaster\t0
S\tcontains\t{bread}
O\tbread\t1
S\tsliced
S\tin\t[toaster]
//
O\tbread\t1
S\tsliced
S\tin\t[toaster]
O\tbutter\t0
S\tcoated\t[knife]{salted, }
M3\tspread \tAssumed\tAssumed
O\ttoast\t0\t4
S\tcontains\t{bread,butter}
S\tbuttered
"""


def test_parses_both_argument_kinds_times_and_marks():
    sub = parse_subgraph(TOAST, "toast.txt")
    assert sub.name == "toast" and len(sub.units) == 2
    first, second = sub.units
    assert first.motion == "pick-and-place*" and first.motion_name == "pick-and-place"
    assert first.times == ("0:01", "0:03")
    assert first.inputs[0].state("off (ready)") == State("off (ready)")
    assert first.outputs[0].contents == ("bread",)
    assert first.inputs[1].location == ("in", "bag") and first.inputs[1].moves
    assert second.inputs[1].states[0] == State("coated", "knife", ("salted",))
    assert second.motion_name == "spread" and second.motion_id == 3
    assert second.times == ("Assumed", "Assumed")
    assert second.outputs[0].goal_mark == 4
    assert sub.comments == ("# Source:\tmade up for the tests",)


@pytest.mark.parametrize("with_ids", [False, True])
def test_hand_written_round_trip_keeps_ids_and_marks(with_ids):
    sub = parse_subgraph(TOAST, "toast.txt")
    text = format_subgraph(sub, with_ids=with_ids)
    again = parse_subgraph(text, "again.txt", name="toast")
    assert again == sub
    assert format_subgraph(again, with_ids=with_ids) == text
    assert again.units[1].outputs[0].goal_mark == 4
    if with_ids:
        assert again.units[1].motion_id == 3
        assert all(n.node_id is not None for u in again.units for n in u.inputs)


def test_ids_are_one_number_per_label():
    text = format_subgraph(parse_subgraph(TOAST), with_ids=True)
    bread_tags = {line.split("\t")[0] for line in text.splitlines() if "\tbread\t" in line}
    assert len(bread_tags) == 1 and bread_tags.pop().startswith("O")


def test_round_trip_every_foon_file_both_variants(foon_dir, tmp_path):
    subgraphs = read_subgraphs(foon_dir / "subgraphs")
    assert len(subgraphs) >= 80
    for sub in subgraphs:
        for with_ids in (False, True):
            path = tmp_path / f"{sub.name}.txt"
            write_subgraph(sub, path, with_ids=with_ids)
            assert read_subgraph(path) == sub, (sub.name, with_ids)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left


def test_read_subgraphs_sorted_and_named(foon_dir):
    names = [s.name for s in read_subgraphs(foon_dir / "subgraphs")]
    assert names == sorted(names) and names[0].startswith("0001")


def test_write_is_atomic_on_failure(tmp_path, monkeypatch):
    path = tmp_path / "toast.txt"
    path.write_text("old")
    sub = parse_subgraph(TOAST)

    def boom(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr("domains.foon.format.os.replace", boom)
    with pytest.raises(OSError):
        write_subgraph(sub, path)
    assert path.read_text() == "old" and list(tmp_path.iterdir()) == [path]


def test_missing_final_unit_end_and_lenient_slips():
    text = "O\tcup\t00\nM\tfill\nO\tcup\t1\n"
    sub = parse_subgraph(text)
    assert len(sub.units) == 1 and sub.units[0].times == ()
    no_outputs = "O\tcup\t0\nM\tfill\t<Assumed\n//\n"
    assert parse_subgraph(no_outputs).units[0].outputs == ()
    assert parse_subgraph(no_outputs).units[0].times == ("Assumed",)
    with pytest.raises(FoonFormatError, match=r"<string>:1: bad object flag '00'"):
        parse_subgraph(text, strict=True)
    with pytest.raises(FoonFormatError, match=r"<string>:3: .*no output objects"):
        parse_subgraph(no_outputs, strict=True)


def test_fields_parted_by_spaces_read_as_tabs_and_say_so_once():
    spaced = parse_subgraph("O    cup    0\nS    contains    {milk}\nM  pour  <Assumed>\nO  cup  1\n")
    tabbed = parse_subgraph("O\tcup\t0\nS\tcontains\t{milk}\nM\tpour\t<Assumed>\nO\tcup\t1\n")
    assert spaced.units == tabbed.units
    assert spaced.warnings == (
        "<string>:1: fields separated by spaces, not tabs: read as tabs here and after",)
    with pytest.raises(FoonFormatError, match="fields separated by spaces"):
        parse_subgraph("O    cup    0\nM\tpour\nO\tcup\t1\n", strict=True)


def test_state_argument_inside_the_name_field():
    sub = parse_subgraph("O\tpan\t0\nS\tunder [lid]\nM\tlift\nO\tpan\t1\n")
    assert sub.units[0].inputs[0].states == (State("under", "lid"),)


BAD = [
    ("X\tcup\t0\n", 1, "unknown line tag"),
    ("O1a\tcup\t0\n", 1, "unknown line tag"),
    ("S\thot\n", 1, "S line before any O"),
    ("O\tcup\t0\nM\tpour\nS\thot\n", 3, "S line before any O line after M"),
    ("O\tcup\t0\nS\tin\t[bowl\nM\tpour\nO\tcup\t1\n", 2, "unterminated bracket"),
    ("O\tcup\t0\nS\tcontains\t{a,b\nM\tpour\nO\tcup\t1\n", 2, "unterminated bracket"),
    ("O\tcup\t0\nS\tin\tbowl\nM\tpour\nO\tcup\t1\n", 2, "must be \\[object\\]"),
    ("O\tcup\t0\nS\tin\t[a][b]\nM\tpour\nO\tcup\t1\n", 2, "two relative objects"),
    ("O\tcup\t0\nS\tin\t[]\nM\tpour\nO\tcup\t1\n", 2, "empty relative object"),
    ("O\tcup\t0\nS\t\t[a]\n", 2, "empty state name"),
    ("O\tcup\t2\nM\tpour\nO\tcup\t1\n", 1, "bad object flag '2'"),
    ("O\tcup\tyes\nM\tpour\nO\tcup\t1\n", 1, "bad object flag"),
    ("O\tcup\nM\tpour\nO\tcup\t1\n", 1, "needs a label and a flag"),
    ("O\t\t0\n", 1, "empty object label"),
    ("O\tcup\t0\tx\n", 1, "goal mark must be a number"),
    ("M\tpour\n", 1, "M line before any input"),
    ("O\tcup\t0\nM\t\n", 2, "without a motion name"),
    ("O\tcup\t0\nM\tpour\t<1,2>\tx\n", 2, "text after the <..> timestamps"),
    ("O\tcup\t0\nM\tpour\t<1<2>\n", 2, "malformed timestamps"),
    ("O\tcup\t0\nM\tpour\t1\t2\t3\n", 2, "at most two timestamps"),
    ("O\tcup\t0\nM\tpour\nO\tcup\t1\n// end\n", 4, "unexpected text after '//'"),
    ("# only a comment\n//\n", 2, "no functional units"),
    ("", 1, "no functional units"),
]


@pytest.mark.parametrize("text,line,message", BAD)
def test_malformed_input_names_file_and_line(text, line, message):
    with pytest.raises(FoonFormatError, match=rf"^bad\.txt:{line}: .*{message}") as info:
        parse_subgraph(text, "bad.txt")
    assert info.value.source == "bad.txt" and info.value.line == line


def test_file_errors_name_the_path(tmp_path):
    with pytest.raises(InvalidInputError, match="nope.txt"):
        read_subgraph(tmp_path / "nope.txt")
    with pytest.raises(InvalidInputError, match="absent"):
        read_subgraphs(tmp_path / "absent")
    bad = tmp_path / "latin.txt"
    bad.write_bytes(b"O\tcr\xe8me\t0\n")
    with pytest.raises(FoonFormatError, match=r"latin\.txt:1: not UTF-8"):
        read_subgraph(bad)
    broken = tmp_path / "broken.txt"
    broken.write_text("O\tcup\t0\nM\tpour\nO\tcup\t1\nS\t{a\n")
    with pytest.raises(FoonFormatError, match=r"broken\.txt:4: "):
        read_subgraph(broken)

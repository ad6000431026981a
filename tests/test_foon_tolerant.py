"""The tolerant reader: the slips real FOON files hold are repaired with a warning that names
the file and line, and are errors naming the line with `strict` (hand-written snippets)."""

from __future__ import annotations

import pytest

from domains.errors import FoonFormatError
from domains.foon.format import parse_subgraph

# A unit whose `//` is missing before the next unit's inputs, which restate the bowl.
MISSING_END = ("O\tbowl\t0\nS\tcontains\t{flour}\nO\tsugar\t1\nS\tin\t[bag]\nM\tpour\n"
               "O\tbowl\t0\nS\tcontains\t{flour,sugar}\n"
               "O\tbowl\t0\nS\tcontains\t{flour,sugar}\nO\twhisk\t1\nM\tmix\n"
               "O\tbowl\t0\nS\tcontains\t{batter}\n//\n")
NO_MOTION = ("O\tcup\t0\nS\tempty\n//\n"
             "O\tcup\t0\nO\tmilk\t1\nS\tin\t[carton]\nM\tpour\nO\tcup\t0\nS\tcontains\t{milk}\n//\n")


def test_a_second_motion_line_starts_the_next_unit():
    subgraph = parse_subgraph(MISSING_END, "tart.txt")
    assert [u.motion for u in subgraph.units] == ["pour", "mix"]
    pour, mix = subgraph.units
    assert [n.label for n in pour.outputs] == ["bowl"]
    assert [n.label for n in mix.inputs] == ["bowl", "whisk"]
    assert mix.inputs[0].contents == ("flour", "sugar")
    assert subgraph.warnings == ("tart.txt:11: second M line in one functional unit (missing "
                                 "'//'?): read as the start of the next unit",)


def test_with_no_restated_input_the_next_unit_starts_from_what_the_first_left():
    text = "O\tegg\t1\nM\tcrack\nO\tegg\t0\nS\tcracked\nM\tbeat\nO\tegg\t0\nS\tbeaten\n"
    crack, beat = parse_subgraph(text).units
    assert crack.outputs == beat.inputs and beat.outputs[0].state("beaten")


def test_a_unit_without_a_motion_is_skipped():
    subgraph = parse_subgraph(NO_MOTION, "milk.txt")
    assert [u.motion for u in subgraph.units] == ["pour"]
    assert subgraph.warnings == ("milk.txt:3: functional unit starting at line 1 has no M line: "
                                 "skipped",)


@pytest.mark.parametrize("text, line, message", [
    (MISSING_END, 11, "second M line"), (NO_MOTION, 3, "starting at line 1 has no M line")])
def test_strict_reading_makes_each_repair_an_error_naming_the_line(text, line, message):
    with pytest.raises(FoonFormatError, match=rf"^bad\.txt:{line}: .*{message}"):
        parse_subgraph(text, "bad.txt", strict=True)


def test_a_clean_file_has_no_warnings():
    assert parse_subgraph("O\tcup\t0\nM\tpour\nO\tcup\t1\n//\n").warnings == ()

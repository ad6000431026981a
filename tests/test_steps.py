"""The step-line grammar: lines round-trip, and every malformed line is refused by name."""

import pytest

from domains.errors import InvalidInputError
from domains.steps import StepLine, format_steps, parse_steps

METHOD = """1. crack | egg | in | mixing bowl
- sprinkle | salt, pepper | in | mixing bowl
# a comment
whisk | Egg,  salt, pepper | in | mixing bowl => beaten egg
"""


def test_lines_parse_into_steps_and_round_trip():
    steps = parse_steps(METHOD)
    assert steps[2] == StepLine("whisk", ("egg", "salt", "pepper"), "in", "mixing bowl", "beaten egg")
    assert steps[0].names() == ("egg", "mixing bowl")
    assert parse_steps(format_steps(steps)) == steps


@pytest.mark.parametrize("line, message", [
    ("chop the onion", "expected 'verb | objects | relation | target'"),
    ("cut | onion | at | cutting board", "relation must be one of"),
    ("cut |  | on | cutting board", "an empty name"),
    ("cut | onion; garlic | on | cutting board", "is not a name"),
    ("mix | egg, egg | in | mixing bowl", "named twice"),
    ("9 | egg | in | mixing bowl", "is not a word"),
    ("", "no step lines"),
])
def test_a_malformed_line_is_refused_with_its_reason(line, message):
    with pytest.raises(InvalidInputError, match=message):
        parse_steps(line)

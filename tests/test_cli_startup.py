"""The command line starts fast: `hybridplan --help` and the import of `hybridplan.cli`
load none of the heavy libraries (seconds each), and every option says what it does."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pytest

import hybridplan
from hybridplan.cli import COMMANDS, build_parser

HEAVY = ("torch", "transformers", "unified_planning")


def modules_loaded_by(code: str) -> list[str]:
    """The heavy libraries in sys.modules after running `code` in a fresh interpreter."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return json.loads(result.stdout.splitlines()[-1])


def test_importing_the_cli_loads_no_heavy_library():
    assert modules_loaded_by("import hybridplan.cli") == []


def test_top_level_help_loads_no_heavy_library():
    code = ("from hybridplan.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass")
    assert modules_loaded_by(code) == []


def test_the_package_still_offers_plan_and_verify():
    from hybridplan.pipeline import plan_and_verify

    assert hybridplan.plan_and_verify is plan_and_verify
    with pytest.raises(AttributeError, match="no_such_name"):
        hybridplan.no_such_name  # noqa: B018


def parsers_of(parser: argparse.ArgumentParser, path: str):
    """`parser` and every parser below it, with the command words that reach it."""
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from parsers_of(sub, f"{path} {name}")


@pytest.mark.parametrize("command", COMMANDS)
def test_every_option_and_subcommand_has_a_help_text(command):
    parsers = dict(parsers_of(build_parser(command), "hybridplan"))
    assert f"hybridplan {command}" in parsers
    for path, parser in parsers.items():
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                helped = {choice.dest for choice in action._choices_actions if choice.help}
                assert helped == set(action.choices), f"{path}: a subcommand without help"
            else:
                assert action.help, f"{path} {'/'.join(action.option_strings) or action.dest}: no help"


def test_the_top_level_help_describes_the_tool_not_the_code():
    text = build_parser().format_help()
    assert "ingredients" in text and "plan" in text
    assert "hybridplan/" not in text and ".py" not in text

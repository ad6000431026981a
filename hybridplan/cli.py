"""Plan a dish from the ingredients at hand, and check the plan before anyone cooks it.

A learned model proposes the cooking steps; a symbolic validator checks that every step can
be taken in the kitchen and that the plan makes the dish; a plan it rejects is repaired
step by step and checked again. Each step can also be tried on a simulated robot arm.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import NoReturn

from domains.errors import HybridPlanError

# Each command's module adds its options in `register(parser)`. Only the module of the
# command being run is imported: the others bring in torch, transformers or
# unified-planning, which take seconds to load.
COMMANDS: dict[str, str] = {
    "plan": "plan one dish with the ingredients at hand and check the plan",
    "simulate": "plan a dish, run each step on the simulated arm and save a picture of each",
    "report": "check a suite of cases and write Markdown, JUnit and JSON reports for CI",
    "study": "compare the hybrid with pure symbolic planners on recipes, variants, FOON and long meals",
    "recipes": "list the known recipes, or show one, and whether each one plans",
    "foon": "check a FOON data set: how much of it the planner can use",
    "learn": "turn recipes given as text into verified FOON recipes that plan can use",
    "train": "train a subgoal proposer on the cooking knowledge base",
    "evaluate": "measure a proposer's success rate on unseen ingredients and recipes",
    "serve": "plan over HTTP on this machine (POST /plan), the model kept loaded",
}
EPILOG = "Run 'hybridplan COMMAND --help' for a command's options. Errors in the input exit with code 2."


class OneLineParser(argparse.ArgumentParser):
    """A parser whose usage errors are one line, as every other input error is (argparse's
    own print the whole usage first); subcommand parsers are made of the same class."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser, with the options of `command` (of none when None)."""
    parser = OneLineParser(prog="hybridplan", description=__doc__, epilog=EPILOG,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                       title="commands")
    for name, summary in COMMANDS.items():
        sub = subparsers.add_parser(name, help=summary, description=summary,
                                    formatter_class=argparse.RawDescriptionHelpFormatter)
        if name == command:
            importlib.import_module(f"hybridplan.commands.{name}").register(sub)
    return parser


def command_named(argv: list[str]) -> str | None:
    """The command `argv` asks for: its first word that is not an option (the top level
    takes no option with a value)."""
    return next((word for word in argv if not word.startswith("-")), None)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser(command_named(argv)).parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except HybridPlanError as error:
        print(f"hybridplan {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hybridplan {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

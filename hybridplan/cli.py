"""The `hybridplan` command line. Each subcommand lives in `hybridplan/commands/<name>.py`
with `register(subparsers)`; errors a user can cause exit with code 2 and one line."""

from __future__ import annotations

import argparse
import importlib
import sys

from domains.errors import HybridPlanError

COMMANDS = ("plan", "report", "study", "simulate", "recipes", "foon", "train", "evaluate")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hybridplan", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"hybridplan.commands.{name}").register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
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

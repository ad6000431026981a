"""Checks the commands share, made before any model loads, so a bad option costs no wait."""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from domains.errors import InvalidInputError
from hybridplan.request import MAX_BEAMS, check_limits, merge_repeats, normal_request, split_names
from hybridplan.shopping_list import read_shopping_list

OPTION_NAMES = ("--beams", "--time-limit", "--planner-seconds")


def add_worker_options(p: argparse.ArgumentParser, workers: int) -> None:
    """Where many independent calls run (`hybridplan.workers`): --workers, --backend, --address."""
    from hybridplan.workers import BACKENDS

    p.add_argument("--workers", type=int, default=workers, metavar="N",
                   help=f"parallel workers (default {workers})")
    p.add_argument("--backend", choices=BACKENDS, default=BACKENDS[0],
                   help="a local process pool (default) or Ray")
    p.add_argument("--address", help="a Ray cluster's address (default: start a local Ray)")


def add_request_options(p: argparse.ArgumentParser, recipe_optional: bool = False) -> None:
    """The recipe, its ingredients and the limits of one plan_and_verify call
    (`recipe_optional`: the recipe may come from a file instead of a name)."""
    p.add_argument("recipe", nargs="?" if recipe_optional else None,
                   help='a recipe name, e.g. "chocolate brownie"; unknown names use '
                        'the nearest known recipe')
    p.add_argument("--ingredient", "-i", action="append", default=[], metavar="NAME",
                   help='an ingredient at hand (repeat; "bread, ham" is read as two, "flour, sifted" '
                        'as one). Names are matched ignoring case, extra spaces and a plural ending; '
                        'a shopping-list line ("2 cups flour, sifted") is read as its ingredient')
    p.add_argument("--ingredients-file", type=Path, metavar="LIST",
                   help="more ingredients at hand, a shopping list: one a line, as people write "
                        'them (headings such as "Dairy:", bullets, checkboxes and amounts are read '
                        'past); "-" reads standard input')
    p.add_argument("--beams", type=int, default=3,
                   help=f"candidate plans to search when the greedy proposal does not verify, 1 to "
                        f"{MAX_BEAMS} (default 3)")
    p.add_argument("--time-limit", type=float, default=30.0, metavar="S",
                   help="seconds for the whole call: proposal, repair and motion (default 30)")
    p.add_argument("--verbose", action="store_true",
                   help="let the simulator (pybullet) print its own messages on stderr")


def checked_ingredients(args: argparse.Namespace, planner_seconds: float = 0.0) -> list[str]:
    """The `-i` names, then the `--ingredients-file` list's, with commas split and the list's
    repeats read once (a notice on stderr for each), every name and limit checked as
    plan_and_verify will check them."""
    check_limits(args.beams, args.time_limit, planner_seconds, OPTION_NAMES)
    listed = read_shopping_list(args.ingredients_file) if args.ingredients_file is not None else []
    given, given_notices = split_names(args.ingredient)
    on_list, list_notices = split_names(listed)
    parts, repeats = merge_repeats([*given, *on_list], start=len(given))
    for notice in (*given_notices, *list_notices, *repeats):
        print(f"notice: {notice}", file=sys.stderr)
    if args.recipe is not None or parts:
        normal_request(args.recipe or "recipe", parts)
    return parts


def writable_folder(path: Path, flag: str) -> Path:
    """`path`, made if need be, once a file can be created in it; InvalidInputError with
    the reason otherwise."""
    if path.exists() and not path.is_dir():
        raise InvalidInputError(f"{flag} {path}: is a file, not a folder")
    problem = _cannot_write_in(path)
    if problem:
        raise InvalidInputError(f"{flag} {path}: cannot write there ({problem})")
    return path


def writable_file(path: Path | None, flag: str) -> None:
    """Nothing when `path` is None or a report could be written there; InvalidInputError
    naming the option otherwise."""
    if path is None:
        return
    if path.is_dir():
        raise InvalidInputError(f"{flag} {path}: is a folder, not a file")
    problem = _cannot_write_in(path.parent)
    if problem:
        raise InvalidInputError(f"{flag} {path}: cannot write there ({problem})")


def _cannot_write_in(folder: Path) -> str | None:
    """Why no file can be made in `folder` (made first if need be), or None. Tried, not
    guessed from permission bits, which root ignores and network file systems misreport."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        return error.strerror or type(error).__name__
    return None

"""Export a compiled recipe as PDDL files, and map PDDL's names back to the project's.

PDDL is stricter about names than unified-planning, so its writer renames what clashes
with a keyword (`exists` becomes `exists_`). Anyone reading a PDDL plan back, or a planner
log, needs that renaming undone; `pddl_names` gives it, down to the project's instance
names ("shaker#1") and skill combinations ("heat+mix").
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from unified_planning.io import PDDLWriter
from unified_planning.model import InstantaneousAction, Object

from domains.errors import InvalidInputError
from domains.pddl.compile import CompiledProblem

DOMAIN_FILE = "domain.pddl"
PROBLEM_FILE = "problem.pddl"


def write_pddl(compiled: CompiledProblem, folder: Path | str) -> tuple[Path, Path]:
    """Write `domain.pddl` and `problem.pddl` into `folder` (made if missing). Each file
    is written to a temporary name first and renamed, so a reader never sees half a file.
    Returns (domain path, problem path)."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise InvalidInputError(f"PDDL output folder {str(folder)!r} is not a folder")
    folder.mkdir(parents=True, exist_ok=True)
    writer = PDDLWriter(compiled.problem)
    domain = _write_atomic(folder / DOMAIN_FILE, writer.write_domain)
    problem = _write_atomic(folder / PROBLEM_FILE, writer.write_problem)
    return domain, problem


def _write_atomic(path: Path, write: Callable[[str], None]) -> Path:
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        write(temporary)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def pddl_names(compiled: CompiledProblem) -> dict[str, str]:
    """Every name the PDDL writer uses for this problem -> the project's name for it:
    objects -> instance names, actions -> their skills joined by "+", fluents and types
    -> their own names."""
    problem = compiled.problem
    writer = PDDLWriter(problem)
    writer.get_domain()  # the writer settles its renamings while it writes
    writer.get_problem()
    skills_of = {action.name: "+".join(skills) for skills, action in compiled.actions.items()}
    items = [*problem.all_objects, *problem.actions, *problem.fluents, *problem.user_types]
    names: dict[str, str] = {}
    for item in items:
        pddl = writer.get_pddl_name(item)
        names[pddl] = _project_name(writer.get_item_named(pddl), compiled, skills_of)
    return names


def _project_name(item, compiled: CompiledProblem, skills_of: dict[str, str]) -> str:
    if isinstance(item, Object):
        return compiled.names.get(item.name, item.name)
    if isinstance(item, InstantaneousAction):
        return skills_of.get(item.name, item.name)
    return item.name

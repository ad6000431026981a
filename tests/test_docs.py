"""The README stays a newcomer's page, its two commands stay the ones CI runs, and no
relative link in the README or docs/ points to a file that does not exist."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
CI_SCRIPT = ROOT / ".ci" / "run"
MAX_README_CHARS = 15_000

# The house rules pin the main job character for character; CI pins the test command.
MAIN_JOB = ('python3 -m venv .venv && .venv/bin/pip install -q torch==2.13.0 && '
            ".venv/bin/pip install -q -e '.[test]' && .venv/bin/hybridplan plan \"chocolate brownie\" "
            '-i butter -i water -i "brownie mix" -i "egg yolk" -i sugar -i lemon')

FENCED_BLOCK = re.compile(r"^```[^\n]*\n(.*?)^```", re.MULTILINE | re.DOTALL)
INLINE_CODE = re.compile(r"`[^`\n]*`")
MARKDOWN_LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def readme_command(label: str) -> str:
    """The one-line command in the first code block after the paragraph that starts `**label**`."""
    text = README.read_text(encoding="utf-8")
    start = text.find(f"**{label}**")
    assert start >= 0, f"README.md has no paragraph starting **{label}**"
    block = FENCED_BLOCK.search(text, start)
    assert block, f"README.md has no code block after **{label}**"
    lines = [line for line in block.group(1).splitlines() if line.strip()]
    assert len(lines) == 1, f"the {label} block should hold one command line, got {lines}"
    return lines[0]


def ci_commands() -> list[str]:
    """The command lines of .ci/run, continuation lines joined, comments dropped."""
    joined = CI_SCRIPT.read_text(encoding="utf-8").replace("\\\n", " ")
    return [line.strip() for line in joined.splitlines()
            if line.strip() and not line.lstrip().startswith("#")]


def setup_part(command: str) -> str:
    """Everything before the command's last `&&`: the fresh-machine setup."""
    return command.rsplit(" && ", 1)[0]


def relative_links(markdown: Path) -> list[str]:
    """Link targets that are paths in this repository (no scheme, not a bare #anchor),
    outside code, with any #anchor cut off."""
    text = INLINE_CODE.sub("", FENCED_BLOCK.sub("", markdown.read_text(encoding="utf-8")))
    targets = (match.group(1) for match in MARKDOWN_LINK.finditer(text))
    return [t.split("#", 1)[0] for t in targets
            if not re.match(r"^[a-z][a-z0-9+.-]*:", t, re.IGNORECASE) and not t.startswith("#")]


def test_readme_is_short():
    size = len(README.read_text(encoding="utf-8"))
    assert size <= MAX_README_CHARS, f"README.md has {size} characters, at most {MAX_README_CHARS}"


def test_readme_test_command_is_the_one_ci_runs():
    command = readme_command("Tests")
    assert command in ci_commands(), f"{CI_SCRIPT} does not run the README's test command: {command}"


def test_readme_main_job_is_pinned_and_sets_up_as_ci_does():
    command = readme_command("Main job")
    assert command == MAIN_JOB, f"the README's main job changed: {command}"
    ci_setups = {setup_part(line) for line in ci_commands() if " && " in line}
    assert setup_part(command) in ci_setups, f"the main job's setup differs from {CI_SCRIPT}'s"


DOCUMENTS = [README, *sorted((ROOT / "docs").glob("*.md"))]


@pytest.mark.parametrize("markdown", DOCUMENTS, ids=lambda path: str(path.relative_to(ROOT)))
def test_relative_links_point_to_files(markdown):
    missing = [target for target in relative_links(markdown)
               if target and not (markdown.parent / target).exists()]
    assert not missing, f"{markdown.relative_to(ROOT)} links to missing files: {missing}"

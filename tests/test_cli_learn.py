"""`hybridplan learn` and `plan --recipe-file`, as a user runs them (the rules backend:
no language model loads in the default tests)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hybridplan.cli import main

DATA = Path(__file__).parent / "data" / "intake"
OMELETTE = DATA / "paragraph_steps.txt"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_a_learned_recipe_is_saved_and_planned_from_its_file(capsys, tmp_path):
    code, out, _ = run(capsys, "learn", OMELETTE, "--backend", "rules", "--out", tmp_path, "--json")
    summary = json.loads(out)
    assert code == 0 and summary["recipes"] == summary["accepted"] == 1
    assert summary["backend"] == "rules" and summary["attempts"] == 1
    (result,) = summary["results"]
    assert result["status"] == "accepted" and Path(result["file"]).is_file()
    code, out, _ = run(capsys, "plan", "--recipe-file", result["file"], "--format", "json")
    report = json.loads(out)
    assert code == 0 and report["status"] in ("verified", "repaired")
    assert "rules converter" in report["resolved"]["learned"]
    assert report["ingredients"] == ["chives", "egg"]  # "chopped chives": chopped before the whisking


def test_a_recipe_as_text_is_learned_and_planned_in_one_call(capsys):
    code, out, _ = run(capsys, "plan", "--recipe-file", OMELETTE, "--backend", "rules", "-i", "egg",
                       "-i", "chives", "--format", "json")
    assert code == 0 and json.loads(out)["status"] in ("verified", "repaired")


def test_a_recipe_needing_a_grill_is_refused_with_the_reason(capsys, tmp_path):
    text = OMELETTE.read_text().replace("Pour into a hot pan", "Pour onto the hot grill")
    path = tmp_path / "grilled.txt"
    path.write_text(text)
    code, out, _ = run(capsys, "learn", path, "--backend", "rules", "--out", tmp_path / "out", "--json")
    (result,) = json.loads(out)["results"]
    assert code == 1 and result["status"] == "refused" and "grill" in result["reason"]
    assert not list((tmp_path / "out").iterdir())


@pytest.mark.parametrize("argv, message", [
    (["learn", "/no/such/recipe.txt", "--backend", "rules"], "no such file"),
    (["learn", OMELETTE, "--attempts", "0"], "--attempts 0"),
    (["learn", OMELETTE, "--backend", "openai"], "needs --llm-url and --llm-model"),
    (["learn", OMELETTE, "--backend", "rules", "--out", OMELETTE], "is a file"),
    (["plan", "--recipe-file", OMELETTE, "omelette"], "one of the two"),
    (["plan", "-i", "egg"], "one of the two"),
    (["plan", "--recipe-file", DATA / "rows.jsonl", "--backend", "rules"], "plan one at a time"),
])
def test_bad_requests_exit_2_with_one_line(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1


def test_the_cli_backends_are_the_librarys():
    """The CLI names them without importing the library (its --help stays fast)."""
    from hybridplan.commands.learn import BACKENDS, DEFAULT_BACKEND
    from learned.convert import backends

    assert DEFAULT_BACKEND == backends.DEFAULT_BACKEND
    assert set(BACKENDS) == set(backends.BACKENDS)


def test_a_text_that_is_not_learned_is_a_failed_report_in_the_format_asked(capsys, tmp_path):
    path = tmp_path / "grilled.txt"
    path.write_text(OMELETTE.read_text().replace("Pour into a hot pan", "Pour onto the hot grill"))
    code, out, _ = run(capsys, "plan", "--recipe-file", path, "--backend", "rules", "--format", "json")
    report = json.loads(out)
    assert code == 1 and report["status"] == "failed" and report["steps"] == []
    assert report["reason"].startswith("the recipe could not be learned: ") and "grill" in report["reason"]
    assert report["resolved"]["learned"]["backend"] == "rules"

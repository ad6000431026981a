"""The hand-checked unseen-recipe sets: every gold passes the learn filter's checks, a
broken one does not, the files hold no row text, and the titles come back from ../shared."""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import replace
from pathlib import Path

import pytest

from domains.core import Subgoal
from hybridplan.checked import (
    CHECKED_DIR,
    authored_samples,
    check_gold,
    check_plan,
    checked_rows,
    checked_selection,
    gold_recipes,
    read_gold,
    web_samples,
)
from hybridplan.pseudo import DEVELOPMENT_ROWS, WEB_FILE, read_web_rows

GOLDS = gold_recipes()


def test_at_least_twenty_golds_from_the_development_half() -> None:
    assert len(GOLDS) >= 20
    assert all(1 <= g.row <= DEVELOPMENT_ROWS for g in GOLDS)
    assert len(set(checked_rows())) == len(GOLDS)


@pytest.mark.parametrize("gold", GOLDS, ids=lambda g: f"row{g.row}")
def test_every_gold_passes_the_filters_checks(gold) -> None:
    assert check_gold(gold.recipe) is None


@pytest.mark.parametrize("gold", GOLDS, ids=lambda g: f"row{g.row}")
def test_a_broken_gold_fails(gold) -> None:
    """Dropping the first step leaves the next ones without what they need; a step on a
    wrong object moves or works something the recipe has not got there."""
    steps = list(gold.recipe.subgoals)
    assert check_plan(gold.recipe, steps[1:]) is not None
    first = steps[0]
    other = next(i for i in gold.recipe.ingredients if i not in (first.object, first.target))
    wrong = [replace(first, object=other), *steps[1:]]
    assert check_plan(gold.recipe, wrong) is not None
    assert check_plan(gold.recipe, [*steps, Subgoal(("pick-and-place",), "no such thing", "on", "plate")])


def test_a_gold_whose_file_lost_a_unit_is_refused(tmp_path: Path) -> None:
    """The file itself broken: a unit cut out of the middle no longer chains."""
    gold = GOLDS[0]
    text = gold.path.read_text()
    units = text.split("//\n")
    broken = tmp_path / gold.path.name
    broken.write_text("//\n".join(units[:2] + units[3:]))
    from domains.errors import HybridPlanError

    try:
        reason = check_gold(read_gold(broken).recipe)
    except HybridPlanError as error:
        reason = str(error)
    assert reason is not None


def test_the_files_hold_only_structure() -> None:
    """No title, ingredient line or instruction of a row: the header names the row by number
    and hash, and every other line is FOON's own format."""
    for path in sorted(CHECKED_DIR.glob("*.txt")):
        lines = path.read_text().splitlines()
        header = [line for line in lines if line.startswith("#")]
        assert [h.split(":")[0] for h in header] == ["# recipe", "# split", "# category", "# source",
                                                    "# title-sha256"], path
        assert re.fullmatch(r"r\d{4}-[0-9a-f]{12}\.txt", path.name)
        for line in lines:
            assert line.startswith(("#", "O\t", "S\t", "M\t", "//")), (path, line)


def test_a_gold_without_its_row_is_refused(tmp_path: Path) -> None:
    from domains.errors import FoonFormatError

    text = GOLDS[0].path.read_text()
    bad = tmp_path / "bad.txt"
    bad.write_text(re.sub(r"# title-sha256: .*\n", "", text))
    with pytest.raises(FoonFormatError, match="title-sha256"):
        read_gold(bad)


def test_authored_requests_carry_the_projects_gold() -> None:
    unseen = authored_samples()
    every = authored_samples(unseen_only=False)
    assert len(unseen) == 6 and len(every) == 12
    assert all(s.subgoals and sorted(s.ingredients) for s in every)


@pytest.fixture(scope="module")
def web_file() -> Path:
    if not WEB_FILE.is_file():
        pytest.skip(f"{WEB_FILE} is absent: the web golds' titles are read from ../shared")
    return WEB_FILE


def test_the_golds_are_the_documented_selection(web_file: Path, foon_dir: Path) -> None:
    """The first rows by title hash among the development rows the title rule keeps,
    less those the kitchen lacks the equipment for."""
    picked = checked_selection(read_web_rows(web_file), len(GOLDS), foon_dir)
    assert sorted(row for row, lacking in picked if lacking is None) == [g.row for g in GOLDS]
    assert all(row <= DEVELOPMENT_ROWS for row, _ in picked)


def test_web_titles_come_back_by_hash(web_file: Path) -> None:
    samples = web_samples(web_file)
    assert len(samples) == len(GOLDS)
    for sample, gold in zip(samples, GOLDS, strict=True):
        assert hashlib.sha256(sample.recipe.encode()).hexdigest() == gold.title_sha256
        assert sorted(sample.ingredients) == sorted(gold.recipe.ingredients)
        assert sample.recipe.lower() not in gold.path.read_text().lower()  # the title stays out


def test_a_changed_row_is_refused(web_file: Path, tmp_path: Path) -> None:
    from domains.errors import FoonFormatError

    rows = web_file.read_text().splitlines()
    first = GOLDS[0].row - 1
    row = json.loads(rows[first])
    rows[first] = json.dumps({**row, "title": row["title"] + " (edited)"})
    changed = tmp_path / "recipes.jsonl"
    changed.write_text("\n".join(rows) + "\n")
    with pytest.raises(FoonFormatError, match="hash differs"):
        web_samples(changed)


def test_the_shipped_model_is_scored_on_both_sets(tmp_path: Path) -> None:
    """The seen reference (training recipes told in the authored texts) is what the shipped
    model knows, so it scores near-perfectly; the unseen sets are what the Pseudo column
    measures. Without the web file the web set is skipped with its reason."""
    from hybridplan.checked import score_checked
    from learned.checkpoint import DEFAULT_CHECKPOINT, load_checkpoint
    from learned.decode import Proposer

    proposer = Proposer(load_checkpoint(DEFAULT_CHECKPOINT))
    alone = score_checked(proposer, tmp_path / "absent.jsonl")
    assert alone["recipes"] == 6 and "web" in alone["skipped"] and "web" not in alone["sets"]
    assert alone["sets"]["authored_seen"]["success"] >= 0.9
    assert 0.0 < alone["success"] < alone["sets"]["authored_seen"]["success"]
    assert alone["sets"]["authored_unseen"]["trained_on"] == 0  # no unseen title was trained on
    if WEB_FILE.is_file():
        both = score_checked(proposer)
        assert both["recipes"] == 6 + len(GOLDS) and not both["skipped"]
        assert both["sets"]["web"]["recipes"] == len(GOLDS) and both["sets"]["web"]["trained_on"] == 0


def test_trained_on_counts_the_titles_a_model_knows() -> None:
    """A model retrained in the paper's setting knows the checked titles: each one its
    record holds is counted, and a model without a record knows none."""
    from hybridplan.checked import trained_on
    from learned.checkpoint import DEFAULT_CHECKPOINT, load_checkpoint
    from learned.decode import Proposer
    from learned.known_recipes import KnownRecipes

    proposer = Proposer(load_checkpoint(DEFAULT_CHECKPOINT))
    samples = authored_samples()
    assert trained_on(proposer, samples) == 0
    proposer.known = KnownRecipes(proposer.known.trained | {samples[0].recipe}, proposer.known.authored)
    assert trained_on(proposer, samples) == sum(s.recipe == samples[0].recipe for s in samples) > 0
    proposer.known = None
    assert trained_on(proposer, samples) == 0


def test_the_pseudo_column_scores_both_shipped_models(tmp_path: Path) -> None:
    """Before (the shipped default, trained on the project's recipes) and after (retrained on
    pseudo-data) are both shipped, so the column needs no training; each set is scored by
    both, pooled as score_checked pools them."""
    from hybridplan.checked import pseudo_column, score_checked
    from learned.checkpoint import DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT, load_checkpoint
    from learned.decode import Proposer

    before, after = (Proposer(load_checkpoint(p)) for p in (DEFAULT_CHECKPOINT, PSEUDO_CHECKPOINT))
    column = pseudo_column(before, after, tmp_path / "absent.jsonl")
    assert column["recipes"] == 6 and set(column["sets"]) == {"authored_unseen", "authored_seen"}
    assert column["before"] == score_checked(before, tmp_path / "absent.jsonl")["success"]
    assert column["before"] != column["after"]  # two different models
    assert "web" in column["skipped"]


def test_evaluate_refuses_a_missing_pseudo_model_before_any_work(capsys, tmp_path: Path) -> None:
    from hybridplan.cli import main

    assert main(["evaluate", "--after", str(tmp_path / "none.pt")]) == 2
    err = capsys.readouterr().err
    assert "--after" in err and "none.pt" in err and len(err.strip().splitlines()) == 1

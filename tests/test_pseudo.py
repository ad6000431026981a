"""Pseudo-data: the title rule, the conversion into a folder with its manifest, and the
samples made from that folder (object replacement from the catalogue, nothing held out)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from domains.cooking.substitutions import HELD_OUT
from domains.errors import InvalidInputError
from hybridplan.pseudo import (
    CHECKED,
    MANIFEST,
    NEAR_EVALUATION,
    SIMILAR,
    PseudoOptions,
    generate,
    main,
    read_web_rows,
    select_rows,
    threshold_counts,
    title_hash,
)
from hybridplan.pseudo_samples import (
    add_pseudo,
    catalogue_roles,
    pseudo_samples,
    read_pseudo,
    without_held_out,
)
from learned.dataset import DatasetOptions, build_dataset, dataset_card
from learned.knowledge import cooking_knowledge

OMELETTE = ["3 eggs", "2 tablespoons chopped chives"]
OMELETTE_STEPS = ["Whisk the eggs with the chives in a bowl.", "Pour into a hot pan and cook until set."]
ROWS = [
    ("Chicken Noodle Soup", OMELETTE, OMELETTE_STEPS),            # a training title
    ("Midnight Sparrow Special", OMELETTE, OMELETTE_STEPS),       # unlike any: converted
    ("Mango Lassi", ["1 mango", "1 cup yogurt"], ["Blend the mango with the yogurt."]),  # an unseen recipe
    ("Quantum Harbour Plate", OMELETTE, OMELETTE_STEPS),          # excluded as hand-checked
    ("Thunder Valley Supper", ["2 slices bread"], ["Cook the bread in the slow cooker."]),  # no slow cooker
]


@pytest.fixture(scope="module")
def web_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("web") / "recipes.jsonl"
    path.write_text("".join(json.dumps({"title": t, "ingredients": i, "instructions_list": s}) + "\n"
                            for t, i, s in ROWS))
    return path


def options(web_file: Path, **changes) -> PseudoOptions:
    return replace(PseudoOptions(foon_dir=None, web_file=web_file, excluded_rows=frozenset({4})), **changes)


@pytest.fixture(scope="module")
def generated(web_file: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("pseudo")
    return out, generate(options(web_file), out, progress=False)


def test_threshold_counts_keep_what_lies_below() -> None:
    assert threshold_counts([0.3, 0.55, 0.6, 0.9], (0.5, 0.6, 1.0)) == {"0.50": 1, "0.60": 2, "1.00": 4}


def test_the_selection_rule(web_file: Path) -> None:
    choices = select_rows(read_web_rows(web_file), options(web_file))
    assert [c.status for c in choices] == [SIMILAR, None, NEAR_EVALUATION, CHECKED, None]
    assert choices[0].similarity > 0.9 and choices[1].similarity < 0.6
    stricter = select_rows(read_web_rows(web_file), options(web_file, threshold=0.05))
    assert [c.status for c in stricter][1] == SIMILAR


def test_the_paper_setting_converts_the_checked_texts_and_nothing_else_new(web_file: Path) -> None:
    rows = read_web_rows(web_file)
    strict = [c.status for c in select_rows(rows, options(web_file))]
    paper = [c.status for c in select_rows(rows, options(web_file, checked_texts=True))]
    assert paper == [SIMILAR, None, NEAR_EVALUATION, None, None]
    assert paper[:3] + paper[4:] == strict[:3] + strict[4:]
    far = [c.status for c in select_rows(rows, options(web_file, checked_texts=True, threshold=0.05))]
    assert far[3] == SIMILAR  # a checked row still passes the training-title rule


def test_the_manifest_says_the_checked_texts_were_converted(web_file: Path, tmp_path: Path) -> None:
    manifest = generate(options(web_file, checked_texts=True), tmp_path, progress=False)
    assert manifest["options"]["checked_texts"] is True
    checked = next(r for r in manifest["rows"] if r["row"] == 4)
    assert checked["status"] == "accepted" and (tmp_path / checked["file"]).is_file()


def test_generate_writes_accepted_recipes_and_a_manifest_without_text(generated) -> None:
    out, manifest = generated
    by_row = {r["row"]: r for r in manifest["rows"]}
    assert by_row[2]["status"] == "accepted" and (out / by_row[2]["file"]).is_file()
    assert by_row[5]["status"] == "refused" and "slow cooker" in by_row[5]["reason"]
    assert [by_row[n]["status"] for n in (1, 3, 4)] == [SIMILAR, NEAR_EVALUATION, CHECKED]
    assert sorted(p.name for p in out.glob("*.txt")) == [by_row[2]["file"]]
    text = (out / MANIFEST).read_text()
    assert json.loads(text) == manifest
    assert manifest["seed"] == 0 and manifest["threshold"] == 0.6 and manifest["selection_rule"]
    assert by_row[2]["title_sha256"] == title_hash("Midnight Sparrow Special")
    for title, ingredients, steps in ROWS:
        for words in (title, *ingredients, *steps):
            assert words not in text


def test_a_rerun_leaves_only_what_it_accepted(web_file: Path, tmp_path: Path) -> None:
    first = generate(options(web_file), tmp_path, progress=False)
    assert len(list(tmp_path.glob("*.txt"))) == 1
    (tmp_path / "notes.txt").write_text("a user's own file stays\n")
    again = generate(options(web_file, threshold=0.05), tmp_path, progress=False)
    assert first["statuses"]["accepted"] == 1 and "accepted" not in again["statuses"]
    assert [p.name for p in tmp_path.glob("*.txt")] == ["notes.txt"]


def test_the_limit_draws_a_seeded_subset(web_file: Path) -> None:
    rows = read_web_rows(web_file)
    drawn = [c.status for c in select_rows(rows, options(web_file, limit=1))]
    assert drawn.count(None) == 1
    assert drawn == [c.status for c in select_rows(rows, options(web_file, limit=1))]


def test_bad_options_are_one_line(web_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(InvalidInputError, match="threshold"):
        options(web_file, threshold=1.5).check()
    with pytest.raises(InvalidInputError, match="no such file"):
        read_web_rows(tmp_path / "absent.jsonl")
    assert main(["--web-file", str(tmp_path / "absent.jsonl"), "--out", str(tmp_path / "o")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_samples_from_the_folder_hold_nothing_held_out(generated) -> None:
    out, _ = generated
    recipes = read_pseudo(out)
    assert [r.name for r in recipes] == ["Midnight Sparrow Special"] and recipes[0].split == "train"
    roles = catalogue_roles(recipes[0])
    assert roles and all(len(alts) <= 4 and not set(alts) & HELD_OUT for alts in roles.values())
    samples = pseudo_samples(out, per_recipe=30)
    assert len(samples) == 30 and all(s.split == "train" for s in samples)
    assert samples == pseudo_samples(out, per_recipe=30)  # drawn by the seed
    assert "table" in samples[0].defined and not set(samples[0].defined) & set(recipes[0].ingredients)
    assert any(s.substitutions for s in samples)
    assert not any(HELD_OUT & set(s.ingredients) for s in samples)


def test_a_held_out_ingredient_is_renamed(generated) -> None:
    out, _ = generated
    from domains.cooking.substitutions import rename_ingredients

    recipe = read_pseudo(out)[0]
    held = rename_ingredients(recipe, {"chives": "dill"})  # dill is held out
    assert "dill" in held.ingredients
    fixed = without_held_out(held)
    assert fixed is not None and not set(fixed.ingredients) & HELD_OUT


def test_the_training_hook_adds_pseudo_samples(generated) -> None:
    out, _ = generated
    recipes, roles, held_out = cooking_knowledge()
    dataset = build_dataset(recipes, roles, held_out, DatasetOptions(samples_per_recipe=5))
    more = add_pseudo(dataset, out, per_recipe=7)
    added = [s for s in more.splits["train"] if s.recipe == "Midnight Sparrow Special"]
    assert len(added) == 7 and len(more.splits["train"]) == len(dataset.splits["train"]) + 7
    assert more.splits["test"] == dataset.splits["test"] and more.splits["unseen"] == dataset.splits["unseen"]
    # the products are the recipe's own names, offered per request, not fixed candidates
    assert more.vocab.fixed == dataset.vocab.fixed
    for sample in added:
        named = {n for sg in sample.subgoals for n in (sg.object, sg.target)} - set(sample.ingredients)
        assert named <= set(sample.defined)
    card = dataset_card(more, "hybridplan train --pseudo-dir X", frozenset({"Midnight Sparrow Special"}), 7)
    assert "7 draws per recipe (1 recipes)" in card and "FOON-111" not in card
    assert add_pseudo(dataset, None) is dataset
    with pytest.raises(InvalidInputError, match="no such folder"):
        add_pseudo(dataset, out / "absent")

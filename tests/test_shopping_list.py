"""A shopping list as people write it plans as the same names given one by one."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

from domains.errors import InvalidInputError
from hybridplan.cli import main
from hybridplan.request import normal_request, split_names
from hybridplan.shopping_list import MAX_LIST_BYTES, list_item, read_shopping_list

PBJ = ["bread", "peanut butter", "jelly", "banana", "honey"]
LIST = """# lunch for two
Bakery:
- [ ] 4 slices of bread

## Spreads
* 3 tbsp peanut butter, divided
[x] jelly (strawberry)
2x bananas
☐ honey to taste
"""


@pytest.mark.parametrize("line, item", [
    ("", None), ("   ", None), ("# for Sunday", None), ("## Produce", None), ("Dairy:", None),
    ("DAIRY", None), ("Produce", None), ("- Canned goods", None), ("fish", "fish"), ("- fruit", "fruit"),
    ("- [ ]", None), ("milk", "milk"), ("- milk", "milk"), ("* milk", "milk"), ("• milk", "milk"),
    ("1. milk", "milk"), ("- [x] milk", "milk"), ("[ ] milk", "milk"), ("☐ 2 eggs", "2 eggs"),
    ("2x eggs", "2 eggs"), ("eggs x 2", "2 eggs"), ("eggs ×2", "2 eggs"),
    ("1.5 cups flour", "1.5 cups flour"), ("salt, pepper", "salt, pepper"), ("- xanthan gum", "xanthan gum"),
    ("GROCERIES (week 51)", None), ("Shopping list", None), ("garlic - 1 head", "garlic, 1 head"),
    ("AP flour 2 kg", "2 kg AP flour"), ("eggs: 12", "12 eggs"), ("tomatoes 4", "4 tomatoes"),
    ("milk 2%", "milk 2%"), ("vitamin b12", "vitamin b12"), ("2 cups flour", "2 cups flour"),
    ("pepper jack 8 slices", "8 slices pepper jack"), ("bread - 1 loaf", "bread, 1 loaf"),
    ("=============", None), ("TOTAL: $23.50", None), ("Notes: get the good butter", None),
    ("Butter — unsalted, 1 lb", "Butter, unsalted, 1 lb"), ("Flour 5lb bag", "5lb bag Flour"),
    ("Salt - kosher", "Salt, kosher"), ("Salt - Morton", "Salt - Morton"),
    ("Walnuts - chopped - 1 cup", "Walnuts, chopped, 1 cup"),
])
def test_a_line_gives_its_item_and_layout_gives_none(line, item):
    assert list_item(line) == item


def plan_json(capsys, *argv: str) -> tuple[int, dict, str]:
    code = main(["plan", "peanut butter and jelly sandwich", *argv, "--format", "json"])
    out, err = capsys.readouterr()
    return code, json.loads(out), err


def test_a_list_file_plans_as_its_names_given_one_by_one(capsys, tmp_path):
    listed = tmp_path / "list.txt"
    listed.write_text(LIST)
    code, from_list, err = plan_json(capsys, "--ingredients-file", str(listed))
    assert code == 0 and err == ""
    assert from_list["ingredients"] == PBJ
    assert "stand_ins" not in from_list["resolved"]
    _, by_name, _ = plan_json(capsys, *[arg for name in PBJ for arg in ("-i", name)])
    assert from_list["steps"] == by_name["steps"] and from_list["status"] == by_name["status"]


def test_a_list_on_standard_input_adds_to_the_names_given(capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"jelly\n- banana\nhoney\n")))
    code, report, _ = plan_json(capsys, "-i", "bread, peanut butter", "--ingredients-file", "-")
    assert code == 0 and report["ingredients"] == PBJ


def test_standard_input_is_bounded_too(monkeypatch):
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"milk\n" * (MAX_LIST_BYTES // 5 + 1))))
    with pytest.raises(InvalidInputError, match=f"standard input: more than the {MAX_LIST_BYTES} bytes"):
        read_shopping_list(Path("-"))


@pytest.mark.parametrize("content, says", [
    (None, "no such file"),
    ("folder", "not a file"),
    (b"# only a comment\n\nDairy:\n", "no ingredient in it"),
    (b"milk\n\xff\xfe eggs\n", "not UTF-8 text (byte 5)"),
    (b"milk\n" * (MAX_LIST_BYTES // 5 + 1), f"more than the {MAX_LIST_BYTES} a shopping list may have"),
])
def test_a_list_that_cannot_be_read_is_named(tmp_path, content, says):
    path = tmp_path / "list.txt"
    if content == "folder":
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    with pytest.raises(InvalidInputError) as caught:
        read_shopping_list(path)
    assert str(caught.value).startswith(str(path)) and says in str(caught.value)


def test_a_bad_list_exits_2_with_one_line_before_any_model_loads(capsys, tmp_path):
    absent = tmp_path / "absent.txt"
    code = main(["plan", "club sandwich", "--ingredients-file", str(absent)])
    _, err = capsys.readouterr()
    assert code == 2 and err.splitlines() == [f"hybridplan plan: error: {absent}: no such file"]


MESSY_LIST = """GROCERIES (week 51)
===================
Produce
  * 3 lg. onions
  * garlic - 1 head
  * Tomatoes x4
  * limes (2)
Dairy
  [ ] Shredded cheddar cheese, 8oz bag
  milk 2%
eggs, dozen
Pantry
  salt & pepper
  1 cup rice (white, or brown)
  Butter — unsalted, 1 lb
Notes: the good butter
"""


def test_a_list_written_as_people_write_it_gives_its_catalogue_names(tmp_path):
    listed = tmp_path / "list.txt"
    listed.write_text(MESSY_LIST)
    names, notices = split_names(read_shopping_list(listed))
    assert normal_request("x", names).ingredients == (
        "onion", "garlic", "tomato", "lime", "cheddar cheese", "milk", "egg", "salt", "pepper", "rice",
        "butter")
    assert notices == ["'salt & pepper' read as 2 ingredients: 'salt', 'pepper'"]


def test_a_lists_repeats_are_read_once_and_said(capsys, tmp_path):
    listed = tmp_path / "list.txt"
    listed.write_text("bread\n2 slices of bread\npeanut butter\njelly\nbanana\nhoney\n")
    code, report, err = plan_json(capsys, "--ingredients-file", str(listed))
    assert code == 0 and report["ingredients"] == PBJ
    assert err.splitlines() == ["notice: '2 slices of bread' is 'bread' again (as 'bread'): read once"]
    # names given one by one are not guessed at: a repeat among them is refused
    assert main(["plan", "peanut butter and jelly sandwich", "-i", "bread", "-i", "breads"]) == 2

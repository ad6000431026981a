"""`hybridplan foon check`: a tiny FOON folder with a good, a malformed and an unsupported
subgraph, checked through the CLI's main()."""

from __future__ import annotations

import json

import pytest

from foon_samples import TWO_SHAKERS as SPRINKLES
from hybridplan.cli import main

GOLD_LINES = [  # salt as derived; pepper with another motion
    {"ingredient": "salt", "state": [{"physical_state": "", "location": "shaker"},
                                     {"physical_state": "", "location": "pot"}],
     "motion": ["sprinkle", "sprinkle"], "end_product": None},
    {"ingredient": "pepper", "state": [{"physical_state": "", "location": "shaker"}],
     "motion": ["pour"], "end_product": None},
]


@pytest.fixture
def foon_folder(tmp_path):
    subgraphs = tmp_path / "subgraphs"
    subgraphs.mkdir()
    (subgraphs / "a-sprinkles.txt").write_text(SPRINKLES)
    (subgraphs / "b-broken.txt").write_text("O\tsalt\t1\nS\tin\t[shaker]\nX\tnonsense\n")
    (subgraphs / "c-levitated.txt").write_text(SPRINKLES.replace("M\tsprinkle", "M\tlevitate", 1))
    lines = tmp_path / "progress_lines"
    lines.mkdir()
    (lines / "a-sprinkles.json").write_text(json.dumps(GOLD_LINES))
    return tmp_path


def run_json(capsys, *argv: str) -> dict:
    assert main(["foon", "check", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_check_counts_each_stage(foon_folder, capsys):
    summary = run_json(capsys, str(foon_folder), "--no-plan")
    assert set(summary) == {"recipes", "parsed", "compiled", "gold_valid", "planned",
                            "progress_line_agreement", "warnings", "unsupported", "waits",
                            "nearest", "parts", "failures"}
    assert summary["unsupported"] == {"levitate": 1}
    assert sum(part["recipes"] for part in summary["parts"].values()) == 3
    assert (summary["recipes"], summary["parsed"], summary["compiled"], summary["gold_valid"]) == (3, 2, 1, 1)
    assert summary["planned"] is None
    assert summary["progress_line_agreement"] == 0.5
    stages = {f["recipe"]: f["stage"] for f in summary["failures"]}
    assert stages == {"b-broken": "parse", "c-levitated": "compile"}
    reasons = {f["recipe"]: f["reason"] for f in summary["failures"]}
    assert "b-broken.txt:3" in reasons["b-broken"]
    assert "levitate" in reasons["c-levitated"]


def test_check_prints_a_table(foon_folder, capsys):
    assert main(["foon", "check", str(foon_folder), "--no-plan"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split() == ["recipe", "parsed", "compiled", "gold", "planned"]
    assert out[1].split() == ["a-sprinkles", "yes", "yes", "yes", "-"]
    assert out[2].split() == ["b-broken", "no", "no", "no", "-"]
    assert any(line.startswith("total: 3 recipes, 2 parsed, 1 compiled, 1 gold valid") for line in out)


def test_check_plans_with_fast_downward(foon_folder, capsys):
    pytest.importorskip("verify.planner")
    summary = run_json(capsys, str(foon_folder), "--time-limit", "20")
    assert summary["planned"] == 1
    assert {f["stage"] for f in summary["failures"]} == {"parse", "compile"}


@pytest.mark.parametrize("make", [lambda p: p / "absent", lambda p: p])
def test_bad_folder_is_one_line_and_exit_2(tmp_path, capsys, make):
    folder = make(tmp_path)
    assert main(["foon", "check", str(folder), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and str(folder) in captured.err
    assert captured.err.startswith("hybridplan foon: error:")


def test_repaired_slips_are_warnings_and_strict_failures(tmp_path, capsys):
    (tmp_path / "subgraphs").mkdir()
    missing_end = SPRINKLES.replace("//\n", "", 1)
    (tmp_path / "subgraphs" / "torn.txt").write_text(missing_end)
    summary = run_json(capsys, str(tmp_path), "--no-plan")
    assert summary["parsed"] == 1 and len(summary["warnings"]) == 1
    assert "torn.txt:" in summary["warnings"][0] and "second M line" in summary["warnings"][0]
    assert main(["foon", "check", str(tmp_path), "--no-plan", "--strict", "--json"]) == 1
    [failure] = json.loads(capsys.readouterr().out)["failures"]
    assert failure["stage"] == "parse" and "torn.txt:" in failure["reason"]


def test_exit_1_only_when_nothing_could_be_read(tmp_path, capsys):
    (tmp_path / "subgraphs").mkdir()
    (tmp_path / "subgraphs" / "junk.txt").write_text("X\tnonsense\n")
    assert main(["foon", "check", str(tmp_path), "--no-plan", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["parsed"] == 0

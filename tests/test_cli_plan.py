"""`hybridplan plan` and `hybridplan report` with the shipped model, as a user runs them."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from hybridplan.cli import main

BROWNIE = ["butter", "water", "brownie mix", "egg yolk", "sugar", "lemon"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_the_papers_brownie_with_lemon_is_planned_and_uses_the_lemon(capsys):
    args = [arg for name in BROWNIE for arg in ("-i", name)]
    code, out, _ = run(capsys, "plan", "chocolate brownie", *args, "--format", "json")
    report = json.loads(out)
    assert code == 0
    assert report["status"] in ("verified", "repaired")
    assert any(step["object"] == "lemon" for step in report["steps"])
    assert all(step["symbolic"]["valid"] for step in report["steps"])


@pytest.mark.parametrize("argv, message", [
    (["plan", "club sandwich"], "empty"),
    (["plan", "club sandwich", "-i", "bread", "-i", "bread"], "twice"),
    (["plan", "", "-i", "bread"], "recipe name"),
    (["plan", "quarterly tax filing", "-i", "bread"], "resembles"),
    (["report", "/no/such/suite.json"], "no such file"),
])
def test_user_errors_exit_2_with_one_line(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]


def test_report_writes_every_format_and_judges_the_rate(capsys, tmp_path):
    suite = tmp_path / "suite.json"
    suite.write_text(json.dumps([
        {"name": "pbj", "recipe": "peanut butter and jelly sandwich",
         "ingredients": ["bread", "peanut butter", "jelly", "banana", "honey"]},
        {"name": "no knife", "recipe": "peanut butter and jelly sandwich",
         "ingredients": ["bread", "peanut butter", "jelly", "banana", "honey"],
         "makeable": False, "kitchen_without": ["knife"]},
    ]))
    md, junit, out_json = tmp_path / "r.md", tmp_path / "r.xml", tmp_path / "r.json"
    code, out, _ = run(capsys, "report", str(suite), "--md", str(md), "--junit", str(junit),
                       "--json", str(out_json), "--quiet")
    assert code == 0, out
    summary = json.loads(out_json.read_text())
    assert summary["verified_or_repaired_rate"] == 1.0 and summary["unmakeable_rejected"] == 1
    assert ET.parse(junit).getroot().get("tests") == "2"
    assert "| pbj |" in md.read_text()


def test_report_fails_below_the_threshold(capsys, tmp_path):
    suite = tmp_path / "suite.json"
    suite.write_text(json.dumps([{"name": "made anyway", "recipe": "peanut butter and jelly sandwich",
                                  "ingredients": ["bread", "peanut butter", "jelly", "banana", "honey"],
                                  "makeable": False}]))
    code, _, _ = run(capsys, "report", str(suite), "--quiet")
    assert code == 1  # a case that cannot be made was reported as made

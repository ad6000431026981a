"""Every bad input a user can give ends as exit 2 with one line naming it, or as a plan
report that says "failed" and why: never a traceback (issue 15, "What was seen")."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys

import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe
from domains.errors import InvalidInputError
from domains.pddl.compile import compile_recipe
from hybridplan.cli import main
from hybridplan.motion import check_motion, silenced_stderr
from hybridplan.request import MAX_BEAMS, MAX_ECHO, normal_name, normal_request, shown, split_names
from hybridplan.suite import REPORT_MODE, write_atomic

PBJ = ["bread", "peanut butter", "jelly", "banana", "honey"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(capsys, *argv: str) -> str:
    """The single stderr line of a command that must exit 2 and print nothing else."""
    code, out, err = run(capsys, *argv)
    assert code == 2, err
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


def failed_report(capsys, *argv: str) -> dict:
    code, out, _ = run(capsys, "plan", *argv, "--format", "json")
    report = json.loads(out)
    assert code == 1 and report["status"] == "failed"
    return report


def ingredients_args(names) -> list[str]:
    return [arg for name in names for arg in ("-i", name)]


# ------------------------------------------------------------------ requests that keep nothing

@pytest.mark.parametrize("recipe", ["club sandwich", "caprese salad"])
def test_a_lone_unknown_ingredient_is_a_failed_report_naming_it(capsys, recipe):
    # Was KeyError 'off' (club sandwich) and IndexError in domains/foon/graph.py (caprese):
    # leaving out every ingredient left the recipe without units or goals.
    report = failed_report(capsys, recipe, "-i", "zzqx")
    assert "none of the ingredients given" in report["reason"] and "'zzqx'" in report["reason"]
    assert report["steps"] == []


def test_five_hundred_unknown_ingredients_is_a_failed_report_of_one_short_line(capsys):
    names = [f"unknown thing {n}" for n in range(500)]
    report = failed_report(capsys, "caprese salad", *ingredients_args(names))
    assert "\n" not in report["reason"] and len(report["reason"]) < 400
    assert "'unknown thing 0'" in report["reason"] and "497 more" in report["reason"]


def test_more_than_five_hundred_ingredients_is_refused(capsys):
    names = [f"unknown thing {n}" for n in range(501)]
    assert "at most 500" in one_line_error(capsys, "plan", "caprese salad", *ingredients_args(names))


# ------------------------------------------------------------------ output paths

def test_simulate_out_on_an_existing_file(capsys, tmp_path):
    existing = tmp_path / "report.txt"
    existing.write_text("keep me")
    line = one_line_error(capsys, "simulate", "club sandwich", "-i", "bread", "--out", str(existing))
    assert str(existing) in line and "not a folder" in line
    assert existing.read_text() == "keep me"


def test_simulate_out_where_no_folder_can_be_made(capsys, tmp_path):
    # Root ignores permission bits, so the unwritable place is one below a plain file.
    (tmp_path / "file").write_text("")
    out = tmp_path / "file" / "pictures"
    line = one_line_error(capsys, "simulate", "club sandwich", "-i", "bread", "--out", str(out))
    assert str(out) in line and "cannot write there" in line


@pytest.mark.parametrize("flag", ["--md", "--junit", "--json"])
def test_report_into_an_unwritable_folder_fails_before_running(capsys, tmp_path, flag):
    (tmp_path / "file").write_text("")
    target = tmp_path / "file" / "report.out"
    line = one_line_error(capsys, "report", "--quiet", flag, str(target))
    assert line.startswith(f"hybridplan report: error: {flag} {target}: cannot write there")


def test_report_onto_a_folder_is_refused(capsys, tmp_path):
    line = one_line_error(capsys, "report", "--quiet", "--md", str(tmp_path))
    assert "is a folder, not a file" in line


def test_reports_are_written_whole_with_ordinary_permissions(tmp_path):
    path = tmp_path / "reports" / "r.md"
    write_atomic(path, "first")
    write_atomic(path, "second")
    assert path.read_text() == "second"
    assert stat.S_IMODE(path.stat().st_mode) == REPORT_MODE == 0o644
    assert [p.name for p in path.parent.iterdir()] == ["r.md"]  # no temporary file left


def test_a_failed_report_write_leaves_no_temporary_file_and_names_the_path(tmp_path):
    folder = tmp_path / "taken"
    folder.mkdir()
    with pytest.raises(InvalidInputError, match="cannot write .*taken"):
        write_atomic(folder, "text")  # a folder stands where the file would go
    assert list(tmp_path.iterdir()) == [folder] and list(folder.iterdir()) == []


# ------------------------------------------------------------------ limits

@pytest.mark.parametrize("argv, message", [
    (["--beams", str(MAX_BEAMS + 1)], f"--beams {MAX_BEAMS + 1}: give 1 to {MAX_BEAMS}"),
    (["--beams", "1000"], "--beams 1000"),
    (["--beams", "0"], "--beams 0"),
    (["--time-limit", "0"], "--time-limit 0.0: give a positive number of seconds"),
    (["--time-limit", "-5"], "--time-limit -5.0"),
    (["--time-limit", "nan"], "--time-limit nan"),
    (["--planner-seconds", "-1"], "--planner-seconds -1.0: give zero or more seconds"),
])
def test_limits_out_of_range_are_refused(capsys, argv, message):
    assert message in one_line_error(capsys, "plan", "club sandwich", "-i", "bread", *argv)


def test_an_option_of_the_wrong_type_is_one_line_too(capsys):
    with pytest.raises(SystemExit) as exited:  # argparse's own error, made one line
        main(["plan", "club sandwich", "-i", "bread", "--beams", "many"])
    err = capsys.readouterr().err
    assert exited.value.code == 2 and err.count("\n") == 1
    assert "argument --beams: invalid int value: 'many'" in err


def test_simulate_refuses_a_zero_time_limit_too(capsys, tmp_path):
    line = one_line_error(capsys, "simulate", "club sandwich", "-i", "bread", "--time-limit", "0",
                          "--out", str(tmp_path))
    assert "--time-limit" in line


def test_the_time_limit_bounds_the_whole_call(capsys):
    # Spent before validation: the call stops there, with a reason, instead of repairing.
    report = failed_report(capsys, "club sandwich", *ingredients_args(["bread", "ham"]),
                           "--time-limit", "0.000001")
    assert report["reason"].startswith("the time limit of 1e-06 s was spent")
    assert "repair" not in report["timings"]


def test_the_api_checks_its_limits_by_their_own_names():
    from hybridplan.pipeline import plan_and_verify

    with pytest.raises(InvalidInputError, match="time_limit 0"):
        plan_and_verify("club sandwich", ["bread"], time_limit=0)
    with pytest.raises(InvalidInputError, match="beams 17"):
        plan_and_verify("club sandwich", ["bread"], beams=17)


# ------------------------------------------------------------------ names

@pytest.mark.parametrize("bad, shown_as", [("a\nb", r"'a\nb'"), ("bread\t", r"'bread\t'"),
                                           ("ham\0", r"'ham\x00'")])
def test_control_characters_in_a_name_are_refused(capsys, bad, shown_as):
    line = one_line_error(capsys, "plan", "club sandwich", "-i", "bread", "-i", bad)
    assert f"ingredient {shown_as} contains a control character" in line
    line = one_line_error(capsys, "plan", f"club{bad}sandwich", "-i", "bread")
    assert line.startswith("hybridplan plan: error: recipe name")


def test_errors_echo_at_most_80_characters_of_a_long_name(capsys):
    line = one_line_error(capsys, "plan", "club sandwich", "-i", "x" * 5000)
    assert "x" * (MAX_ECHO - 1) in line and "x" * MAX_ECHO not in line and "…" in line
    assert len(shown("y" * 5000)) <= MAX_ECHO + 3  # the quotes and the ellipsis


def test_a_long_unknown_recipe_name_is_cut_in_the_error(capsys):
    name = "quarterly tax filing " * 4  # 84 characters: under the length limit, over the echo
    line = one_line_error(capsys, "plan", name, "-i", "bread")
    assert "resembles" in line and "…" in line and name.strip() not in line


@pytest.mark.parametrize("given, normal", [
    ("Bread", "bread"), ("  Cherry   Tomatoes ", "cherry tomato"), ("tomatoes", "tomato"),
    ("eggs", "egg"), ("strawberries", "strawberry"), ("olive", "olives"), ("Peas", "peas"),
    ("Hellmann's Mayonnaise", "hellmann's mayonnaise"), ("zzqxs", "zzqxs"),
])
def test_names_are_normalised_to_the_catalogue(given, normal):
    assert normal_name(given) == normal


def test_two_spellings_of_one_ingredient_are_named_as_a_duplicate(capsys):
    line = one_line_error(capsys, "plan", "club sandwich", "-i", "Bread", "-i", "bread ")
    assert "ingredient 'bread' is given twice (as 'Bread' and 'bread ')" in line
    assert "tomato" in one_line_error(capsys, "plan", "blt sandwich", "-i", "tomato", "-i", "Tomatoes")


def test_normalised_names_plan_as_the_catalogue_names(capsys):
    loose = ["Bread", " peanut  butter", "JELLY", "bananas", "honey"]
    code, out, _ = run(capsys, "plan", "Peanut Butter and Jelly  Sandwich", *ingredients_args(loose),
                       "--format", "json")
    report = json.loads(out)
    assert code == 0 and report["ingredients"] == PBJ
    assert report["recipe"] == "peanut butter and jelly sandwich"
    assert report["resolved"]["normalised"] == {"Bread": "bread", " peanut  butter": "peanut butter",
                                                "JELLY": "jelly", "bananas": "banana"}
    assert "stand_ins" not in report["resolved"]


def test_a_comma_separated_ingredient_is_split_with_a_notice(capsys):
    code, out, err = run(capsys, "plan", "peanut butter and jelly sandwich",
                         "-i", "bread, peanut butter,jelly", "-i", "banana", "-i", "honey",
                         "--format", "json")
    assert code == 0 and json.loads(out)["ingredients"] == PBJ
    assert err.splitlines() == ["notice: 'bread, peanut butter,jelly' read as 3 ingredients: "
                                "'bread', 'peanut butter', 'jelly'"]


def test_split_names_drops_empty_parts():
    assert split_names(["a,, b,", "c"]) == (["a", "b", "c"], ["'a,, b,' read as 2 ingredients: 'a', 'b'"])


def test_a_shopping_list_line_is_planned_as_its_ingredient(capsys):
    lines = ["2 slices of bread", "3 tbsp peanut butter, divided", "jelly (strawberry)", "1 banana",
             "honey to taste"]
    code, out, err = run(capsys, "plan", "peanut butter and jelly sandwich", *ingredients_args(lines),
                         "--format", "json")
    report = json.loads(out)
    assert code == 0 and report["ingredients"] == PBJ and err == ""
    assert report["resolved"]["normalised"] == dict(zip(lines, PBJ, strict=True))
    assert "stand_ins" not in report["resolved"]


def test_a_note_after_a_comma_stays_with_its_ingredient():
    assert split_names(["flour, sifted", "butter, softened and cubed, salt", "salt, pepper"]) == (
        ["flour, sifted", "butter, softened and cubed", "salt", "salt", "pepper"],
        ["'butter, softened and cubed, salt' read as 2 ingredients: 'butter, softened and cubed', 'salt'",
         "'salt, pepper' read as 2 ingredients: 'salt', 'pepper'"])


def test_a_list_of_two_joined_by_and_is_split_only_into_known_names():
    names, notices = split_names(["salt & pepper", "bread and butter", "half and half", "salt + pepper",
                                  "oil and vinegar", "butter/margarine"])
    assert names == ["salt", "pepper", "bread", "butter", "half and half", "salt", "pepper",
                     "oil and vinegar", "butter", "margarine"]
    assert len(notices) == 4


def test_an_aside_or_an_amount_after_a_comma_stays_with_its_ingredient():
    names = ["corn (canned, or fresh)", "eggs, dozen", "cheddar, 8oz bag", "potatoes, (russet, or gold)",
             "ground beef, 300 g", "milk, whole or 2%"]
    assert split_names(names) == (names, [])
    # a parenthesis never closed says nothing of where the aside ends
    assert split_names(["leek (green parts, onion"])[0] == ["leek (green parts", "onion"]


def test_a_plain_name_with_its_descriptions_is_the_catalogue_name_they_describe():
    request = normal_request("x", ["Shredded cheddar cheese", "2% milk", "3 lg. onions", "ground beef",
                                   "1 (14.5 oz) can diced tomatoes, undrained", "yellow onions"])
    # "ground beef" is the catalogue's own; "yellow onion" is none, and the resolver types it
    assert request.ingredients == ("cheddar cheese", "milk", "onion", "ground beef", "tomato",
                                   "yellow onions")


def test_a_name_that_is_only_a_name_is_not_read_as_a_line():
    # "half and half" starts like an amount and "hot sauce" like a description: both are names.
    request = normal_request("x", ["half and half", "hot sauce", "egg yolk", "2 eggs", "salt, pepper",
                                   "1 onion, chopped (about 1 cup)"])
    # "salt, pepper" names two things: read as salt noted "pepper", the pepper would be lost
    assert request.ingredients == ("half and half", "hot sauce", "egg yolk", "egg", "salt, pepper", "onion")
    with pytest.raises(InvalidInputError, match="'egg' is given twice"):
        normal_request("x", ["2 eggs", "egg"])


def test_the_request_is_checked_without_a_model():
    with pytest.raises(InvalidInputError, match="ingredients must be a list"):
        normal_request("club sandwich", "bread")
    with pytest.raises(InvalidInputError, match="ingredient 3 is not a string"):
        normal_request("club sandwich", ["bread", 3])


# ------------------------------------------------------------------ recipes and pybullet

def test_recipes_lists_without_loading_the_validator():
    probe = ("import io, json, sys, contextlib\nfrom hybridplan.cli import main\n"
             "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
             "    code = main(['recipes', '--json'])\n"
             "rows = json.loads(out.getvalue())['recipes']\n"
             "print(json.dumps([code, [r['gold_valid'] for r in rows] + [r['planned'] for r in rows],"
             " [m for m in ('unified_planning', 'torch', 'tqdm') if m in sys.modules]]))")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    code, checks, heavy = json.loads(result.stdout.splitlines()[-1])
    assert code == 0 and set(checks) == {None} and heavy == []


@pytest.mark.parametrize("argv, message", [
    (["--time-limit", "5"], "--time-limit 5: give it with --plan"),
    (["--plan", "--time-limit", "0"], "--time-limit 0: give a positive number of seconds"),
    (["--plan", "--time-limit", "-1"], "--time-limit -1"),
])
def test_recipes_time_limit_is_for_planning_and_positive(capsys, argv, message):
    assert message in one_line_error(capsys, "recipes", *argv)


def test_silenced_stderr_drops_what_c_code_writes_and_restores_it(capfd):
    with silenced_stderr():
        os.write(2, b"b3Warning: chatter\n")
    os.write(2, b"after\n")
    with silenced_stderr(False):
        os.write(2, b"verbose\n")
    assert capfd.readouterr().err == "after\nverbose\n"


@pytest.mark.parametrize("verbose", [False, True])
def test_the_motion_check_silences_pybullet_unless_verbose(capfd, verbose):
    compiled = compile_recipe(get_recipe("peanut butter and jelly sandwich"), DEFAULT_KITCHEN)
    steps, failure = check_motion(compiled, (), (), DEFAULT_KITCHEN, verbose=verbose)
    assert steps == () and failure is None
    # Once pybullet is imported its build-time line is not printed again, so the URDF
    # warnings of the robot loaded on every connect are what tells the two apart.
    assert ("b3Warning" in capfd.readouterr().err) is verbose

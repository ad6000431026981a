"""Motion words: every FOON-111 motion and every lexicon verb reads as skills or a wait;
compounds are their parts, verbs are lemmatised, "add" is read by its object, unknown verbs
take their nearest lexicon verb, and waits leave the recipe (hand-written snippets)."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.errors import UnsupportedMotionError
from domains.foon.format import parse_subgraph, read_subgraphs
from domains.foon.reading import read
from domains.foon.subgoals import derive_subgoals
from domains.motions import LEXICON, MOTION_SKILLS, WAITS, read_motion, skills_for, unit_skills
from domains.skills import SKILLS

FOON = Path(__file__).resolve().parents[2] / "shared" / "foon"


def test_every_lexicon_verb_and_phrase_reads_as_skills():
    for motion in [*LEXICON, *MOTION_SKILLS]:
        reading = read_motion(motion)
        assert reading is not None and reading.skills and set(reading.skills) <= set(SKILLS), motion


@pytest.mark.foon
def test_every_shared_foon_motion_reads_as_skills_or_a_wait():
    if not FOON.is_dir():
        pytest.skip(f"FOON-111 data not found at {FOON}")
    motions = {u.motion for s in read_subgraphs(FOON / "subgraphs") for u in s.units}
    unread = sorted(m for m in motions if read_motion(m) is None)
    assert not unread
    assert {m for m in motions if read_motion(m).wait} == {"sit", "ferment"}


@pytest.mark.parametrize("motion, skills", [
    ("stir and fry", ("heat", "mix")), ("flip and place", ("pick-and-place",)),
    ("roll and shape", ("pick-and-place", "spread")), ("stir and strain", ("mix", "pour")),
    ("Tossing", ("mix",)), ("chopped", ("cut",)), ("tuck ends", ("open",)), ("break", ("cut",))])
def test_compounds_and_inflected_verbs(motion, skills):
    assert skills_for(motion) == skills


def test_an_unknown_verb_takes_its_nearest_lexicon_verb_and_says_so():
    reading = read_motion("sautee")
    assert reading is not None and reading.nearest == "saute" and reading.skills == ("heat",)
    assert read_motion("teleport") is None
    with pytest.raises(UnsupportedMotionError, match="teleport.*soup, unit 2"):
        skills_for("teleport", "soup, unit 2")


def test_add_pours_out_of_a_vessel_and_places_from_a_surface():
    poured = parse_subgraph("O\tmilk\t1\nS\tin\t[cup]\nO\tbowl\t0\nM\tadd*\n"
                            "O\tbowl\t0\nS\tcontains\t{milk}\n//\n")
    placed = parse_subgraph("O\tbutter\t1\nS\ton\t[plate]\nO\tbowl\t0\nM\tadd\n"
                            "O\tbowl\t0\nS\tcontains\t{butter}\n//\n")
    assert unit_skills(poured.units[0]) == ("pour",)
    assert unit_skills(placed.units[0]) == ("pick-and-place",)


def test_a_wait_is_no_step_and_its_product_is_the_food_that_went_in():
    text = ("O\tdough\t1\nS\ton\t[board]\nO\tbowl\t0\nM\tplace\n"
            "O\tbowl\t0\nS\tcontains\t{dough}\nO\tdough\t0\nS\tin\t[bowl]\n//\n"
            "O\tdough\t0\nS\tin\t[bowl]\nM\tferment\nO\trisen dough\t0\t1\nS\tin\t[bowl]\n//\n")
    reading = read(parse_subgraph(text, name="bread"))
    assert [u.motion for u in reading.subgraph.units] == ["place"]
    assert reading.waits == ("unit 2: 'ferment' is a wait, no robot step; 'risen dough' is "
                             "'dough' later",)
    assert [str(s) for s in derive_subgoals(reading)] == ["(pick-and-place, dough, in, bowl)"]
    assert reading.subgraph.units[0].outputs[1].goal_mark == 1
    assert "ferment" in WAITS

"""The motion checker on whole plans: a gold-like plan is feasible step by step, and wrong
or impossible steps are infeasible with the right kind, within the time bound, leaving the
scene as it was."""

from __future__ import annotations

import numpy as np
import pytest

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.errors import UnknownNameError
from verify.motion.check import MotionChecker, MotionStep
from verify.motion.scene import with_object
from verify.motion.snapshot import save_after_steps

PLACES = {"bread": "bag#1", "milk": "carton#1", "egg": "carton#2", "flour": "bag#2",
          "sugar": "jar#1", "salt": "shaker#1", "butter": "package#1"}

GOLD = [
    MotionStep(("pick-and-place",), "bread", "bag#1", "cutting board", "on"),
    MotionStep(("cut",), "bread", "cutting board", "cutting board", "on", "bread knife"),
    MotionStep(("pour",), "milk", "carton#1", "glass", "in"),
    MotionStep(("pick-and-place",), "frying pan", None, "stove", "on"),
    MotionStep(("switch",), "stove", None, "stove", "on"),
    MotionStep(("heat",), "egg", "carton#2", "frying pan", "in"),
    MotionStep(("pour",), "flour", "bag#2", "mixing bowl", "in"),
    MotionStep(("scoop",), "sugar", "jar#1", "mixing bowl", "in", "spoon"),
    MotionStep(("sprinkle",), "salt", "shaker#1", "mixing bowl", "in"),
    MotionStep(("mix",), "batter", None, "mixing bowl", "in", "whisk"),
    MotionStep(("spread",), "butter", "package#1", "bread", "on", "knife"),
]


@pytest.fixture(scope="module")
def checker():
    with MotionChecker() as motion:
        yield motion


def _poses(checker):
    return {n: b.pose.translation.copy() for n, b in checker.scene.bodies.items()}


def test_gold_like_plan_is_feasible_step_by_step(checker, tmp_path):
    checker.reset(PLACES)
    verdicts = save_after_steps(checker.check, checker.snapshot, GOLD, tmp_path, {len(GOLD) - 1})
    failures = [(s.skills, s.object, v.reason) for s, v in zip(GOLD, verdicts, strict=True) if not v.feasible]
    assert failures == []
    scene = checker.scene
    assert scene.rests("bread", "on", "cutting board", 0.02)
    assert scene.rests("milk", "in", "glass", 0.02)
    assert scene.rests("egg", "in", "frying pan", 0.02)
    assert scene.rests("frying pan", "on", "stove", 0.02) and scene.get("stove").state == "on"
    assert scene.rests("batter", "in", "mixing bowl", 0.02)
    assert scene.rests("butter", "on", "bread", 0.02)
    png = (tmp_path / f"step_{len(GOLD) - 1:02d}.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 1000


def test_wrong_source_fails_on_the_effect_and_changes_nothing(checker):
    checker.reset(PLACES)
    before = _poses(checker)
    verdict = checker.check(MotionStep(("pick-and-place",), "bread", "plate", "cutting board",
                                       "on"))
    assert not verdict.feasible and verdict.kind == "effect"
    assert verdict.reason == "effect not reached: bread not on cutting board"
    after = _poses(checker)
    assert before.keys() == after.keys()
    assert all(np.allclose(before[n], after[n]) for n in before)


def test_pouring_from_the_wrong_package_fails(checker):
    checker.reset(PLACES)
    verdict = checker.check(MotionStep(("pour",), "milk", "carton#2", "glass", "in"))
    assert verdict.kind == "effect"


def test_unknown_object_is_named(checker):
    checker.reset(PLACES)
    verdict = checker.check(MotionStep(("pick-and-place",), "unicorn", None, "plate", "on"))
    assert (verdict.feasible, verdict.kind, verdict.reason) == (False, "unknown_object",
                                                                 "unknown object unicorn")
    verdict = checker.check(MotionStep(("pour",), "milk", "carton#1", "bathtub", "in"))
    assert verdict.kind == "unknown_object" and "bathtub" in verdict.reason


def test_unknown_skill_and_place_are_user_errors(checker):
    with pytest.raises(UnknownNameError, match="juggle"):
        checker.check(MotionStep(("juggle",), "egg", None, "plate", "on"))
    with pytest.raises(UnknownNameError, match="moon"):
        checker.reset({"egg": "moon"})


def test_enclosed_target_is_infeasible_within_the_bound(checker):
    checker.reset(PLACES)
    glass = DEFAULT_KITCHEN.get("glass")
    x, y, _ = glass.pose
    for k, (dx, dy, sx, sy) in enumerate([(0.08, 0, 0.02, 0.18), (-0.08, 0, 0.02, 0.18),
                                          (0, 0.08, 0.18, 0.02), (0, -0.08, 0.18, 0.02)]):
        checker.add_obstacle(f"wall {k}", (sx, sy, 0.45), (x + dx, y + dy, 0.225))
    checker.add_obstacle("lid", (0.18, 0.18, 0.02), (x, y, 0.46))
    verdict = checker.check(MotionStep(("pour",), "milk", "carton#1", "glass", "in"))
    # Every pose over the glass is inside the cage, so no collision-free IK exists.
    assert not verdict.feasible and verdict.kind in ("no_ik", "no_path")
    assert verdict.seconds < 5.0


def test_target_out_of_reach_has_no_ik():
    far = with_object(DEFAULT_KITCHEN, "glass", pose=(1.5, 0.0, 0.0))
    with MotionChecker(far) as checker:
        checker.reset({"milk": "carton#1"})
        verdict = checker.check(MotionStep(("pour",), "milk", "carton#1", "glass", "in"))
    assert not verdict.feasible and verdict.kind == "no_ik"
    assert verdict.reason.startswith("no IK solution for ") and verdict.reason.endswith("of milk")
    assert verdict.seconds < 5.0


def test_switch_and_open_change_state(checker):
    checker.reset(PLACES)
    assert checker.check(MotionStep(("switch",), "toaster", None, "toaster", "on")).feasible
    assert checker.scene.get("toaster").state == "on"
    assert checker.check(MotionStep(("open",), "jar#1", None, "jar#1", "open")).feasible
    assert checker.scene.get("jar#1").state == "open"


def test_bread_under_a_tall_pile_is_lifted_from_the_side_with_the_pile(checker):
    """A top grasp's palm would crush the six layers on the bread; the side grasp reaches
    under them and the whole sandwich moves."""
    layers = ["ham", "cheese", "turkey", "tomato", "lettuce", "bacon"]
    places = {"bread": "cutting board", **dict(zip(layers, ["bread", *layers[:-1]], strict=True))}
    checker.reset(places)
    verdict = checker.check(MotionStep(("pick-and-place",), "bread", "cutting board",
                                       "serving plate", "on"))
    assert verdict.feasible, verdict.reason
    assert all(checker.scene.rests(n, "on", "serving plate", 0.02) for n in ["bread", *layers])


def test_scooped_food_lands_with_what_lies_on_it_and_the_spoon_clears_both(checker):
    """The spoon hovers high enough over the bread for the egg and the chives on it."""
    checker.reset({"egg mixture": "frying pan", "chives": "egg mixture", "bread": "plate"})
    verdict = checker.check(MotionStep(("scoop",), "egg mixture", "frying pan", "bread", "on",
                                       "spoon"))
    assert verdict.feasible, verdict.reason
    assert checker.scene.rests("chives", "on", "bread", 0.02)


def test_a_long_lift_goes_straight_up(checker):
    """Lifts longer than a short move still follow the vertical line (no RRTConnect
    search for a narrow passage along the table); a long sideways move does not."""
    from verify.motion.ik import solve_ik
    from verify.motion.primitives import down, raised

    checker.reset(PLACES)
    executor = checker._executor
    low = down(np.array([0.40, -0.15, 0.03]), 0.0)
    executor.q = solve_ik(checker.robot, low, executor.q)

    def valid(q: np.ndarray) -> bool:
        return checker.scene.world.first_collision(q) is None

    path = executor._linear(raised(low, 0.45), valid)
    assert path is not None
    tcp = np.array([checker.robot.tcp_pose(q).translation for q in path])
    assert np.abs(tcp[:, :2] - low.translation[:2]).max() < 0.005
    assert tcp[-1, 2] == pytest.approx(0.48, abs=1e-3)
    assert executor._linear(down(np.array([0.45, -0.4, 0.3]), 0.0), valid) is None


def test_a_full_blender_is_switched_at_its_front(checker):
    """The food piled in the blender covers its top; its switch is low on the front."""
    fruit = ["strawberry", "banana", "yogurt", "milk", "honey", "ice"]
    checker.reset({"strawberry": "blender", **dict(zip(fruit[1:], fruit[:-1], strict=True))})
    verdict = checker.check(MotionStep(("switch",), "blender", None, "blender", "on"))
    assert verdict.feasible, verdict.reason
    assert checker.scene.get("blender").state == "on"


def test_a_walled_in_blender_cannot_be_switched(checker):
    checker.reset(PLACES)
    x, y, _ = DEFAULT_KITCHEN.get("blender").pose
    for k, (dx, dy, sx, sy) in enumerate([(0.07, 0, 0.02, 0.16), (-0.07, 0, 0.02, 0.16),
                                          (0, 0.07, 0.16, 0.02), (0, -0.07, 0.16, 0.02)]):
        checker.add_obstacle(f"wall {k}", (sx, sy, 0.3), (x + dx, y + dy, 0.15))
    verdict = checker.check(MotionStep(("switch",), "blender", None, "blender", "on"))
    assert not verdict.feasible and verdict.kind in ("no_ik", "no_path")
    assert checker.scene.get("blender").state == "off"

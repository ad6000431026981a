"""Equipment the text calls for and the kitchen lacks: named, and never a false alarm."""

import pytest

from domains.cooking.equipment import equipment_needed, missing_equipment
from domains.cooking.kitchen import DEFAULT_KITCHEN


@pytest.mark.parametrize("step, needed", [
    ("Preheat the grill to medium-high heat.", ("grill",)),
    ("Place the chicken on the hot grill and cook 5 minutes.", ("grill",)),
    ("Brush the grill grates with oil.", ("grill",)),
    ("Beat the butter in a stand mixer fitted with the paddle attachment.", ("stand mixer",)),
    ("Cook on low in a slow cooker for 8 hours.", ("slow cooker",)),
    ("Thread the shrimp onto skewers.", ("skewers",)),
    ("Heat a grill pan over medium heat and cook the sandwich.", ()),
    ("Butter the bread and make a grilled cheese in a skillet.", ()),
    ("Beat the eggs with a hand mixer, then chill in the refrigerator.", ()),
    ("Air fry at 400 F. Use your air fryer basket.", ("air fryer",)),
    ("Beat with a whisk or an electric mixer.", ()),
    ("Cook in a slow cooker or a heavy pot for 8 hours.", ()),
    ("Grate the cheese over the pasta.", ()),
    ("Brush with bbq sauce and bake.", ()),
    ("Fire up the barbecue.", ("grill",)),
])
def test_equipment_is_read_from_what_the_steps_say(step, needed):
    assert equipment_needed([step]) == needed


def test_only_equipment_the_kitchen_lacks_is_missing():
    steps = ["Preheat the oven to 350 F.", "Light the charcoal grill."]
    assert missing_equipment(steps, DEFAULT_KITCHEN) == ("grill",)
    assert missing_equipment(steps[:1], DEFAULT_KITCHEN) == ()

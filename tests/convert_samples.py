"""A small conversion task shared by the converter tests (names as the kitchen spells them)."""

from __future__ import annotations

from domains.steps import ConversionTask, WorkedExample, parse_steps

OMELETTE = WorkedExample(
    title="omelette",
    ingredients=("egg", "salt", "butter"),
    steps=parse_steps("""crack | egg | in | mixing bowl
sprinkle | salt | in | mixing bowl
whisk | egg, salt | in | mixing bowl => beaten egg
place | butter | in | frying pan
pour | beaten egg | in | frying pan
fry | beaten egg, butter | in | frying pan => omelette
place | omelette | on | plate
"""),
    instructions=("Crack the egg into a bowl, add salt and whisk.",
                  "Melt the butter in a pan, pour in the egg and cook until set.", "Serve."),
)

TOAST = ConversionTask(
    title="buttered toast with jam",
    ingredients=("bread", "butter", "jam"),
    instructions=("Toast the bread.", "Spread butter and jam on the toast.", "Serve on a plate."),
    kitchen=("toaster", "knife", "plate", "cutting board"),
    verbs=("toast", "spread", "place", "cut", "sauté", "pick-and-place"),
    examples=(OMELETTE,),
)

"""The prompt a language model converts a recipe under, as chat messages.

The text lives in versioned files beside this module (`prompts/steps-v1.md`, ...), so a
changed prompt is a new version and results name the version they were measured with.
The system message states the robot's skills with their arguments, the step-line grammar
and its rules; each worked example is a pair of chat turns (the recipe as the user gives
it, its step lines as the answer), and the task itself is the last user turn.

- `steps-v1`: the system message also lists the task's verbs and kitchen objects; the
  task's turn lists its instructions.
- `steps-v2` (the default): the system message is the same for every recipe, so a model's
  cache of it serves the next recipe too; each recipe's turn lists its own verbs and
  kitchen objects, and the task's instructions are not listed there: the decoder feeds
  them one at a time as `#` lines of the answer (`constrained`).
"""

from __future__ import annotations

from importlib import resources
from string import Template

from domains.skills import SKILLS
from domains.steps import ConversionTask, WorkedExample, format_steps

PROMPT_VERSION = "steps-v2"

# What each skill's step line names, with a line that uses it. A skill added to
# `domains.skills` without a line here fails `tests/test_convert_prompt.py`.
SKILL_USAGE: dict[str, tuple[str, str]] = {
    "pick-and-place": ("object: the thing moved; target: where it is put",
                       "place | bread | on | plate"),
    "pour": ("object: a liquid or loose ingredient; target: the vessel it is poured into",
             "pour | milk | in | saucepan"),
    "scoop": ("object: an ingredient taken with a spoon or ladle; target: where it goes",
              "scoop | rice | in | bowl"),
    "sprinkle": ("object: a seasoning or a pinch of something; target: what it falls on or in",
                 "sprinkle | salt, pepper | in | mixing bowl"),
    "mix": ("object: the ingredients mixed; target: the vessel that holds them",
            "whisk | egg, milk | in | mixing bowl => batter"),
    "cut": ("object: the food cut; target: the cutting board it lies on",
            "chop | onion | on | cutting board"),
    "spread": ("object: a soft ingredient; target: the food it is spread over",
               "spread | butter | on | toast"),
    "heat": ("object: the food cooked; target: the pan, pot or appliance it cooks in",
             "fry | batter | in | frying pan => pancake"),
    "switch": ("object: the appliance; target: the same appliance",
               "preheat | oven | on | oven"),
    "open": ("object: what the package or pot holds; target: the container",
             "open | olives | in | jar"),
}

Message = dict[str, str]


def prompt_template(version: str = PROMPT_VERSION) -> Template:
    """The system prompt of `version`, with $skills (and in v1 $verbs and $kitchen)."""
    path = resources.files("learned.convert") / "prompts" / f"{version}.md"
    return Template(path.read_text(encoding="utf-8"))


def system_prompt(task: ConversionTask, version: str = PROMPT_VERSION) -> str:
    """The system message: skills, verbs, kitchen, grammar and rules for `task`."""
    skills = "\n".join(f"- {skill}: {SKILL_USAGE[skill][0]}. Example: {SKILL_USAGE[skill][1]}"
                       for skill in SKILLS)
    return prompt_template(version).substitute(
        skills=skills, verbs=", ".join(task.verbs), kitchen=", ".join(task.kitchen)).strip()


def recipe_request(title: str, ingredients: tuple[str, ...], instructions: tuple[str, ...],
                   kitchen: tuple[str, ...] = (), verbs: tuple[str, ...] = (),
                   notes: tuple[str, ...] = ()) -> str:
    """A recipe as the user turn shows it: title, ingredient names, what the list notes of
    them ("chives: chopped", work the steps take for done), (in v2) its kitchen objects and
    verbs, the cook's own steps."""
    lines = [f"Recipe: {title}", f"Ingredients: {', '.join(ingredients)}"]
    noted = [f"{name}: {note}" for name, note in zip(ingredients, notes, strict=False) if note]
    if noted:
        lines.append(f"As the list gives them: {'; '.join(noted)}")
    if kitchen:
        lines.append(f"Kitchen: {', '.join(kitchen)}")
    if verbs:
        lines.append(f"Verbs: {', '.join(verbs)}")
    if instructions:
        lines.append("Instructions:")
        lines += [f"{number}. {text}" for number, text in enumerate(instructions, start=1)]
    lines.append("Write the step lines.")
    return "\n".join(lines)


def example_turns(example: WorkedExample, version: str = PROMPT_VERSION) -> list[Message]:
    """One worked example as a user turn and the assistant's answer."""
    kitchen: tuple[str, ...] = ()
    verbs: tuple[str, ...] = ()
    if version != "steps-v1":
        kitchen = tuple(dict.fromkeys(s.target for s in example.steps
                                      if s.target not in example.ingredients and not s.product))
        verbs = tuple(dict.fromkeys(s.verb for s in example.steps))
    return [{"role": "user", "content": recipe_request(example.title, example.ingredients,
                                                       example.instructions, kitchen, verbs)},
            {"role": "assistant", "content": format_steps(example.steps).strip()}]


def build_messages(task: ConversionTask, version: str = PROMPT_VERSION) -> list[Message]:
    """The chat messages that ask a model for `task`'s step lines."""
    messages: list[Message] = [{"role": "system", "content": system_prompt(task, version)}]
    for example in task.examples:
        messages += example_turns(example, version)
    if version == "steps-v1":
        request = recipe_request(task.title, task.ingredients, task.instructions, notes=task.notes)
    else:
        request = recipe_request(task.title, task.ingredients, (), task.kitchen, task.verbs, task.notes)
    messages.append({"role": "user", "content": request})
    return messages

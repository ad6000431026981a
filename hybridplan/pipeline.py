"""plan_and_verify: propose, compile, validate, repair, (check motion) and report.

The stages are usable on their own; this module only wires them, in one direction:
check the request -> resolve names and fit the recipe to the ingredients -> refuse a
kitchen without the recipe's equipment -> propose -> compile -> validate each candidate ->
repair the best when none is valid -> motion check -> PlanReport.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache, partial
from pathlib import Path
from typing import TYPE_CHECKING

from domains.cooking.adapt import omit_ingredients
from domains.cooking.catalogue import CATALOGUE, affordances_of
from domains.cooking.kitchen import DEFAULT_KITCHEN, Kitchen
from domains.cooking.mains import main_ingredients
from domains.cooking.recipes import load_recipes
from domains.cooking.substitutions import ROLES, rename_ingredients
from domains.core import Subgoal, Verdict
from domains.errors import UnknownNameError
from domains.kinds import ITEM
from domains.pddl.compile import CompiledProblem, compile_recipe
from domains.pddl.schemas import asked_affordances
from domains.pddl.world import AffordanceLookup, World
from domains.recipe import Recipe
from hybridplan.report import FAILED, REPAIRED, VERIFIED, PlanReport, StepReport
from hybridplan.request import check_limits, normal_request, shown
from hybridplan.resolve import MIN_RECIPE_SIMILARITY, Match, NameResolver, Resolution
from learned.convert import Converter
from learned.decode import Proposer, load_proposer
from learned.foon_data import defined_names
from verify.align import align_to_suggestions
from verify.prune import prune_senseless
from verify.repair import RepairOptions, repair_plan
from verify.sense import SenseReport, check_sense
from verify.symbolic import validate

if TYPE_CHECKING:  # learning imports the intake and the lifter: loaded only when a text is given
    from hybridplan.learning import Learned

# (ingredient, {(affordance, the state it is granted in, None: any)}): a recipe file's own word
Asks = frozenset[tuple[str, frozenset[tuple[str, str | None]]]]
# An ingredient nothing in the recipe stands for, below this similarity to every missing
# one, is an extra: it must end up in the finished dish.
MIN_STAND_IN_SIMILARITY = 0.4


@lru_cache(maxsize=1)
def default_proposer() -> Proposer:
    return load_proposer()


@lru_cache(maxsize=1)
def default_resolver() -> NameResolver:
    return NameResolver()


@dataclass(frozen=True)
class FittedRecipe:
    """A known recipe fitted to the ingredients at hand."""

    recipe: Recipe
    template: str
    extras: tuple[str, ...]  # given ingredients the recipe has no place for
    resolution: Resolution
    original: Recipe  # the recipe as known, before the fitting
    own_asks: Asks = frozenset()  # what a recipe file does to its own ingredients (`_own_asks`)

    def affordances(self, name: str) -> frozenset[str] | None:
        """What an ingredient affords in any state (`affordance_lookup`)."""
        return affordance_lookup(self.typing, self.own_asks)(name)

    @property
    def typing(self) -> frozenset[tuple[str, str]]:
        return _typing(self.resolution.typed_by)


def _typing(typed_by: Mapping[str, Match | None]) -> frozenset[tuple[str, str]]:
    """(ingredient outside the catalogue, the catalogue entry it is typed as)."""
    return frozenset((name, match.name) for name, match in typed_by.items() if match)


def affordance_lookup(typing: frozenset[tuple[str, str]], own_asks: Asks) -> AffordanceLookup:
    """What an ingredient affords in any state: its catalogue record's affordances (one
    outside the catalogue, its nearest entry's), and what its own recipe does to it as it
    starts. A recipe file from elsewhere may ask more of an ingredient than the catalogue
    grants (FOON pours whole potatoes from the bag); where the ingredient is the recipe's
    own, the recipe is the cook's word for it. A stand-in has its own record only."""
    nearest = dict(typing)
    asks = {x: frozenset(a for a, state in pairs if state is None) for x, pairs in own_asks}

    def affords(name: str) -> frozenset[str] | None:
        found = affordances_of(nearest.get(name, name))
        return found if found is None or name not in asks else found | asks[name]

    return affords


def granted_when(own_asks: Asks) -> dict[str, frozenset[tuple[str, str]]]:
    """What a recipe file grants its own ingredients in a state only, as it did them: the
    lemon it sprinkled once sliced is sprinkled sliced, never whole (World.granted_when)."""
    return {x: frozenset((a, state) for a, state in pairs if state is not None) for x, pairs in own_asks
            if any(state is not None for _, state in pairs)}


def plan_and_verify(recipe: str | Recipe, ingredients: Sequence[str] = (), *,
                    kitchen: Kitchen | None = None, beams: int = 3, repair: bool = True,
                    motion: bool = False, time_limit: float = 30.0,
                    proposer: Proposer | None = None, resolver: NameResolver | None = None,
                    snapshots: Path | None = None, planner_seconds: float = 0.0,
                    verbose: bool = False, recipe_text: str | None = None,
                    converter: Converter | None = None) -> PlanReport:
    """Plan `recipe` with `ingredients` and check the plan; see PlanReport.status. The
    greedy proposal is judged first; only when it does not verify are `beams` candidates
    searched (the best of them is the one repaired).
    With `motion`, every step is also run on the simulated arm, and with `snapshots` a
    picture of the scene after each step is saved in that folder (`verbose`: with
    pybullet's own messages on stderr). `planner_seconds` lets
    repair call Fast Downward (for that long a call) where the recipe's own steps cannot
    mend the plan; it is off by default because one call takes 5 to 50 s here. A custom
    `proposer` needs `candidates(recipe, ingredients, beams=...)`, called with the request
    already checked (and, for a learned recipe, `defined=`: the names its reading
    defines). Names are normalised first (`hybridplan.request`); `time_limit` bounds
    the whole call, checked between stages (a stage already running is not cut short).

    A recipe the knowledge base lacks is planned from a `Recipe` (one `hybridplan learn`
    wrote, read with `read_learned`) or from `recipe_text` (a recipe as text, learned
    first with `converter`, by default the rule-based one); without `ingredients`
    it is planned with its own, and has at hand all the food its file lays out."""
    template: Recipe | None = None
    if recipe_text is not None:
        from hybridplan.learning import learn_text

        learned = learn_text(recipe_text, converter, kitchen or DEFAULT_KITCHEN)
        if learned.recipe is None:
            return unlearned_report(learned, ingredients)
        recipe = learned.recipe
    # planned with its own ingredients, a recipe file has at hand all it starts with
    all_at_hand = isinstance(recipe, Recipe) and not ingredients
    if isinstance(recipe, Recipe):
        template, recipe = recipe, recipe.name
        ingredients = ingredients or template.ingredients
    request = normal_request(recipe, ingredients, CATALOGUE if template is None
                             else {*CATALOGUE, *template.ingredients})
    recipe, ingredients = request.recipe, list(request.ingredients)
    check_limits(beams, time_limit, planner_seconds)
    kitchen = kitchen or DEFAULT_KITCHEN
    timings: dict[str, float] = {}
    clock = time.perf_counter()
    deadline = clock + time_limit

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[stage] = timings.get(stage, 0.0) + now - clock
        clock = now

    fitted = _fitted(recipe, tuple(ingredients), resolver or default_resolver(), template)
    lap("resolve")
    normalised = {"normalised": request.renamed} if request.renamed else {}
    asks = {"recipe_asks": _asks_shown(fitted.own_asks)} if fitted.own_asks else {}
    report = dict(recipe=recipe, ingredients=tuple(ingredients), timings=timings,
                  resolved={**normalised, **_origin(template), **fitted.resolution.to_dict(), **asks})
    if not fitted.recipe.ingredients:
        return PlanReport(status=FAILED, steps=(), reason=_nothing_kept(fitted), **report)
    lost = [m for m in main_ingredients(fitted.original) if m in fitted.resolution.omitted]
    if lost:
        return PlanReport(status=FAILED, steps=(), reason=f"without {', '.join(lost)} there is no "
                          f"{fitted.template}: a main ingredient is not at hand", **report)
    missing = _missing_equipment(fitted.recipe, kitchen)
    if missing:
        return PlanReport(status=FAILED, steps=(), reason=f"the kitchen has no {missing}, "
                          f"which {fitted.template!r} needs", **report)
    # a learned recipe's own names (its products, places) are offered beside the fixed ones
    own = {"defined": defined_names(template, template.ingredients)} if template is not None else {}
    proposer = proposer or default_proposer()
    asked_as = proposer.planned_as([recipe])[0]
    # a recipe the model never trained on: the shape of a known one (the proposer asks it so),
    # with the line memory's lines where its title is unlike all it knows
    if asked_as != recipe:
        report["resolved"]["proposed_as"] = asked_as
    propose = proposer.candidates
    judged_plans: dict[tuple[Subgoal, ...], Verdict] = {}
    allowed = {*ingredients, *kitchen.names()}
    checks = MotionRequest(motion, snapshots, kitchen, deadline, verbose)

    def sense_in(problem: CompiledProblem, plan: Sequence[Subgoal]) -> SenseReport:
        at_hand = _starting_items(problem.world) if all_at_hand else set()
        return check_sense(problem.world, plan, allowed | at_hand, fitted.recipe.subgoals)

    # Greedy first: most requests verify on the greedy proposal, which costs a third of a
    # beam search; the beams are searched only when it does not verify.
    for width in dict.fromkeys((1, beams)):
        candidates = propose(recipe, list(ingredients), beams=width, **own)
        lap("propose")
        if recalled := sorted({name for c in candidates for name in c.recalled}):
            report["resolved"]["recalled"] = recalled
        if time.perf_counter() > deadline:
            return PlanReport(status=FAILED, steps=(), reason=_out_of_time(time_limit, "proposing"),
                              candidates=len(candidates), **report)
        named = {n for c in candidates for s in c.subgoals for n in (s.object, s.target)}
        # An extra with no role in the recipe is reported unused (`resolved["unused"]`), not
        # forced into the dish where no step of the recipe would put it.
        compiled = compiled_problem(fitted, kitchen, frozenset(named & set(kitchen.names())))
        lap("compile")
        report["candidates"] = len(candidates)
        for candidate in candidates:
            if candidate.subgoals in judged_plans:
                continue  # the greedy proposal again, among the beams
            if judged_plans and time.perf_counter() > deadline:
                break  # the best candidate is always judged; repair and the report need a verdict
            verdict = judged_plans[candidate.subgoals] = validate(compiled, candidate.subgoals)
            if verdict.valid and (judged := sense_in(compiled, candidate.subgoals)).ok:
                lap("validate")
                return _finish(VERIFIED, compiled, candidate.subgoals, verdict, judged, (),
                               checks, report, lap)
        lap("validate")
    best = candidates[0].subgoals if candidates else ()
    sense = partial(sense_in, compiled)
    if not repair:
        verdict = judged_plans.get(best) or validate(compiled, best)  # no candidate: the empty plan's
        return _finish(FAILED, compiled, best, verdict, sense(best), (), checks, report, lap)
    left = deadline - time.perf_counter()
    if left <= 0:
        verdict = judged_plans.get(best) or validate(compiled, best)
        return _finish(FAILED, compiled, best, verdict, sense(best), (), checks, report, lap,
                       reason=_out_of_time(time_limit, "validating, before repair"))
    result = repair_plan(compiled, best, fitted.recipe.subgoals,
                         RepairOptions(time_limit=left, planner_seconds=planner_seconds))
    plan, verdict, pruned = result.subgoals, result.verdict, ()
    if verdict.valid:  # valid, yet a step may still be one a cook would object to
        plan, pruned = prune_senseless(compiled, plan, sense)
        verdict = validate(compiled, plan) if pruned else verdict
    judged, changes = sense(plan), (*result.edits, *pruned)
    aligned = align_to_suggestions(compiled, best, fitted.recipe.subgoals)
    if aligned.verdict.valid and (len(aligned.edits) < len(changes) or not (verdict.valid and judged.ok)):
        # the recipe's own steps, reached from the proposal in fewer edits
        if (aligned_sense := sense(aligned.subgoals)).ok:
            plan, verdict, judged, changes = aligned.subgoals, aligned.verdict, aligned_sense, aligned.edits
    lap("repair")
    edits = tuple(edit.to_dict() for edit in changes)
    status = REPAIRED if verdict.valid and judged.ok else FAILED
    reason = None if status == REPAIRED else (
        result.exhausted or verdict.reason or f"the sense check objects: {judged.findings[0].message}")
    return _finish(status, compiled, plan, verdict, judged, edits, checks, report, lap, reason=reason)


def unlearned_report(learned: Learned, ingredients: Sequence[str]) -> PlanReport:
    """The failed report of a recipe given as text that the learning filter accepted no
    conversion of: why, and how learning went."""
    return PlanReport(recipe=learned.title, ingredients=tuple(ingredients), status=FAILED, steps=(),
                      reason=f"the recipe could not be learned: {learned.reason}",
                      resolved={"learned": learned.summary()})


def _recorded_typing(recipe: Recipe | None, unknown: list[str], resolver: NameResolver) -> dict[str, Match]:
    """How a learned recipe's header types its ingredients outside the catalogue: the
    typing its structure was validated under when it was learned."""
    if recipe is None:
        return {}
    from hybridplan.learning import learned_typing

    recorded = {name: entry for name, entry in learned_typing(recipe).items() if name in unknown}
    return {name: Match(entry, float(resolver.similarities([name], [entry])[0, 0]))
            for name, entry in recorded.items()}


def _origin(recipe: Recipe | None) -> dict:
    """The report's word on how a recipe outside the knowledge base was learned."""
    if recipe is None:
        return {}
    from hybridplan.learning import learned_note

    note = learned_note(recipe)
    return {"learned": note} if note else {}


def compiled_problem(fitted: FittedRecipe, kitchen: Kitchen, places: frozenset[str]) -> CompiledProblem:
    """compile_recipe of the fitted recipe in `kitchen` with the kitchen objects `places`,
    shared by the calls that ask for the same: a compiled problem keeps what validating
    it grounded, so a request seen before compiles and validates warm."""
    return _compiled(fitted.recipe, kitchen, fitted.typing, fitted.own_asks, places)


@lru_cache(maxsize=32)
def _compiled(recipe: Recipe, kitchen: Kitchen, typing: frozenset[tuple[str, str]], own_asks: Asks,
              places: frozenset[str]) -> CompiledProblem:
    """One compiled problem per key, its ingredients affording what `affordance_lookup` and
    `granted_when` say."""
    return compile_recipe(recipe, kitchen, affordance_lookup(typing, own_asks), (), places,
                          granted_when(own_asks))


@lru_cache(maxsize=64)
def _fitted(name: str, ingredients: tuple[str, ...], resolver: NameResolver,
            known: Recipe | None) -> FittedRecipe:
    """fit_recipe, once per request: the fitted recipe keeps its FOON reading and subgoals
    (the sense check reads them), which cost more to derive than the rest of a warm call."""
    return fit_recipe(name, list(ingredients), resolver, known)


def fit_recipe(name: str, ingredients: list[str], resolver: NameResolver,
               known: Recipe | None = None) -> FittedRecipe:
    """The known recipe `name` names (or the nearest by title), with the given ingredients
    standing in for its own: first by the substitution table, then by similarity within
    one catalogue kind (milk, a dairy, never stands in for pepper, a spice). A given
    ingredient like no missing one of its kind is an extra, and the resolution says which
    missing one it resembled and why it did not take its place. `known` is the recipe to
    fit when it is not in the knowledge base (a learned one)."""
    template, title_match = (known, None) if known is not None else _template(name, resolver)
    own = list(template.ingredients)
    missing = [i for i in own if i not in ingredients]
    extras = [i for i in ingredients if i not in own]
    renamed: dict[str, str] = {}  # recipe ingredient -> the given one standing in for it
    roles = ROLES.get(template.name, {})
    for extra in list(extras):
        role = next((m for m in missing if extra in roles.get(m, ()) and m not in renamed), None)
        if role is not None:
            renamed[role] = extra
            extras.remove(extra)
    unknown = [i for i in ingredients if i not in CATALOGUE]
    typed_by = {i: resolver.nearest(i, list(CATALOGUE)) for i in unknown} | _recorded_typing(known, unknown,
                                                                                          resolver)
    open_slots = [m for m in missing if m not in renamed]
    # a recipe file's own names outside the catalogue are of their nearest entry's kind too
    kinds_by = typed_by | {m: resolver.nearest(m, list(CATALOGUE)) for m in open_slots
                           if m not in CATALOGUE and m not in typed_by}
    for extra, match in _same_kind_pairs(extras, open_slots, resolver, kinds_by).items():
        # A recipe matched by title has no ingredient list of the request's to keep to:
        # every given ingredient takes the place of the most similar missing one of its kind.
        if match.similarity >= MIN_STAND_IN_SIMILARITY or title_match is not None:
            renamed[match.name] = extra
            extras.remove(extra)
    omitted = tuple(m for m in missing if m not in renamed)
    resolution = Resolution(recipe=title_match, stand_ins={new: old for old, new in renamed.items()},
                            omitted=omitted, typed_by=typed_by,
                            not_stand_ins=_unlike_kinds(extras, omitted, resolver, kinds_by),
                            unused=tuple(extras))
    fitted = omit_ingredients(rename_ingredients(template, renamed), omitted)
    return FittedRecipe(fitted, template.name, tuple(extras), resolution, template,
                        _own_asks(known, [i for i in own if i not in renamed and i not in omitted], typed_by))


def _own_asks(recipe: Recipe | None, kept: list[str], typed_by: dict[str, Match]) -> Asks:
    """For a recipe from a file, what its own steps do to its own ingredients beyond their
    catalogue records, and in which state (`asked_affordances`); nothing for the knowledge
    base's recipes, which keep to the catalogue (as learned ones do: the filter judged them
    on its terms)."""
    if recipe is None:
        return frozenset()
    asked = asked_affordances(recipe.subgoals, set(kept), affordance_lookup(_typing(typed_by), frozenset()))
    return frozenset(asked.items())


def _starting_items(world: World) -> set[str]:
    """The food a recipe's world holds from the start: its ingredients, and what its
    reading does not count among them though the file lays it out (FOON's egg shell,
    napkin)."""
    return {x for x, kind in world.kinds.items() if kind == ITEM and x not in world.products}


def _asks_shown(own_asks: Asks) -> dict[str, list[str]]:
    """A recipe file's own word on its ingredients, for the report: {"lemon": ["sprinklable
    when cut"]}."""
    return {x: sorted(a if state is None else f"{a} when {state}" for a, state in pairs)
            for x, pairs in sorted(own_asks)}


def _kind(name: str, typed_by: dict[str, Match]) -> str | None:
    """The catalogue kind of `name`, or of its nearest catalogue entry when it has none."""
    entry = CATALOGUE.get(typed_by[name].name if name in typed_by else name)
    return entry.kind if entry else None


def _same_kind_pairs(given: list[str], slots: list[str], resolver: NameResolver,
                     typed_by: dict[str, Match]) -> dict[str, Match]:
    """Each given name paired with the most similar slot of its own kind (greedily, most
    similar pairs first, as NameResolver.pair does), kind by kind."""
    pairs: dict[str, Match] = {}
    for kind in dict.fromkeys(_kind(g, typed_by) for g in given):
        pairs |= resolver.pair([g for g in given if _kind(g, typed_by) == kind],
                               [s for s in slots if _kind(s, typed_by) == kind])
    return pairs


def _unlike_kinds(extras: list[str], omitted: tuple[str, ...], resolver: NameResolver,
                  typed_by: dict[str, Match]) -> dict[str, str]:
    """Why each extra did not stand in for the left-out ingredient it resembles most,
    where that one is of another kind: the report says so rather than force a bad swap."""
    reasons: dict[str, str] = {}
    for extra, match in resolver.pair(extras, list(omitted)).items():
        kinds = _kind(extra, typed_by), _kind(match.name, typed_by)
        if kinds[0] != kinds[1]:
            reasons[extra] = (f"kind {kinds[0]}, not {kinds[1]} as {match.name!r} is: no stand-in "
                              "for it, which is left out")
    return reasons


def _template(name: str, resolver: NameResolver) -> tuple[Recipe, Match | None]:
    """The known recipe called `name`, or the one whose title is nearest with that match;
    UnknownNameError when no title is near enough."""
    recipes = {r.name: r for r in load_recipes()}
    exact = recipes.get(name.strip().lower())
    if exact is not None:
        return exact, None
    match = resolver.nearest(name, list(recipes))
    if match.similarity < MIN_RECIPE_SIMILARITY:
        raise UnknownNameError(f"no known recipe resembles {shown(name)} (nearest: {match.name!r}, "
                               f"similarity {match.similarity:.2f})")
    return recipes[match.name], match


# A reason names this many unknown ingredients, then counts the rest: it stays one line.
NAMED_IN_REASON = 3


def _nothing_kept(fitted: FittedRecipe) -> str:
    """Why a request that keeps none of the recipe's ingredients cannot be planned: left
    to compile, the recipe would have no step (or no goal) left."""
    typed = list(fitted.resolution.typed_by.items())
    unknown = "; ".join(f"{shown(name)} is not in the catalogue (nearest {match.name!r}, "
                        f"similarity {match.similarity:.2f})" for name, match in typed[:NAMED_IN_REASON])
    if len(typed) > NAMED_IN_REASON:
        unknown += f"; and {len(typed) - NAMED_IN_REASON} more"
    return (f"none of the ingredients given is one of {fitted.template!r}'s or can stand in for one"
            + (f": {unknown}" if unknown else ""))


def _out_of_time(time_limit: float, stage: str) -> str:
    return f"the time limit of {time_limit:g} s was spent {stage}"


def _missing_equipment(recipe: Recipe, kitchen: Kitchen) -> str | None:
    """A container, tool or appliance of the default kitchen that the recipe uses and the
    given kitchen lacks."""
    used = {node.label for unit in recipe.subgraph.units for node in (*unit.inputs, *unit.outputs)}
    absent = sorted(n for n in used if n in DEFAULT_KITCHEN and n not in kitchen)
    return ", ".join(absent) or None


@dataclass(frozen=True)
class MotionRequest:
    wanted: bool
    snapshots: Path | None
    kitchen: Kitchen
    deadline: float  # time.perf_counter() past which no further step is moved
    verbose: bool    # let pybullet's own messages through


def _finish(status: str, compiled: CompiledProblem, plan: Sequence[Subgoal], verdict: Verdict,
            judged: SenseReport, edits: tuple[dict, ...], motion: MotionRequest, report: dict, lap,
            reason: str | None = None) -> PlanReport:
    steps = _step_reports(compiled, plan, verdict, judged, edits)
    if status == FAILED and reason is None:
        reason = verdict.reason or "no valid plan"
    if motion.wanted and status != FAILED:
        # Imported here: pybullet and Pinocchio load only when motion is asked for.
        from hybridplan.motion import check_motion

        steps, motion_failure = check_motion(compiled, plan, steps, motion.kitchen,
                                             snapshots=motion.snapshots, deadline=motion.deadline,
                                             verbose=motion.verbose)
        lap("motion")
        if motion_failure:
            status, reason = FAILED, motion_failure
    return PlanReport(status=status, steps=steps, reason=reason, repairs=edits, **report)


def _step_reports(compiled: CompiledProblem, plan: Sequence[Subgoal], verdict: Verdict,
                  judged: SenseReport, edits: tuple[dict, ...]) -> tuple[StepReport, ...]:
    reports = []
    for index, subgoal in enumerate(plan):
        grounding = compiled.ground(subgoal)
        failing = verdict.failing_step
        valid = failing is None or index < failing
        unsatisfied = verdict.unsatisfied if index == failing else (
            () if valid else ("not reached: an earlier step failed",))
        touched = tuple(i for i, edit in enumerate(edits) if edit["step"] == index)
        objections = tuple(f"{f.kind}: {f.message}" for f in judged.findings if f.step == index)
        reports.append(StepReport(subgoal.to_dict(), str(grounding.action) if grounding.action else None,
                                  valid, unsatisfied, repairs=touched, sense=objections))
    return tuple(reports)

"""Benchmark: learning recipes from text, per converter backend.

Two sets:
- `web`: web recipes of ../shared/recipes-web/recipes.jsonl. The selection rule: the rows of
  its second half by file order (rows 343 to 684, which no rule of the rule-based converter
  was written on), sorted by the SHA-256 of their title, the first N (default 100). `--dev N`
  takes the same rule over the first half (rows 1 to 342), for development.
- `authored`: the 12 plain-text recipes of data/recipes-text/, each describing a project
  recipe; for them the learned structure's progress lines are compared with the project
  recipe's own (`domains.foon.progress`), ingredient by ingredient.
- `checked`: the 22 hand-checked web golds of data/recipes-checked/ (docs/pseudo.md): each
  row's text converted again and its derived subgoals scored against the gold with the
  proposer's own measure (`verify.metrics.score`, progress-line alignment), pooled: how
  near a cook's reading the converter's is, which is what pseudo-data teaches a proposer.

For each: accepted share, attempts per accepted recipe, seconds per recipe, refusals with
their reasons, and for every accepted recipe whether `plan_and_verify` plans it (verified
or repaired). Run from the checkout:

    python tests/benchmarks/bench_learn.py --backend rules --web 100 --json /tmp/learn-rules.json
"""

from __future__ import annotations

import argparse
import hashlib
import json
import statistics
import sys
import time
from collections import Counter
from difflib import SequenceMatcher
from pathlib import Path

import torch

from domains.cooking.recipes import get_recipe
from domains.foon.progress import compare_progress_lines, progress_lines
from hybridplan.checked import gold_recipes
from hybridplan.intake import read_recipe_texts
from hybridplan.learning import ACCEPTED, Learned, LearnOptions, learn_recipe
from hybridplan.pipeline import plan_and_verify
from hybridplan.pseudo import read_web_rows
from hybridplan.resolve import NameResolver
from learned.convert.backends import make_converter
from verify.metrics import score

ROOT = Path(__file__).resolve().parents[2]
WEB = ROOT.parent / "shared" / "recipes-web" / "recipes.jsonl"
AUTHORED = ROOT / "data" / "recipes-text"


def web_selection(count: int, development: bool = False) -> list:
    """The documented selection of web recipes (see the module's docstring); with
    `development`, the same rule over the first half (rows 1 to 342), which converters may
    be tuned on."""
    rows = read_recipe_texts(WEB)
    half = rows[:len(rows) // 2] if development else rows[len(rows) // 2:]
    return sorted(half, key=lambda r: hashlib.sha256(r.title.encode()).hexdigest())[:count]


def run_set(name: str, texts: list, backend: str, attempts: int, plan: bool) -> dict:
    converter = make_converter(backend)
    resolver = NameResolver()
    rows = []
    for index, text in enumerate(texts, start=1):
        start = time.perf_counter()
        learned = learn_recipe(text, converter, LearnOptions(attempts=attempts), resolver)
        seconds = time.perf_counter() - start
        row = {"title": text.title, "source": text.source, "status": learned.status,
               "reason": learned.reason, "attempts": len(learned.attempts), "seconds": round(seconds, 2)}
        if learned.recipe is not None and plan:
            report = plan_and_verify(learned.recipe, time_limit=60.0)
            row["plan"] = report.status
        if name == "authored":
            row["progress_line_success"] = authored_agreement(text.source, learned)
            row["gold_subgoals_in_order"] = subgoals_in_order(text.source, learned)
        rows.append(row)
        print(f"[{index}/{len(texts)}] {text.title[:50]:50s} {learned.status:8s} "
              f"{len(learned.attempts)} try {seconds:6.1f}s {row.get('plan', '')}", file=sys.stderr)
    return summarise(name, backend, rows)


def run_checked(backend: str, attempts: int) -> dict:
    """The converter's readings of the hand-checked rows against their golds, pooled."""
    converter, resolver, rows = make_converter(backend), NameResolver(), read_web_rows(WEB)
    pairs, accepted = [], 0
    for gold in gold_recipes():
        learned = learn_recipe(rows[gold.row - 1], converter, LearnOptions(attempts=attempts), resolver)
        accepted += learned.status == ACCEPTED
        pairs.append((learned.recipe.subgoals if learned.recipe is not None else (), gold.recipe.subgoals))
    result = score(pairs)
    return {"set": "checked", "backend": backend, "recipes": len(pairs), "accepted": accepted,
            "success": round(result.success_rate, 4), "subgoals": result.generated,
            "gold_subgoals": result.gold, "aligned": result.succeeded}


def authored_agreement(source: str, learned: Learned) -> float | None:
    """Progress-line success of the learned recipe against the project recipe it describes
    (the text file's stem names it); 0 when nothing was accepted."""
    recipe = get_recipe(Path(source).stem.replace("_", " "))
    if learned.recipe is None:
        return 0.0
    gold = progress_lines(recipe.subgraph)
    return compare_progress_lines(progress_lines(learned.recipe.subgraph), gold).rate


def subgoals_in_order(source: str, learned: Learned) -> float:
    """The share of the project recipe's own subgoals that the learned recipe's derived
    subgoals take in the same order (their longest common subsequence): a softer measure
    than progress lines, which also ask every state and place of every ingredient to match."""
    gold = get_recipe(Path(source).stem.replace("_", " ")).subgoals
    if learned.recipe is None:
        return 0.0
    blocks = SequenceMatcher(a=gold, b=learned.recipe.subgoals, autojunk=False).get_matching_blocks()
    return sum(b.size for b in blocks) / len(gold)


def summarise(name: str, backend: str, rows: list[dict]) -> dict:
    accepted = [r for r in rows if r["status"] == ACCEPTED]
    planned = [r for r in accepted if r.get("plan") in ("verified", "repaired")]
    summary = {
        "set": name, "backend": backend, "recipes": len(rows), "accepted": len(accepted),
        "accepted_share": round(len(accepted) / len(rows), 3) if rows else 0.0,
        "attempts_per_accepted": round(statistics.mean(r["attempts"] for r in accepted), 2)
        if accepted else None,
        "seconds_per_recipe_median": round(statistics.median(r["seconds"] for r in rows), 2)
        if rows else None,
        "planned_of_accepted": len(planned),
        "statuses": dict(Counter(r["status"] for r in rows)),
        "rows": rows,
    }
    if name == "authored":
        rates = [r["progress_line_success"] for r in rows if r["progress_line_success"] is not None]
        summary["progress_line_success_mean"] = round(statistics.mean(rates), 3) if rates else None
        summary["gold_subgoals_in_order_mean"] = round(statistics.mean(
            r["gold_subgoals_in_order"] for r in rows), 3) if rows else None
    return summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backend", default="rules")
    parser.add_argument("--web", type=int, default=100, help="web recipes to learn (0: none)")
    parser.add_argument("--dev", type=int, default=0,
                        help="development web recipes to learn (rows 1 to 342, same rule)")
    parser.add_argument("--authored", action=argparse.BooleanOptionalAction, default=True)
    parser.add_argument("--checked", action=argparse.BooleanOptionalAction, default=True,
                        help="score the readings of the 22 hand-checked web rows against their golds")
    parser.add_argument("--attempts", type=int, default=5)
    parser.add_argument("--no-plan", action="store_true", help="do not plan the accepted recipes")
    parser.add_argument("--json", type=Path, help="write the figures here")
    args = parser.parse_args()
    torch.set_num_threads(1)
    results = []
    if args.authored:
        texts = [t for path in sorted(AUTHORED.glob("*.txt")) for t in read_recipe_texts(path)]
        results.append(run_set("authored", texts, args.backend, args.attempts, not args.no_plan))
    if args.web:
        if not WEB.is_file():
            sys.exit(f"{WEB} is absent: the web set needs ../shared beside the checkout")
        results.append(run_set("web", web_selection(args.web), args.backend, args.attempts,
                               not args.no_plan))
    if args.checked and WEB.is_file():
        results.append(run_checked(args.backend, args.attempts))
    if args.dev:
        results.append(run_set("dev", web_selection(args.dev, development=True), args.backend,
                               args.attempts, not args.no_plan))
    for result in results:
        print(json.dumps({k: v for k, v in result.items() if k != "rows"}))
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()

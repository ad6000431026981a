"""`hybridplan plan RECIPE --ingredient NAME ...`: propose, validate, repair and report one plan."""

from __future__ import annotations

import argparse

from hybridplan.commands.common import add_request_options, checked_ingredients


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan plan` to its parser."""
    p.description = __doc__
    add_request_options(p)
    p.add_argument("--format", choices=("text", "md", "json"), default="text",
                   help="text for a terminal, md for Markdown, json for a PlanReport (default text)")
    p.add_argument("--motion", action=argparse.BooleanOptionalAction, default=False,
                   help="also check every step's motion on the simulated UR5e (slower)")
    p.add_argument("--no-repair", action="store_true", help="report the proposal's verdict without repairing")
    p.add_argument("--planner-seconds", type=float, default=0.0,
                   help="let repair call Fast Downward for up to this long (default 0: off; it takes 5-50 s)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    ingredients = checked_ingredients(args, args.planner_seconds)
    import torch

    from hybridplan.pipeline import plan_and_verify

    torch.set_num_threads(1)
    report = plan_and_verify(args.recipe, ingredients, beams=args.beams, repair=not args.no_repair,
                             motion=args.motion, time_limit=args.time_limit,
                             planner_seconds=args.planner_seconds, verbose=args.verbose)
    if args.format == "json":
        print(report.to_json())
    elif args.format == "md":
        print(report.to_markdown())
    else:
        print(_text(report))
    return 0 if report.ok else 1


def _text(report) -> str:
    lines = [f"{report.recipe}: {report.status}" + (f" ({report.reason})" if report.reason else "")]
    for kind, match in report.resolved.items():
        lines.append(f"  {kind}: {match}")
    for index, step in enumerate(report.steps):
        s = step.subgoal
        mark = "ok " if step.valid else "BAD"
        motion = "" if step.motion is None else ("  motion ok" if step.motion["feasible"]
                                                 else f"  motion: {step.motion['reason']}")
        lines.append(f"  {index:2d} {mark} ({'+'.join(s['actions'])}, {s['object']}, {s['relation']}, "
                     f"{s['target']}){motion}")
    for edit in report.repairs:
        lines.append(f"  repair: {edit['kind']} at {edit['step']}: {edit['subgoal']} ({edit['reason']})")
    lines.append("  timings: " + ", ".join(f"{k} {v:.2f}s" for k, v in report.timings.items()))
    return "\n".join(lines)

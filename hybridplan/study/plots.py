"""A study's figures, PNG and SVG, with matplotlib's Agg backend (no display needed):

- success_vs_horizon: the share of sound plans by meal size, per approach;
- time_vs_horizon: seconds against the gold plan's length, both on log scales, each
  approach's fitted growth exponent in its legend; cases out of time marked at the limit;
- length_vs_gold: a valid plan's length against the gold plan's, every workload;
- per_recipe: the per-recipe table as a figure.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from hybridplan.study.approaches import TIME_LIMIT
from hybridplan.study.summary import finished, growth, ordered, per_recipe, sound
from hybridplan.study.workloads import HORIZON, RECIPES

FORMATS = ("png", "svg")
MARKERS = {"hybrid": "o", "proposer": "s", "fd-lama": "^", "fd-ff": "v", "pyperplan": "D", "lpg": "P"}
CELL_COLOURS = {"sound": "#b7e1b0", "out of time": "#f4c7a1", "no plan": "#f1a3a3", "invalid": "#f1a3a3",
                "error": "#d9d9d9"}


def plot_all(rows: Sequence[dict], folder: Path, time_limit: float) -> list[str]:
    """Every figure the rows allow, written into `folder`; their file names."""
    import matplotlib

    matplotlib.use("Agg")
    names = []
    approaches = ordered([r["approach"] for r in rows], list(MARKERS))
    horizon = [r for r in rows if r["workload"] == HORIZON]
    if horizon:
        names += _save(_success(horizon, approaches), folder, "success_vs_horizon")
        names += _save(_time(horizon, approaches, time_limit), folder, "time_vs_horizon")
    if any(r["valid"] for r in rows):
        names += _save(_lengths(rows, approaches), folder, "length_vs_gold")
    recipes = [r for r in rows if r["workload"] == RECIPES]
    if recipes:
        names += _save(_table(recipes, approaches), folder, "per_recipe")
    return names


def _save(figure, folder: Path, stem: str) -> list[str]:
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    names = []
    for fmt in FORMATS:
        # Written beside, then renamed: a reader never sees half a figure.
        tmp = folder / f".{stem}.tmp.{fmt}"
        figure.savefig(tmp, format=fmt, dpi=110, bbox_inches="tight")
        tmp.replace(folder / f"{stem}.{fmt}")
        names.append(f"{stem}.{fmt}")
    plt.close(figure)
    return names


def _success(rows: Sequence[dict], approaches: Sequence[str]):
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots(figsize=(6, 4))
    sizes = sorted({r["size"] for r in rows})
    for a in approaches:
        share = []
        for size in sizes:
            cell = [r for r in rows if r["approach"] == a and r["size"] == size]
            share.append(sum(map(sound, cell)) / len(cell) if cell else float("nan"))
        if any(r["approach"] == a for r in rows):
            ax.plot(sizes, share, marker=MARKERS.get(a, "o"), label=a)
    ax.set_xscale("log", base=2)
    ax.set_xticks(sizes, [str(s) for s in sizes])
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("meal size (gold steps asked for)")
    ax.set_ylabel("share of sound plans")
    ax.set_title("Success against horizon")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return figure


def _time(rows: Sequence[dict], approaches: Sequence[str], time_limit: float):
    import matplotlib.pyplot as plt
    import numpy as np

    figure, ax = plt.subplots(figsize=(6, 4))
    for a in approaches:
        done = [r for r in rows if r["approach"] == a and finished(r) and r["seconds"] > 0]
        # Run and out of time; rows not run (out of time on a smaller size) and errors
        # (pyperplan refusing the problem) are no timing, and study.md counts them.
        late = [r for r in rows if r["approach"] == a and r["reason"] == TIME_LIMIT and r["seconds"]]
        if not done and not late:
            continue
        fit = growth(rows, a)
        label = f"{a} (b = {fit[0]:.2f})" if fit else f"{a} (b: n/a)"
        colour = None
        if done:
            line = ax.scatter([r["gold_steps"] for r in done], [r["seconds"] for r in done],
                              marker=MARKERS.get(a, "o"), s=18, label=label)
            colour = line.get_facecolor()[0]
        if fit and done:
            xs = np.array(sorted({r["gold_steps"] for r in done}), dtype=float)
            logs = np.log([r["gold_steps"] for r in done]), np.log([r["seconds"] for r in done])
            intercept = float(np.mean(logs[1]) - fit[0] * np.mean(logs[0]))
            ax.plot(xs, np.exp(intercept) * xs ** fit[0], color=colour, linewidth=1)
        if late:
            ax.scatter([r["gold_steps"] for r in late], [time_limit] * len(late), marker="x",
                       color=colour, s=18, label=None if done else f"{a} (out of time)")
    ax.axhline(time_limit, color="grey", linestyle="--", linewidth=0.8)
    ax.text(ax.get_xlim()[0], time_limit, f" time limit {time_limit:g} s", va="bottom", fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    _plain_ticks(ax, sorted({r["size"] for r in rows}))
    ax.set_xlabel("gold plan length (steps)")
    ax.set_ylabel("seconds")
    ax.set_title("Time against horizon (x: out of time)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    return figure


def _plain_ticks(ax, values: Sequence[int]) -> None:
    """Ticks at `values`, written plainly (a log axis would write 2 x 10^1)."""
    from matplotlib.ticker import NullFormatter

    ax.set_xticks(values, [str(v) for v in values])
    ax.xaxis.set_minor_formatter(NullFormatter())


def _lengths(rows: Sequence[dict], approaches: Sequence[str]):
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots(figsize=(5, 5))
    top = max(max(r["steps"], r["gold_steps"]) for r in rows if r["valid"])
    for a in approaches:
        valid = [r for r in rows if r["approach"] == a and r["valid"]]
        if valid:
            ax.scatter([r["gold_steps"] for r in valid], [r["steps"] for r in valid], s=14,
                       marker=MARKERS.get(a, "o"), label=a, alpha=0.7)
    ax.plot([0, top], [0, top], color="grey", linewidth=0.8, linestyle="--")
    ax.set_xlabel("gold plan length")
    ax.set_ylabel("plan length (valid plans)")
    ax.set_title("Plan length against gold")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return figure


def _table(rows: Sequence[dict], approaches: Sequence[str]):
    import matplotlib.pyplot as plt

    present = [a for a in approaches if any(r["approach"] == a for r in rows)]
    cells = per_recipe(rows, present)
    figure, ax = plt.subplots(figsize=(1.6 + 1.3 * len(present), 0.6 + 0.24 * len(cells)))
    ax.axis("off")
    colours = [["white", "white"] + [CELL_COLOURS.get(c, "#fff3b0") if c else "white" for c in line[2:]]
               for line in cells]
    table = ax.table(cellText=cells, cellColours=colours, colLabels=["recipe", "gold", *present],
                     loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(7)
    table.auto_set_column_width(list(range(len(present) + 2)))
    ax.set_title("Per recipe: sound, valid with sense findings, invalid, out of time, error", fontsize=8)
    return figure

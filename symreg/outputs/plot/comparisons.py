"""Methods compared: regret, worst-case and mean cost side by side, with what each method
did not achieve marked under its name."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Optional

from symreg.errors import SymregError
from symreg.outputs.report import count_text, failures_cell, sampled
from symreg.outputs.plot.drawing import DPI, save_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

COMPARISON_SIZE = (9.0, 5.0)

METRICS = (("regret", "regret", "#d62728"), ("worst_case_cost", "worst-case cost", "#4d4d4d"),
           ("mean_cost", "mean cost", "#1f77b4"))


def plot_comparison(rows, path: str | os.PathLike, **options) -> Path:
    """``comparison_figure`` written to ``path`` (PNG)."""
    return save_atomic(comparison_figure(rows, **options), path)


def comparison_figure(rows, *, title: Optional[str] = None,
                      figsize: tuple[float, float] = COMPARISON_SIZE, dpi: int = DPI) -> "Figure":
    """Grouped bars of regret, worst-case cost and mean cost per method.

    ``rows``: what ``symreg.api.compare`` returns (or their ``to_json()`` dicts, and
    ``{"method": M, "finished": False}`` for one a limit stopped). A method without a
    strategy, whose strategy fails somewhere, or that did not finish is marked under its name,
    and so is a claimed regret (Algorithm 1's eq. 19) that differs from the exactly evaluated
    one, explained under the chart. The title says where mean costs are over a sample.
    """
    from matplotlib.figure import Figure

    data = [r.to_json() if hasattr(r, "to_json") else dict(r) for r in rows]
    if not data:
        raise SymregError("nothing to plot: no methods compared")
    world = next((r.solution.world if hasattr(r, "solution") else r.get("world") for r in rows),
                 None)

    fig = Figure(figsize=figsize, dpi=dpi)
    ax = fig.add_axes((0.1, 0.17, 0.88, 0.7))   # room for 5-digit costs and the label
    width = 0.8 / len(METRICS)
    top = max([d[k] for d in data for k, _, _ in METRICS
               if isinstance(d.get(k), (int, float))] or [1])
    for j, (key, label, colour) in enumerate(METRICS):
        for i, d in enumerate(data):
            x = i + (j - (len(METRICS) - 1) / 2) * width
            value = d.get(key)
            if isinstance(value, (int, float)):
                ax.bar(x, value, width * 0.92, color=colour, label=label if i == 0 else None)
                text = f"{value:g}" if isinstance(value, float) else str(value)
                ax.text(x, value + top * 0.01, text, ha="center", va="bottom", fontsize=9)
            else:
                ax.text(x, top * 0.02, "n/a", ha="center", va="bottom", fontsize=8,
                        color="#777777", rotation=90)
    ticks, claims = [], False
    for d in data:
        name = d["method"]
        if d.get("finished") is False:
            name += "\n(did not finish)"
        elif d.get("regret") is None:
            name += "\n(no guarantee)"
        elif d.get("failures"):
            name += f"\n(fails {failures_cell(d)})"
        if d.get("claimed_regret") is not None and d["claimed_regret"] != d.get("regret"):
            name += f"\n(claims regret {d['claimed_regret']})"
            claims = True
        ticks.append(name)
    ax.set_xticks(range(len(data)), ticks, fontsize=10)
    ax.set_ylim(0, top * 1.15)
    ax.set_ylabel("cost")
    ax.spines[["top", "right"]].set_visible(False)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=len(METRICS),
              frameon=False, fontsize=9)
    n = next((d.get("environments") for d in data if d.get("environments")), None)
    methods, sample = sampled(data)
    if sample:
        which = "" if len(methods) == len(data) else f" of {', '.join(methods)}"
        over = f" (mean costs{which} over {sample})"
    elif n:
        over = f" (costs over {count_text(n)} environment{'' if n == 1 else 's'})"
    else:
        over = ""
    title = title or f"{world or 'the world'}: methods compared{over}"
    fig.suptitle("\n".join(textwrap.wrap(title, 90)), fontsize=12, fontweight="bold", y=0.96)
    if claims:
        note = ("claims regret: the value Algorithm 1 reports for its strategy (the paper's eq. "
                "19); it need not be the strategy's regret, which the bars give exactly, and a "
                "negative one is no regret at all (every regret is at least 0)")
        fig.text(0.5, 0.895, "\n".join(textwrap.wrap(note, 120)), fontsize=8, ha="center",
                 va="center", color="#555555")
    return fig

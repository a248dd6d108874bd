"""A benchmark's seconds against doors: one line per configuration, the runs that hit their
time limit as open markers at it."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Optional

from symreg.words import plural
from symreg.outputs.plot.drawing import save_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

BENCH_SIZE = (8.5, 5.5)


def plot_bench(summary: list[dict], path: str | os.PathLike, **options) -> Path:
    """``bench_figure`` written to ``path`` (PNG)."""
    return save_atomic(bench_figure(summary, **options), path)


def bench_figure(summary: list[dict], *, title: Optional[str] = None,
                 figsize: tuple[float, float] = BENCH_SIZE, dpi: int = 120) -> "Figure":
    """Median seconds against doors (log scales), from ``symreg.bench.summarize(rows)``: one
    line per family, size, engine and backend measured at several door counts, and one line per
    engine through the sizes measured at a single door count each (``--paired`` runs), each
    point labelled with its size. A configuration whose median run did not finish is an open
    marker at its time limit."""
    from matplotlib import rcParams
    from matplotlib.figure import Figure

    by_size: dict[tuple, list[dict]] = {}
    for s in summary:
        by_size.setdefault((s["family"], s["engine"], s["backend"], s["method"], s["size"]),
                           []).append(s)
    series: dict[tuple, list[dict]] = {}   # (family, engine, backend, method, size or None)
    for key, points in by_size.items():
        series.setdefault(key if len(points) > 1 else key[:4] + (None,), []).extend(points)
    fig = Figure(figsize=figsize, dpi=dpi)
    ax = fig.add_subplot()
    styles = {"explicit": ("s", "--"), "symbolic": ("o", "-")}
    colors = rcParams["axes.prop_cycle"].by_key()["color"]
    sizes = sorted({k[4] for k in series if k[4] is not None})
    methods = {k[3] for k in series}
    for key in sorted(series, key=lambda k: (k[1], k[2], k[3], k[4] is None, k[4] or 0)):
        family, engine, backend, method, size = key
        points = sorted(series[key], key=lambda s: (s["doors"], s["size"]))
        marker, line = styles.get(engine, ("^", ":"))
        color = (colors[sizes.index(size) % len(colors)] if size is not None
                 else "black" if engine == "symbolic" else "grey")
        where = (_size_name(family, size) if size is not None
                 else f"{family}, size growing with doors")
        label = (f"{engine}{'/' + backend if backend != '-' else ''}"
                 f"{' ' + method if len(methods) > 1 else ''}, {where}")
        done = [s for s in points if not math.isinf(s["median_seconds"])]
        if done:
            ax.plot([s["doors"] for s in done], [s["median_seconds"] for s in done],
                    marker=marker, linestyle=line, color=color, label=label)
        lost = [s for s in points if math.isinf(s["median_seconds"]) and s["timeout"]]
        if lost:
            ax.plot([s["doors"] for s in lost], [s["timeout"] for s in lost], marker=marker,
                    linestyle="none", color=color, markerfacecolor="none", markersize=10,
                    label=None if done else label + " (did not finish)")
        if size is None:
            for s in points:
                y = s["median_seconds"] if not math.isinf(s["median_seconds"]) else s["timeout"]
                if y:
                    ax.annotate(_size_name(family, s["size"]), (s["doors"], y),
                                textcoords="offset points", xytext=(4, -11), fontsize="x-small")
    doors = [s["doors"] for s in summary if s["doors"] > 0]
    if doors and max(doors) > 20 * min(doors):
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("unknown doors")
    ax.set_ylabel("seconds (median over seeds)")
    ax.set_title(title or "symreg: exact minimum regret, seconds against doors")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    fig.text(0.01, 0.01, "open markers: the median run hit the time limit (drawn at the limit)",
             fontsize="x-small")
    fig.tight_layout()
    return fig


def _size_name(family: str, size) -> str:
    return (f"{size}x{size}" if family == "city" else str(size) if family == "movingai"
            else plural(size, "room"))

"""What a map import built: its regions in colours of their own, its doorways marked as unknown
doors or known passages."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Optional

from symreg.words import plural
from symreg.outputs.plot.drawing import CLOSED_C, DPI, RUN_SIZE, UNKNOWN_C, crop, save_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

LEGIBLE = 60   # at most this many names of each kind (regions, doors) on a decomposition plot
REGION_COLOURS = ("#a6cee3", "#b2df8a", "#fb9a99", "#fdbf6f", "#cab2d6", "#ffff99", "#8dd3c7",
                  "#bebada", "#80b1d3", "#fccde5", "#d9d9d9", "#ccebc5")


def plot_decomposition(dec, path: str | os.PathLike, **options) -> Path:
    """``decomposition_figure`` written to ``path`` (PNG)."""
    return save_atomic(decomposition_figure(dec, **options), path)


def decomposition_figure(dec, *, title: Optional[str] = None,
                         doors: Optional[Mapping[int, str]] = None,
                         figsize: tuple[float, float] = RUN_SIZE, dpi: int = DPI) -> "Figure":
    """What a map import built (a ``grid.Decomposition``): walls dark, each region in a colour
    of its own (neighbours differ), the cells of each doorway darker, and a marker on each
    doorway: a red square where it is an unknown door, grey where it is known. Region names
    and door names (``doors``: doorway index -> door name; by default the doorways' own names)
    are written where there are at most ``LEGIBLE`` of them, and a name that would cover one
    written before it is left out (the larger regions' first, then the doors')."""
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    grid = dec.grid
    colour_of = _region_colours(dec)
    image = [[(0.3, 0.3, 0.3)] * grid.width for _ in range(grid.height)]
    for i, area in enumerate(dec.areas):
        rgb = _rgb(colour_of[i])
        for r, c in area.cells:
            image[r][c] = rgb
    for cells in dec.doorway_cells:
        for r, c in cells:
            image[r][c] = tuple(0.6 * v for v in image[r][c])
    fig = Figure(figsize=figsize, dpi=dpi)
    ax = fig.add_axes((0.03, 0.08, 0.94, 0.82))
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.imshow(image, extent=(-0.5, grid.width - 0.5, grid.height - 0.5, -0.5),
              interpolation="nearest")
    size = max(grid.width, grid.height)
    names = []
    for area in sorted(dec.areas, key=lambda a: -len(a.cells)) if len(dec.areas) <= LEGIBLE \
            else ():
        r, c = area.anchor
        names.append(ax.text(c, r, area.name, fontsize=7, ha="center", va="center", zorder=4,
                             bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none",
                                       alpha=0.75)))
    unknown = doors if doors is not None else dict(enumerate(dec.doorway_names))
    legible = dec.doorways <= LEGIBLE
    for k, cells in enumerate(dec.doorway_cells):
        r, c = _middle(cells)
        door = unknown.get(k)
        ax.plot(c, r, marker="s", markersize=6, zorder=5, markeredgecolor="white",
                color=CLOSED_C if door else UNKNOWN_C)
        if legible:
            names.append(ax.annotate(
                door or dec.doorway_names[k], (c, r), textcoords="offset points",
                xytext=(4, 4), fontsize=7, zorder=6, color="#7f0000" if door else "#333333",
                bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8)))
    crop(ax, (x for a in dec.areas for x in a.cells), grid.width, grid.height)
    _drop_overlaps(fig, names)
    kinds = [a.kind for a in dec.areas]
    counts = ", ".join(plural(kinds.count(k), k) for k in ("room", "corridor", "doorway")
                       if k in kinds)
    title = title or (f"{grid.name}: {plural(len(dec.areas), 'region')} ({counts or 'none'}), "
                      f"{plural(dec.doorways, 'doorway')}")
    fig.suptitle("\n".join(textwrap.wrap(title, 80)), fontsize=12, fontweight="bold", y=0.97)
    fig.legend(handles=[Line2D([], [], ls="none", marker="s", color=CLOSED_C,
                               label="doorway: an unknown door"),
                        Line2D([], [], ls="none", marker="s", color=UNKNOWN_C,
                               label="doorway: a known passage")],
               loc="lower center", ncol=2, fontsize=9, frameon=False,
               bbox_to_anchor=(0.5, 0.01 if size else 0))
    return fig


def _drop_overlaps(fig, texts) -> None:
    """Remove each text whose box (its background included) overlaps one kept before it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()                 # (the boxes are laid out as the texts are drawn)
    kept = []
    for text in texts:
        box = text.get_bbox_patch().get_window_extent(canvas.get_renderer())
        if any(box.overlaps(other) for other in kept):
            text.remove()
        else:
            kept.append(box)


def _region_colours(dec) -> list[str]:
    """A colour per region, greedily different from its neighbours' (over passages)."""
    neighbours: dict[int, set[int]] = {}
    for p in dec.passages:
        neighbours.setdefault(p.a, set()).add(p.b)
        neighbours.setdefault(p.b, set()).add(p.a)
    colours: list[str] = []
    for i in range(len(dec.areas)):
        taken = {colours[j] for j in neighbours.get(i, ()) if j < i}
        free = [c for c in REGION_COLOURS if c not in taken] or list(REGION_COLOURS)
        colours.append(free[i % len(free)])
    return colours


def _rgb(colour: str) -> tuple[float, float, float]:
    return tuple(int(colour[k:k + 2], 16) / 255 for k in (1, 3, 5))


def _middle(cells) -> tuple[int, int]:
    """The cell of ``cells`` nearest their centroid."""
    cells = list(cells)
    cr = sum(r for r, _ in cells) / len(cells)
    cc = sum(c for _, c in cells) / len(cells)
    return min(cells, key=lambda x: ((x[0] - cr) ** 2 + (x[1] - cc) ** 2, x))

"""What the figures share: their size and resolution, the map's colours, where a world's
regions sit and how its passages run (the strategy page draws them so too), the frame on a
map's known area, and the atomic PNG writer every ``plot_*`` ends with."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Iterable

from symreg.model import World
from symreg.runtime.files import atomic_output

RUN_SIZE = (9.0, 9.0)         # inches; at DPI this is the PNG's size in pixels
DPI = 100

# Fill colours by region kind (the paper's Fig. 2 palette), matched on the name's prefix.
KIND_COLOURS = (("river", "#9ecae1"), ("bridge", "#4d4d4d"), ("square", "#d9d9d9"),
                ("park", "#a1d99b"), ("building", "#c9a27e"), ("base", "#ffe066"))
DEFAULT_FILL = "#eeeeee"
KNOWN, OPEN_C, CLOSED_C, UNKNOWN_C = "#4d4d4d", "#2ca02c", "#d62728", "#9e9e9e"
STOP_C = "#8e0000"
PATH_C = "#1f4e9c"


def leg(pos, backdrop, u: str, v: str) -> list[tuple[float, float]]:
    """The points of a move from u to v: through the cells of ``backdrop`` (a map whose
    regions are the world's) when given, else straight."""
    a, b = pos[u], pos[v]
    if backdrop is not None:
        cells = backdrop.route(u, v, (round(a[1]), round(a[0])), (round(b[1]), round(b[0])))
        return [(c, r) for r, c in cells]
    return [a, b]


def crossing(pos, backdrop, u: str, v: str) -> tuple[float, float]:
    """Where a move from u to v leaves u: the doorway on the map, else the midpoint."""
    points = leg(pos, backdrop, u, v)
    if backdrop is not None:
        cells = backdrop.cells[v]
        k = next(i for i, (x, y) in enumerate(points) if (round(y), round(x)) in cells)
        if k > 0:
            (x0, y0), (x1, y1) = points[k - 1], points[k]
            return ((x0 + x1) / 2, (y0 + y1) / 2)
    a, b = points[0], points[-1]
    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def passages(world: World):
    """(edge, its opposite or None): one entry per pair of opposite edges with the same gate
    and cost (drawn as one line), one per other edge (an arrow)."""
    drawn = set()
    for e in world.edges:
        if e in drawn or e.source == e.target:
            continue
        back = next((f for f in world.out_edges[e.target] if f.target == e.source
                     and f.cost == e.cost and f.door == e.door and f not in drawn
                     and world.gates.get(f, (None,))[0] == world.gates.get(e, (None,))[0]), None)
        drawn.add(e)
        if back is not None:
            drawn.add(back)
        yield e, back


def layout(world: World) -> dict[str, tuple[float, float]]:
    """Region name -> drawing position: ``at`` coordinates where given, else a layout."""
    fixed = {r.name: (float(r.at[0]), float(r.at[1])) for r in world.regions if r.at is not None}
    if len(fixed) == len(world.regions):
        return fixed
    try:
        import networkx as nx
    except ImportError:
        return _circle_layout(world, fixed)
    graph = nx.Graph()
    graph.add_nodes_from(world.region_names)
    graph.add_edges_from((e.source, e.target) for e in world.edges if e.source != e.target)
    for p in world.patterns:
        for option in p.options:
            graph.add_edges_from((p.region, t) for t in option if t != p.region)
    if fixed:
        scale = max(extent(fixed.values()), 1.0)
        pos = nx.spring_layout(graph, pos=dict(fixed), fixed=list(fixed), seed=0,
                               k=scale / math.sqrt(len(world.regions)))
    else:
        pos = nx.spring_layout(graph, seed=0)
    return {name: (float(p[0]), float(p[1])) for name, p in pos.items()}


def _circle_layout(world: World, fixed: dict) -> dict[str, tuple[float, float]]:
    # Depth-first from the start, so that neighbours tend to sit side by side on the circle.
    order, todo = [], [world.start]
    while todo:
        x = todo.pop()
        if x not in order:
            order.append(x)
            todo.extend(reversed([e.target for e in world.out_edges[x]]))
    order += [n for n in world.region_names if n not in order]
    missing = [n for n in order if n not in fixed]
    if fixed:
        xs = [p[0] for p in fixed.values()]
        ys = [p[1] for p in fixed.values()]
        cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        radius = max(extent(fixed.values()), 1.0) * 0.75 + 1.0
    else:
        cx = cy = 0.0
        radius = 1.0
    pos = dict(fixed)
    for i, name in enumerate(missing):
        angle = math.pi / 2 - 2 * math.pi * i / len(missing)
        pos[name] = (cx + radius * math.cos(angle), cy + radius * math.sin(angle))
    return pos


def extent(points: Iterable[tuple[float, float]]) -> float:
    """The longer side of the points' bounding box: the scale of a drawing's margins."""
    pts = list(points)
    return max(max(p[0] for p in pts) - min(p[0] for p in pts),
               max(p[1] for p in pts) - min(p[1] for p in pts))


def known_area(cells: Iterable[tuple[int, int]], width: int,
               height: int) -> tuple[float, float, float, float]:
    """(left, right, top, bottom) of the bounding box of ``cells`` with a margin of 3 % of the
    map, within the map: a SLAM map is mostly unknown around a small known area."""
    cells = list(cells) or [(0, 0), (height - 1, width - 1)]
    rows, cols = [r for r, _ in cells], [c for _, c in cells]
    margin = 0.03 * max(width, height)
    return (max(-0.5, min(cols) - margin), min(width - 0.5, max(cols) + margin),
            max(-0.5, min(rows) - margin), min(height - 0.5, max(rows) + margin))


def crop(ax, cells: Iterable[tuple[int, int]], width: int, height: int) -> None:
    """Frame ``ax`` (rows downwards) on the ``known_area`` of ``cells``."""
    left, right, top, bottom = known_area(cells, width, height)
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)


def save_atomic(fig, path: str | os.PathLike) -> Path:
    """Render ``fig`` as PNG; the target is replaced only once the PNG is complete."""
    with atomic_output(path) as out:
        fig.savefig(out, format="png", dpi=fig.dpi)
    return Path(path)

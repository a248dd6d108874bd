"""Pictures: a run drawn over its map (in the spirit of the paper's Fig. 3), methods compared,
a benchmark's seconds against doors. Each ``*_figure`` function returns the figure (a notebook
shows it, a caller may change it); each ``plot_*`` writes it as a PNG.

Headless by construction: the figures are ``matplotlib.figure.Figure`` objects rendered by the
Agg canvas; pyplot is never imported, so no display is needed and the caller's matplotlib
backend is left alone. Every PNG is written atomically: rendered into a temporary file in the
target's directory, then moved over the target with ``os.replace``; on any failure the
temporary file is removed and the target is untouched.
"""

from __future__ import annotations

import math
import os
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Mapping, Optional, Sequence

from symreg.errors import SymregError
from symreg.runtime.files import atomic_output
from symreg.model import World
from symreg.result import Run
from symreg.outputs.report import count_text, failures_cell, sampled
from symreg.words import plural

if TYPE_CHECKING:
    from matplotlib.figure import Figure

RUN_SIZE = (9.0, 9.0)         # inches; at DPI this is the PNG's size in pixels
COMPARISON_SIZE = (9.0, 5.0)
DPI = 100

# Fill colours by region kind (the paper's Fig. 2 palette), matched on the name's prefix.
KIND_COLOURS = (("river", "#9ecae1"), ("bridge", "#4d4d4d"), ("square", "#d9d9d9"),
                ("park", "#a1d99b"), ("building", "#c9a27e"), ("base", "#ffe066"))
DEFAULT_FILL = "#eeeeee"
KNOWN, OPEN_C, CLOSED_C, UNKNOWN_C = "#4d4d4d", "#2ca02c", "#d62728", "#9e9e9e"
STOP_C = "#8e0000"
PATH_C = "#1f4e9c"


# ----- the map of one run -----------------------------------------------------------------------

LARGE = 40   # beyond this many regions: no names, costs or step numbers, only what the run touched
DOOR_NAMES = 24   # doors named on a run's plot: all of them up to this many, else those it saw


@dataclass
class _Scene:
    """What every drawing step of ``plot_run`` needs."""

    world: World
    run: Run
    values: tuple[int, ...]     # the environment's fact values
    knows: frozenset[int]       # facts known at the end of the run
    pos: dict[str, tuple[float, float]]
    half: float                 # half the side of a region's box (small worlds)
    large: bool                 # dots instead of named boxes, no costs, no step numbers
    backdrop: object = None     # a movingai.Backdrop
    mapped: bool = False        # the backdrop's cells are the world's regions

    @property
    def named(self) -> frozenset[str]:
        """The doors whose names are written on a map or a large world (a small one has no room
        between its boxes): every one where they are few, else the ones the run saw where those
        are, else none (they would not be legible)."""
        doors = [i for i, f in enumerate(self.world.facts) if f.kind == "door" and self.large]
        if len(doors) > DOOR_NAMES:
            doors = [i for i in doors if i in self.knows]
        return frozenset(self.world.facts[i].name for i in doors) \
            if len(doors) <= DOOR_NAMES else frozenset()

    def leg(self, u: str, v: str) -> list[tuple[float, float]]:
        return leg(self.pos, self.backdrop if self.mapped else None, u, v)

    def crossing(self, u: str, v: str) -> tuple[float, float]:
        return crossing(self.pos, self.backdrop if self.mapped else None, u, v)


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


def plot_run(world: World, run: Run, path: str | os.PathLike, known=None, **options) -> Path:
    """``run_figure`` written to ``path`` (PNG)."""
    return save_atomic(run_figure(world, run, known, **options), path)


def run_figure(world: World, run: Run, known=None, *,
               actual: Optional[Sequence[int]] = None, method: Optional[str] = None,
               subtitle: Optional[str] = None, backdrop=None,
               figsize: tuple[float, float] = RUN_SIZE, dpi: int = DPI) -> "Figure":
    """``run`` drawn over the map of ``world``.

    Regions sit at their ``at`` coordinates (else a spring layout when networkx is importable,
    else a circle); passages are lines (two-way) or arrows (one-way), known ones solid grey.
    Gated passages (doors, successor patterns) are green when open and red when closed in the
    actual environment, and dashed grey when the robot still did not know them at the end of the
    run. The trajectory is drawn on top. Up to ``LARGE`` regions, regions are named boxes,
    passages carry their costs and the trajectory its step numbers; beyond, regions are dots,
    and only the trajectory, the doors it revealed, the start, the end and the labelled regions
    stand out. ``backdrop`` (a ``movingai.Backdrop``: a grid map whose cells are the regions'
    coordinates, as ``symreg import movingai`` writes them) is drawn underneath, rows downwards,
    with the regions as dots; when its decomposition is the world's, moves follow the cells,
    doors sit on their doorways and the regions the run visited are shaded.

    ``known``: the facts the robot knows at the end: a knowledge tuple (one entry per fact of
    ``world.facts``, None when unknown), or an iterable of fact names; by default, every fact
    revealed at a region of the path. ``actual``: the environment's fact values, by default those
    the run carries (``symreg.api`` runs do), else those of the named environment
    ``run.environment``. ``method`` (e.g. "exact") is named in the subtitle, which by default
    lists the path; ``subtitle`` replaces it.
    """
    from matplotlib.figure import Figure

    pos = layout(world)
    large = len(world.regions) > LARGE or backdrop is not None
    scene = _Scene(world, run, _actual_values(world, run, actual), _known_facts(world, run, known),
                   pos, 0.0 if large else (0.3 if _gridded(world) else 0.22) * _spacing(pos),
                   large, backdrop, backdrop is not None and set(world.region_names) <= set(
                       backdrop.cells))
    fig = Figure(figsize=figsize, dpi=dpi)
    ax = fig.add_axes((0.03, 0.1, 0.94, 0.78))
    ax.set_aspect("equal")
    ax.axis("off")
    if backdrop is not None:
        _draw_map(ax, scene)
    _draw_passages(ax, scene)
    _draw_regions(ax, scene)
    _draw_trajectory(ax, scene)
    _draw_ends(ax, scene)
    _frame(ax, scene)
    _titles(fig, scene, method, subtitle)
    _legend(fig, scene)
    return fig


def _gridded(world: World) -> bool:
    return all(r.at is not None for r in world.regions)


def _draw_map(ax, scene: _Scene) -> None:
    """The map's cells, row 0 at the top: walls grey, free cells white, the cells of the
    regions the run visited pale blue."""
    from matplotlib.colors import ListedColormap

    grid = scene.backdrop.grid
    shade = [[0 if grid.free((r, c)) else 1 for c in range(grid.width)]
             for r in range(grid.height)]
    if scene.mapped:
        for name in set(scene.run.path):
            for r, c in scene.backdrop.cells[name]:
                shade[r][c] = 2
    ax.imshow(shade, cmap=ListedColormap(["#ffffff", "#b8b8b8", "#dce8f7"]), vmin=0, vmax=2,
              extent=(-0.5, grid.width - 0.5, grid.height - 0.5, -0.5), interpolation="nearest",
              zorder=0)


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


def _draw_passages(ax, scene: _Scene) -> None:
    from matplotlib.collections import LineCollection
    from matplotlib.patches import FancyArrowPatch

    world, pos, half, named = scene.world, scene.pos, scene.half, scene.named
    faint: dict[tuple, list] = {}     # style -> segments (large worlds: one collection each)
    marked: set[str] = set()          # doors already marked (and named) once
    for e, back in passages(world):
        gate = world.gates.get(e)
        a, b = pos[e.source], pos[e.target]
        if gate is None:
            colour, style, width = KNOWN, "-", 1.6
        elif gate[0] not in scene.knows:
            colour, style, width = UNKNOWN_C, (0, (4, 3)), 1.6
        else:
            exists = world.exists(e, scene.values) or (
                back is not None and world.exists(back, scene.values))
            colour, style, width = (OPEN_C if exists else CLOSED_C), "-", 3.0
        mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        closed = colour == CLOSED_C
        if scene.backdrop is not None:    # the map shows the passages: mark the doors only
            if gate is not None and (e.door or e.source) not in marked:
                marked.add(e.door or e.source)
                x, y = scene.crossing(e.source, e.target)
                seen = colour != UNKNOWN_C
                ax.plot(x, y, marker="x" if closed else "s", markersize=8 if seen else 5,
                        markeredgewidth=2.2 if closed else 1.2, zorder=6,
                        color=colour, markerfacecolor=colour if seen else "white")
                if e.door in named:
                    _door_name(ax, (x, y), e.door, colour)
            continue
        if scene.large:
            if e.door in named and e.door not in marked:
                marked.add(e.door)
                _door_name(ax, mid, e.door, colour)
            if colour in (KNOWN, UNKNOWN_C):
                faint.setdefault((colour, style if style == "-" else "dashed"), []).append((a, b))
                continue
            ax.plot(*zip(a, b), color=colour, lw=2.4, zorder=3, solid_capstyle="round")
            if closed:
                ax.plot(*mid, marker="x", color=CLOSED_C, markersize=7, markeredgewidth=2,
                        zorder=3)
            continue
        p, q = _clip(a, b, half), _clip(b, a, half)
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-" if back is not None else "-|>",
                                     mutation_scale=14, color=colour, linestyle=style,
                                     linewidth=width, zorder=1, shrinkA=0, shrinkB=0))
        if closed:
            ax.plot(*mid, marker="x", color=CLOSED_C, markersize=11, markeredgewidth=2.5, zorder=3)
        else:
            ax.text(*mid, str(e.cost), fontsize=8, ha="center", va="center", color="#333333",
                    zorder=3, bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none"))
    for (colour, style), segments in faint.items():
        ax.add_collection(LineCollection(segments, colors=colour, linestyles=style,
                                         linewidths=0.7, alpha=0.6, zorder=1))


def _door_name(ax, at: tuple[float, float], name: str, colour: str) -> None:
    """A door's name beside its marker, in its colour."""
    ax.annotate(name, at, textcoords="offset points", xytext=(6, 6), fontsize=7.5, zorder=8,
                color=colour if colour != UNKNOWN_C else "#555555",
                bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.85))


def _draw_regions(ax, scene: _Scene) -> None:
    from matplotlib.patches import FancyBboxPatch

    if scene.large:
        plain = [scene.pos[r.name] for r in scene.world.regions if not r.labels]
        if plain:
            ax.scatter(*zip(*plain), s=6, color="#7f7f7f", zorder=2, linewidths=0)
        for r in scene.world.regions:
            if r.labels:
                x, y = scene.pos[r.name]
                ax.plot(x, y, marker="D", markersize=6, color="#b30000", zorder=6,
                        markeredgecolor="white")
                ax.annotate(", ".join(sorted(r.labels)), (x, y), textcoords="offset points",
                            xytext=(5, 4), fontsize=8, style="italic", color="#b30000", zorder=8,
                            bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none",
                                      alpha=0.8))
        return
    half = scene.half
    for r in scene.world.regions:
        x, y = scene.pos[r.name]
        fill = _fill(r.name)
        dark = fill == "#4d4d4d"
        ax.add_patch(FancyBboxPatch((x - half, y - half), 2 * half, 2 * half,
                                    boxstyle=f"round,pad=0,rounding_size={half * 0.25}",
                                    fc=fill, ec="#333333", lw=1.0, zorder=2))
        labels = ", ".join(sorted(r.labels))
        ax.text(x, y + (0.18 * half if labels else 0), r.name, fontsize=9, ha="center",
                va="center", zorder=6, color="white" if dark else "black", fontweight="bold")
        if labels:
            ax.text(x, y - 0.38 * half, labels, fontsize=8, ha="center", va="center", zorder=6,
                    style="italic", color="white" if dark else "#b30000")


def _draw_trajectory(ax, scene: _Scene) -> None:
    """Each leg an arrow shifted to the right of its direction (repeated legs further), with
    its step number; in large worlds one line through the path, an arrowhead on each leg."""
    from matplotlib.patches import FancyArrowPatch

    pos, half, path = scene.pos, scene.half, scene.run.path
    steps = list(zip(path, path[1:]))
    if scene.large:
        for u, v in steps:
            points = scene.leg(u, v)
            ax.plot(*zip(*points), color=PATH_C, lw=2.2, zorder=4, solid_joinstyle="round",
                    solid_capstyle="round")
            k = len(points) // 2
            a, b = (points[k - 1], points[k]) if len(points) > 2 else (
                points[0], ((points[0][0] + points[1][0]) / 2, (points[0][1] + points[1][1]) / 2))
            ax.add_patch(FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=12,
                                         color=PATH_C, lw=0, zorder=4, shrinkA=0, shrinkB=0))
        return
    legs_seen: dict[tuple[str, str], int] = {}
    for i, (u, v) in enumerate(steps, start=1):
        a, b = pos[u], pos[v]
        dx, dy = b[0] - a[0], b[1] - a[1]
        length = math.hypot(dx, dy) or 1.0
        nx, ny = dy / length, -dx / length
        n = legs_seen.get((u, v), 0)
        legs_seen[(u, v)] = n + 1
        off = half * (0.35 + 0.25 * n)
        a2 = (a[0] + nx * off, a[1] + ny * off)
        b2 = (b[0] + nx * off, b[1] + ny * off)
        p, q = _clip(a2, b2, half * 1.04), _clip(b2, a2, half * 1.04)
        ax.add_patch(FancyArrowPatch(p, q, arrowstyle="-|>", mutation_scale=16, color=PATH_C,
                                     linewidth=2.6, zorder=4, shrinkA=0, shrinkB=0))
        mx, my = (p[0] + q[0]) / 2, (p[1] + q[1]) / 2
        ax.text(mx, my, str(i), fontsize=8, ha="center", va="center", color="white",
                fontweight="bold", zorder=5,
                bbox=dict(boxstyle="circle,pad=0.25", fc=PATH_C, ec="white", lw=1.0))


STOP = dict(marker="8", markersize=17, color=STOP_C, markeredgecolor="white",
            markeredgewidth=1.5)   # a stop sign: the run stopped knowing the task impossible


def _draw_ends(ax, scene: _Scene) -> None:
    """The start (a ring or a frame) and where the run ends: a star, gold when the task is
    done, red when not, or a stop sign where it stopped knowing the task impossible (a task
    where possible: the ending a strategy owes there)."""
    from matplotlib.patches import FancyBboxPatch

    if not scene.run.path:
        return
    end = STOP if scene.run.stopped else dict(
        marker="*", markersize=18, markeredgecolor="#333333",
        color="#ffb000" if scene.run.reached else CLOSED_C)
    (sx, sy), (ex, ey) = scene.pos[scene.run.path[0]], scene.pos[scene.run.path[-1]]
    if scene.large:
        ax.plot(sx, sy, marker="o", markersize=13, markerfacecolor="none", markeredgecolor=PATH_C,
                markeredgewidth=2.5, zorder=7)
        ax.plot(ex, ey, zorder=7, **end)
        return
    half = scene.half
    ax.add_patch(FancyBboxPatch((sx - half, sy - half), 2 * half, 2 * half,
                                boxstyle=f"round,pad=0,rounding_size={half * 0.25}",
                                fc="none", ec=PATH_C, lw=3.0, zorder=3))
    ax.plot(ex + 0.72 * half, ey + 0.72 * half, zorder=7, **end)


def _frame(ax, scene: _Scene) -> None:
    if scene.backdrop is not None:
        grid = scene.backdrop.grid
        ax.set_xlim(-0.5, grid.width - 0.5)
        ax.set_ylim(grid.height - 0.5, -0.5)
        return
    xs = [p[0] for p in scene.pos.values()]
    ys = [p[1] for p in scene.pos.values()]
    margin = 1.25 * scene.half if not scene.large else 0.03 * max(_extent(scene.pos.values()), 1)
    ax.set_xlim(min(xs) - margin, max(xs) + margin)
    ax.set_ylim(min(ys) - margin, max(ys) + margin)


def _titles(fig, scene: _Scene, method: Optional[str], subtitle: Optional[str]) -> None:
    run = scene.run
    if run.reached:
        numbers = (f"cost {run.cost}, best response {run.best_response_cost}, "
                   f"regret {run.regret}")
    elif run.stopped:   # (how it knows: the doors drawn; the whole sentence: run.ending)
        numbers = (f"stopped in {run.path[-1]}, knowing the task impossible: cost {run.cost}, "
                   f"best response {run.best_response_cost}, regret {run.regret}")
    else:
        numbers = f"{run.ending or 'the task is not done'} (cost so far {run.cost})"
    title = f"{scene.world.name} in environment {run.environment or '(unnamed)'}: {numbers}"
    fig.suptitle("\n".join(textwrap.wrap(title, 80)), fontsize=13, fontweight="bold", y=0.98)
    if subtitle is None:
        steps = len(run.path) - 1 if run.path else 0
        shown = list(run.path)
        if len(shown) > 12:
            shown = shown[:5] + [f"... ({len(shown) - 10} more) ..."] + shown[-5:]
        subtitle = (f"{method} strategy, " if method else "") + \
            f"{plural(steps, 'step')}: {' → '.join(shown)}"
    fig.text(0.5, 0.905, "\n".join(textwrap.wrap(subtitle, 130)[:3]), fontsize=9,
             ha="center", va="center")


def _legend(fig, scene: _Scene) -> None:
    from matplotlib.lines import Line2D

    on_map = scene.backdrop is not None
    handles = [Line2D([], [], color=PATH_C, lw=2.6, marker=">",
                      label="trajectory" + ("" if scene.large else " (step numbers)"))]
    if not on_map:
        handles.append(Line2D([], [], color=KNOWN, lw=1.6, label="known passage"
                              + ("" if scene.large else " (cost)")))
    mark = dict(ls="none", marker="s", markersize=8) if on_map else dict(lw=3.0)
    handles += [Line2D([], [], color=OPEN_C, label="door seen open", **mark),
                Line2D([], [], color=CLOSED_C, lw=0 if on_map else 3.0, marker="x",
                       markersize=9, markeredgewidth=2, label="door seen closed")]
    handles.append(Line2D([], [], ls="none", marker="s", markersize=5, color=UNKNOWN_C,
                          markerfacecolor="white", label="door the robot never saw")
                   if on_map else Line2D([], [], color=UNKNOWN_C, lw=1.6, ls=(0, (4, 3)),
                                         label="door the robot never saw"))
    if scene.run.stopped:
        handles.append(Line2D([], [], ls="none", label="stopped: the task is impossible there",
                              **{**STOP, "markersize": 11}))
    if scene.large:
        handles += [Line2D([], [], ls="none", marker="o", markersize=10, markerfacecolor="none",
                           markeredgecolor=PATH_C, markeredgewidth=2, label="start"),
                    Line2D([], [], ls="none", marker="D", markersize=6, color="#b30000",
                           label="labelled region")]
    fig.legend(handles=handles, loc="lower center", ncol=4 if scene.large else 3, fontsize=9,
               frameon=False, bbox_to_anchor=(0.5, 0.01))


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
        scale = max(_extent(fixed.values()), 1.0)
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
        radius = max(_extent(fixed.values()), 1.0) * 0.75 + 1.0
    else:
        cx = cy = 0.0
        radius = 1.0
    pos = dict(fixed)
    for i, name in enumerate(missing):
        angle = math.pi / 2 - 2 * math.pi * i / len(missing)
        pos[name] = (cx + radius * math.cos(angle), cy + radius * math.sin(angle))
    return pos


def _extent(points: Iterable[tuple[float, float]]) -> float:
    pts = list(points)
    return max(max(p[0] for p in pts) - min(p[0] for p in pts),
               max(p[1] for p in pts) - min(p[1] for p in pts))


def _spacing(pos: Mapping[str, tuple[float, float]]) -> float:
    """The smallest distance between two distinct positions (not below 1/20 of the extent)."""
    pts = list(set(pos.values()))
    extent = _extent(pts) if len(pts) > 1 else 1.0
    if len(pts) < 2:
        return 1.0
    best = min(math.dist(p, q) for i, p in enumerate(pts) for q in pts[i + 1:])
    return max(best, extent / 20, 1e-9)


def _clip(a: tuple[float, float], b: tuple[float, float], half: float) -> tuple[float, float]:
    """Where the segment from a's centre towards b leaves a's square of half-width ``half``."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    m = max(abs(dx), abs(dy))
    if m == 0:
        return a
    t = min(half / m, 0.5)
    return (a[0] + t * dx, a[1] + t * dy)


def _fill(name: str) -> str:
    low = name.lower()
    return next((c for prefix, c in KIND_COLOURS if low.startswith(prefix)), DEFAULT_FILL)


def _actual_values(world: World, run: Run, actual) -> tuple[int, ...]:
    if actual is not None:
        values = tuple(actual)
        if len(values) != len(world.facts):
            raise SymregError(f"the environment has {len(values)} fact values, the world "
                              f"{plural(len(world.facts), 'fact')}")
        return values
    if run.actual is not None:
        return run.actual
    if not world.facts:
        return ()
    try:
        return world.environment(run.environment).values
    except Exception:  # ModelError: not a named environment
        raise SymregError(f"the run does not say its world's door values and {world.name} has "
                          f"no environment named {run.environment!r}") from None


def _known_facts(world: World, run: Run, known) -> frozenset[int]:
    """Indices of the facts the robot knows at the end of the run."""
    if known is None:
        return frozenset(i for x in run.path for i in world.revealed_at.get(x, ()))
    known = list(known)
    if len(known) == len(world.facts) and all(k is None or isinstance(k, int) for k in known):
        return frozenset(i for i, k in enumerate(known) if k is not None)
    names = set(known)
    unknown = names - set(world.fact_index)
    if unknown:
        raise SymregError(f"unknown facts in known=: {', '.join(sorted(map(str, unknown)))}")
    return frozenset(world.fact_index[n] for n in names)


# ----- the methods compared ---------------------------------------------------------------------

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
    ax = fig.add_axes((0.08, 0.17, 0.9, 0.7))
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


# ----- a benchmark ------------------------------------------------------------------------------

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


# ----- a map's decomposition --------------------------------------------------------------------

LEGIBLE = 60   # at most this many names of each kind (regions, doors) on a decomposition plot
REGION_COLOURS = ("#a6cee3", "#b2df8a", "#fb9a99", "#fdbf6f", "#cab2d6", "#ffff99", "#8dd3c7",
                  "#bebada", "#80b1d3", "#fccde5", "#d9d9d9", "#ccebc5")


def plot_decomposition(dec, path: str | os.PathLike, *, title: Optional[str] = None,
                       doors: Optional[Mapping[int, str]] = None,
                       figsize: tuple[float, float] = RUN_SIZE, dpi: int = DPI) -> Path:
    """What a map import built (a ``grid.Decomposition``), written to ``path`` (PNG): walls
    dark, each region in a colour of its own (neighbours differ), the cells of each doorway
    darker, and a marker on each doorway: a red square where it is an unknown door, grey where
    it is known. Region names and door names (``doors``: doorway index -> door name; by
    default the doorways' own names) are written where there are at most ``LEGIBLE`` of them."""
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
    names = dec.areas if len(dec.areas) <= LEGIBLE else ()
    for area in names:
        r, c = area.anchor
        ax.text(c, r, area.name, fontsize=7, ha="center", va="center", zorder=4,
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.75))
    unknown = doors if doors is not None else dict(enumerate(dec.doorway_names))
    legible = dec.doorways <= LEGIBLE
    for k, cells in enumerate(dec.doorway_cells):
        r, c = _middle(cells)
        door = unknown.get(k)
        ax.plot(c, r, marker="s", markersize=6, zorder=5, markeredgecolor="white",
                color=CLOSED_C if door else UNKNOWN_C)
        if legible:
            ax.annotate(door or dec.doorway_names[k], (c, r), textcoords="offset points",
                        xytext=(4, 4), fontsize=7, zorder=6, color="#7f0000" if door else "#333333",
                        bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8))
    cells = [x for a in dec.areas for x in a.cells] or [(0, 0), (grid.height - 1, grid.width - 1)]
    rows, cols = [r for r, _ in cells], [c for _, c in cells]
    margin = 0.03 * size     # the free cells' bounding box: a SLAM map is mostly unknown
    ax.set_xlim(max(-0.5, min(cols) - margin), min(grid.width - 0.5, max(cols) + margin))
    ax.set_ylim(min(grid.height - 0.5, max(rows) + margin), max(-0.5, min(rows) - margin))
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
    return save_atomic(fig, path)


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


# ----- writing ----------------------------------------------------------------------------------

def save_atomic(fig, path: str | os.PathLike) -> Path:
    """Render ``fig`` as PNG; the target is replaced only once the PNG is complete."""
    with atomic_output(path) as out:
        fig.savefig(out, format="png", dpi=fig.dpi)
    return Path(path)

"""A run drawn over its map (in the spirit of the paper's Fig. 3): regions, passages and doors
as the run left them known, the trajectory on top, a movingai backdrop underneath."""

from __future__ import annotations

import math
import os
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Optional, Sequence

from symreg.errors import SymregError
from symreg.model import World
from symreg.result import Run
from symreg.words import plural
from symreg.outputs.plot.drawing import (CLOSED_C, DEFAULT_FILL, DPI, KIND_COLOURS, KNOWN, OPEN_C,
                                         PATH_C, RUN_SIZE, STOP_C, UNKNOWN_C, crop, crossing,
                                         extent, layout, leg, passages, save_atomic)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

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
    if scene.backdrop is not None:      # the known area, as the import's --plot frames it
        grid = scene.backdrop.grid
        crop(ax, (x for cells in scene.backdrop.cells.values() for x in cells), grid.width,
             grid.height)
        return
    xs = [p[0] for p in scene.pos.values()]
    ys = [p[1] for p in scene.pos.values()]
    margin = 1.25 * scene.half if not scene.large else 0.03 * max(extent(scene.pos.values()), 1)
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


def _spacing(pos: Mapping[str, tuple[float, float]]) -> float:
    """The smallest distance between two distinct positions (not below 1/20 of the extent)."""
    pts = list(set(pos.values()))
    span = extent(pts) if len(pts) > 1 else 1.0
    if len(pts) < 2:
        return 1.0
    best = min(math.dist(p, q) for i, p in enumerate(pts) for q in pts[i + 1:])
    return max(best, span / 20, 1e-9)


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

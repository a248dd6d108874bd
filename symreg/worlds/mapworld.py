"""A grid map's decomposition (``grid.py``) as a world: which doorways are unknown doors, which
regions carry the task's labels, where the robot starts; the ``.srg`` text with the map in
comments, and the map read back from them for plots. Both map imports build on it.

The ``.srg`` written by ``srg_text`` carries the map in ``#|`` comment lines after a line
``# grid map HxW MEASURE WIDTH [min-room N] [per-gap]`` (the decomposition is recomputed from
them), and each door's cells in a ``# door NAME ...: cells ROW:COL-COL ...`` line; the parser
ignores comments.
"""

from __future__ import annotations

import difflib
import random
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from symreg.worlds import WHERE_POSSIBLE
from symreg.errors import SymregError
from symreg.worlds.grid import (BLOCKED, MEASURES, PASSABLE, Cell, Decomposition, Grid, decompose,
                              octile_path)
from symreg.model import CLOSED, OPEN, Door, Edge, Environment, Region, World
from symreg.language.printer import as_name, to_srg
from symreg.words import plural

MAP_MARK = "# grid map"
OLD_MARK = "# movingai map"    # before the ROS import: ``HxW narrow W``, the runs measure


@dataclass
class Imported:
    """A world built from a map, and what the import tells its user."""

    world: World
    decomposition: Decomposition
    doors: int
    spare: int            # doorways off the known ways to the labelled regions (see ``_needed``)
    labels_reachable: bool   # every labelled region reachable from the start, every door closed
    seeded: dict[str, str] = field(default_factory=dict)   # proposition -> the region it labels
    door_doorways: dict[str, int] = field(default_factory=dict)   # door name -> doorway index
    warning: str | None = None     # why the decomposition looks degenerate
    remarks: list[str] = field(default_factory=list)   # what the import left out, and why

    def summary(self) -> str:
        kinds = [a.kind for a in self.decomposition.areas]
        counts = ", ".join(plural(kinds.count(k), k) for k in ("room", "corridor", "doorway")
                           if k in kinds)
        unknown = "an unknown door" if self.doors == 1 else "unknown doors"
        text = (f"{self.world.name}: {plural(len(kinds), 'region')} ({counts}), "
                f"{plural(self.decomposition.doorways, 'doorway')}, {self.doors} of them "
                f"{unknown}")
        if not self.labels_reachable and not self.world.where_possible:
            text += (f"; with every door closed a labelled region cannot be reached, so no "
                     f"strategy can guarantee the task (at most {plural(self.spare, 'door')} "
                     f"{'keeps' if self.spare == 1 else 'keep'} a known way to every labelled "
                     "region)")
        return text

    def door_places(self) -> dict[str, tuple[list[str], set[Cell]]]:
        """Door name -> (the regions it joins, its doorway's cells): where to find it."""
        dec = self.decomposition
        areas, places = dec.areas, {}
        for name, d in self.door_doorways.items():
            ends = {i for p in dec.passages if p.doorway == d for i in (p.a, p.b)}
            places[name] = (sorted(areas[i].name for i in ends
                                   if areas[i].kind != "doorway" or len(ends) == 2),
                            dec.doorway_cells[d])
        return places

    def to_json(self) -> dict:
        """What ``import --json`` prints: the world's name and sizes, the regions the task's
        propositions label, and each door with the regions it joins and its cells as row runs
        ``[row, first column, last column]``, as the ``.srg`` comments give them."""
        kinds = [a.kind for a in self.decomposition.areas]
        return {"world": self.world.name, "regions": len(kinds),
                "kinds": {k: kinds.count(k) for k in ("room", "corridor", "doorway")},
                "doorways": self.decomposition.doorways, "unknown_doors": self.doors,
                "labels": {p: sorted(r.name for r in self.world.regions if p in r.labels)
                           for p in sorted({p for r in self.world.regions for p in r.labels})},
                "seeded_labels": self.seeded, "doors": [
                    {"name": name, "joins": joined, "cells": _runs(cells)}
                    for name, (joined, cells) in self.door_places().items()]}

    def notes(self) -> list[str]:
        """What the user should know beyond the summary: seeded labels, a degenerate cut."""
        out = [f"the task's proposition `{p}` labels {region}, chosen by the seed (give "
               f"--labels {p}=... to place it)" for p, region in self.seeded.items()]
        if self.warning:
            out.append(f"warning: {self.warning}")
        return out + self.remarks


def to_world(dec: Decomposition, doors: int | str = "all", seed: int = 0, task: str = "F goal",
             labels: dict[str, Cell] | None = None, start: Cell | None = None,
             where_possible: bool = WHERE_POSSIBLE) -> Imported:
    """The decomposition as a ``World``: ``doors`` ("all", "none" or a count) of its doorways
    unknown, the first ones of one seeded order (so the doors of N are among those of N + 1):
    first the doorways off the ways from the start to the labelled regions in a random
    spanning tree (so that, while there are enough of them, every labelled region can be reached
    with every door closed), then the others; ``labels`` name the region of a cell and must be
    propositions of the task, each in the start's part of the map (connected with every door
    open); its other propositions label seeded rooms there; ``start``: the region of this
    cell (default: of the first free cell, row-major, of the largest part of the free space);
    ``where_possible``: the task is owed only where it can be done (``task ... where
    possible``)."""
    grid, areas = dec.grid, dec.areas
    if not areas:
        raise SymregError(f"{grid.path}: the map has no free cell")
    rng = random.Random(seed)
    start_area, named, seeded = _placed(dec, task, labels or {}, start, rng)

    count = _door_count(doors, dec.doorways)
    needed = _needed(len(areas), dec.passages, start_area, set(named), rng)
    spare = [d for d in range(dec.doorways) if d not in needed]
    order = rng.sample(spare, len(spare)) + rng.sample(sorted(needed), len(needed))
    chosen = set(order[:count])

    regions = tuple(Region(a.name, frozenset(named.get(i, ())), (float(a.anchor[1]),
                                                                 float(a.anchor[0])))
                    for i, a in enumerate(areas))
    names = {d: dec.doorway_names[d] for d in sorted(chosen)}
    edges = []
    for p in dec.passages:
        door = names.get(p.doorway)
        a, b = areas[p.a].name, areas[p.b].name
        edges += [Edge(a, b, p.cost, door), Edge(b, a, p.cost, door)]
    k = len(names)
    environments = (Environment("all_open", (OPEN,) * k), Environment("all_closed", (CLOSED,) * k),
                    Environment("random", tuple(rng.choice((CLOSED, OPEN)) for _ in range(k))))
    world = World(as_name(grid.name, "map_"), regions, areas[start_area].name, tuple(edges),
                  tuple(Door(n) for n in names.values()), (), task, environments,
                  where_possible=where_possible)
    reach = _known_reach(world)
    return Imported(world, dec, k, len(spare),
                    all(r.name in reach for r in regions if r.labels), seeded,
                    {n: d for d, n in names.items()}, dec.degenerate())


def _placed(dec: Decomposition, task: str, labels: dict[str, Cell], start: Cell | None,
            rng: random.Random) -> tuple[int, dict[int, set[str]], dict[str, str]]:
    """Where the start and the task's propositions go: (the start's area, the propositions of
    each area, the propositions placed in seeded rooms); each label in the start's part of the
    map, or one sentence saying it is not."""
    from symreg.automaton import TaskError, translate

    grid, areas = dec.grid, dec.areas
    region_of = dec.region_of()

    def region_at(cell: Cell, what: str) -> int:
        r, c = cell
        if not (0 <= r < grid.height and 0 <= c < grid.width):
            raise SymregError(f"the cell of the {what} (row {r}, col {c}) is outside the "
                              f"{grid.height}x{grid.width} map {grid.path}")
        if not grid.free(cell):
            raise grid.cell_error(cell, f"the cell of the {what} (row {r}, col {c}) is a wall "
                                        f"(`{grid.rows[r][c]}`)")
        return region_of[cell]

    part = _parts(len(areas), dec.passages)
    if start is None:       # the first free cell of the largest part of the free space
        size: dict[int, int] = {}
        for i, area in enumerate(areas):
            size[part[i]] = size.get(part[i], 0) + len(area.cells)
        largest = min(size, key=lambda k: (-size[k], k))
        start_area = region_of[next(x for x in grid.free_cells() if part[region_of[x]] == largest)]
    else:
        start_area = region_at(start, "start")
    try:
        propositions = translate(task).aps
    except TaskError as error:
        raise SymregError(f"the task {task!r}: {error.message}") from None
    for name in labels:
        if name not in propositions:
            close = difflib.get_close_matches(name, sorted(propositions), n=1)
            hint = f"; did you mean `{close[0]}`?" if close else \
                f" (its propositions: {', '.join(sorted(propositions)) or 'none'})"
            raise SymregError(f"--labels names `{name}`, which the task {task!r} does not "
                              f"use{hint}")
    named: dict[int, set[str]] = {}
    for name, cell in labels.items():
        i = region_at(cell, f"label {name}")
        if part[i] != part[start_area]:
            raise SymregError(f"the label {name} (row {cell[0]}, col {cell[1]}) cannot be "
                              f"reached from the start ({areas[start_area].name}) even with "
                              f"every door open: no free space joins them in {grid.path}")
        named.setdefault(i, set()).add(name)
    reachable = [i for i in range(len(areas)) if part[i] == part[start_area] and i != start_area]
    rooms = [i for i in reachable if areas[i].kind == "room"] or reachable or [start_area]
    seeded: dict[str, str] = {}
    for p in propositions:
        if p not in labels:
            i = rng.choice(rooms)
            named.setdefault(i, set()).add(p)
            seeded[p] = areas[i].name
    return start_area, named, seeded


def _door_count(doors: int | str, doorways: int) -> int:
    if doors == "all":
        return doorways
    if doors == "none":
        return 0
    if isinstance(doors, str):
        if not doors.isdigit():
            raise SymregError(f"--doors takes all, none or a count (got {doors!r})")
        doors = int(doors)
    if not 0 <= doors <= doorways:
        raise SymregError(f"the map has {doorways} doorways, so it can have 0 to {doorways} "
                          f"doors (got {doors})")
    return doors


def _needed(n: int, passages, start: int, labelled: set[int], rng: random.Random) -> set[int]:
    """The doorways on the ways from ``start`` to the ``labelled`` regions in a random spanning
    forest of the regions (Kruskal over the passages in shuffled doorway order): while they are
    known, every labelled region can be reached with every other door closed."""
    parent = list(range(n))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    doorways = sorted({p.doorway for p in passages})
    rng.shuffle(doorways)
    rank = {d: k for k, d in enumerate(doorways)}
    order = sorted(passages, key=lambda p: rank[p.doorway])
    tree: dict[int, list[tuple[int, int]]] = {}
    for p in order:
        ra, rb = find(p.a), find(p.b)
        if ra != rb:
            parent[ra] = rb
            tree.setdefault(p.a, []).append((p.b, p.doorway))
            tree.setdefault(p.b, []).append((p.a, p.doorway))
    via: dict[int, tuple[int, int] | None] = {start: None}
    todo = [start]
    while todo:
        x = todo.pop()
        for y, d in tree.get(x, ()):
            if y not in via:
                via[y] = (x, d)
                todo.append(y)
    needed: set[int] = set()
    for x in labelled:
        while via.get(x) is not None:
            x, d = via[x]
            needed.add(d)
    return needed


def _parts(n: int, passages) -> list[int]:
    """For each area, the lowest area it is connected to with every door open."""
    part = list(range(n))

    def find(x: int) -> int:
        while part[x] != x:
            part[x] = part[part[x]]
            x = part[x]
        return x

    for p in passages:
        a, b = find(p.a), find(p.b)
        part[max(a, b)] = min(a, b)
    return [find(x) for x in range(n)]


def _known_reach(world: World) -> set[str]:
    seen, todo = {world.start}, [world.start]
    while todo:
        for e in world.out_edges[todo.pop()]:
            if e.door is None and e.target not in seen:
                seen.add(e.target)
                todo.append(e.target)
    return seen


# ----- the .srg text and the map in it -----------------------------------------------------------
def srg_text(imported: Imported, head: str) -> str:
    """The world as ``.srg``: ``head`` (comment lines), the world, each door's cells, and the
    map in ``#|`` comments at the end (for plots)."""
    dec = imported.decomposition
    grid = dec.grid
    doors = [f"# door {name} ({' <-> '.join(joined)}): cells {_runs_text(cells)}\n"
             for name, (joined, cells) in imported.door_places().items()]
    rule = (f"{dec.measure} {dec.width:g}" + (f" min-room {dec.min_room}" if dec.min_room else "")
            + (" per-gap" if dec.per_gap else ""))
    tail = (f"{MAP_MARK} {grid.height}x{grid.width} {rule}\n"
            + "".join(f"#|{row}\n" for row in grid.rows))
    return head + to_srg(imported.world) + "".join(doors) + tail


def _runs(cells: set[Cell]) -> list[list[int]]:
    """Cells as row runs ``[row, first column, last column]``, row-major."""
    out: list[list[int]] = []
    for r, c in sorted(cells):
        if out and out[-1][0] == r and out[-1][2] == c - 1:
            out[-1][2] = c
        else:
            out.append([r, c, c])
    return out


def _runs_text(cells: set[Cell]) -> str:
    """Cells as row runs: ``ROW:COL-COL`` (or ``ROW:COL``), row-major."""
    return " ".join(f"{r}:{a}" + (f"-{b}" if b > a else "") for r, a, b in _runs(cells))


@dataclass
class Backdrop:
    """A map to draw under a world's regions: the grid and the cells of each region of its
    decomposition (a plot uses them only when they are the world's regions)."""

    grid: Grid
    cells: dict[str, set[Cell]]

    def route(self, a: str, b: str, start: Cell, end: Cell) -> list[Cell] | None:
        """The cells of a shortest way from ``start`` in region a to ``end`` in region b
        through the two regions (None when the cells are not known)."""
        if a not in self.cells or b not in self.cells:
            return None
        return octile_path(self.cells[a] | self.cells[b], start, end)[1]


_MAPS: "weakref.WeakKeyDictionary[World, Callable[[], Backdrop | None]]" = \
    weakref.WeakKeyDictionary()


def remember_map(world: World, load: Callable[[], Backdrop | None]) -> None:
    """Where the map of ``world`` is found (the first one said holds): a picture of a run in
    it made later, in a notebook, knows only the world, not the file or import it came from."""
    _MAPS.setdefault(world, load)


def map_of(world: World) -> Backdrop | None:
    """The map ``remember_map`` was told of, read once; None without one, or where the map the
    file carries is damaged (the world itself does not depend on it)."""
    load = _MAPS.get(world)
    if load is None:
        return None
    try:
        backdrop = load()
    except SymregError:
        backdrop = None
    _MAPS[world] = lambda: backdrop
    return backdrop


def embedded_map(path: str | Path) -> Backdrop | None:
    """The map that ``srg_text`` embedded in a ``.srg`` file, or None when it has none; one
    that is not the size its header says, or not a grid, is an error (its sentence is a
    warning: the world itself does not depend on it)."""
    try:
        lines = Path(path).read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    marks = [i for i, line in enumerate(lines) if line.startswith((MAP_MARK, OLD_MARK))]
    if not marks:
        return None
    rows = tuple(line[2:] for line in lines[marks[-1] + 1:] if line.startswith("#|"))
    words = lines[marks[-1]].split()
    where = f"{path}:{marks[-1] + 1}:1: warning:"
    size = f"{len(rows)}x{len(rows[0]) if rows else 0}"
    if not rows or len({len(r) for r in rows}) != 1 or (len(words) > 3 and words[3] != size) \
            or any(ch not in PASSABLE + BLOCKED for row in rows for ch in row):
        raise SymregError(f"{where} the map in its `#|` comments is damaged (rows of unequal "
                          "length, missing rows or other characters)")
    grid = Grid(Path(path).stem, rows, str(path))
    measure, width, min_room, per_gap = "runs", 4.0, 0, False
    try:
        if words[1] == "grid":         # "# grid map HxW MEASURE WIDTH [min-room N] [per-gap]"
            measure, width = words[4], float(words[5])
            min_room = int(words[7]) if len(words) >= 8 and words[6] == "min-room" else 0
            per_gap = words[-1] == "per-gap"
        elif words[-2] == "narrow":
            width = float(words[-1])
    except (IndexError, ValueError):
        raise SymregError(f"{where} the line `{lines[marks[-1]]}` is damaged") from None
    if measure not in MEASURES:
        raise SymregError(f"{where} the line `{lines[marks[-1]]}` is damaged")
    dec = decompose(grid, measure, max(1.0, width), min_room=min_room, per_gap=per_gap)
    return Backdrop(grid, {a.name: a.cells for a in dec.areas})

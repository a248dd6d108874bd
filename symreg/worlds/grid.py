"""Grid maps cut into rooms, corridors and doorways: the decomposition behind both map imports
(``movingai.py``, ``ros.py``; the rule is also in docs/real-maps.md).

A planner does not plan over thousands of cells but over rooms and the doorways between them.
Three measures find the rooms, each with a width W in cells:

- ``runs`` (MovingAI maps): a cell is narrow when the straight free run through it, across its
  row or down its column (ended by walls or the map's edge), is at most W cells long;
- ``discs`` (ROS maps, where walls are not all on the axes and furniture makes noise): a cell
  is open when a disc wider than W, lying in free space, covers it, and every such disc
  covering it belongs to one room (the centres of the discs, 4-connected, are the rooms'
  seeds); so a doorway or corridor at most W wide is narrow, and so are the corners of a room
  that no disc reaches;
- ``watershed`` (ROS maps of open plans, after the room segmentations of robotics: Bormann et
  al., ICRA 2016): the free space eroded so that it falls apart at the openings at most W wide
  (``watershed_rooms``), split again where a deeper erosion splits a part into parts of
  ``min_room`` cells each; a watershed on the clearance grows each seed back over the free
  space, so two rooms meet at the narrowest place between them.

For ``runs`` and ``discs``, the open cells, 4-connected (for ``discs``: of one seed), are the
**rooms**, and the narrow cells, 4-connected, are *pieces*; each touches some rooms:

- one room: a nub, alcove, corner or dead end, merged into that room;
- two rooms: a **doorway** between them, whose cells go to the nearer room;
- none, or three and more: a **corridor**, a region of its own, with a doorway to each room
  it touches;

two rooms (of two seeds) that touch cell to cell have a doorway there; of several doorways
between two rooms the first is their passage, each further one is a small region of its own
(kind ``doorway``) whose two passages share one door. For ``watershed`` each basin is a room
and two rooms are joined where their cells touch (``_basins``): gaps closer than W are one
doorway, and each further doorway of a pair is cut out of the two rooms the same way, where
that keeps every room connected.

Every free cell is in exactly one region, and two cells are connected in the grid iff their
regions are connected when every door is open. A passage costs the octile length of the
shortest way between its regions' anchors (the cell nearest each region's centroid) through
the two regions and the doorway, at given straight and diagonal step costs. Regions are named
``{kind}{index}_r{row}_c{col}`` after their anchor (indices in row-major order of their first
cells), doorways ``d_r{row}_c{col}`` after their middle cell.
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from dataclasses import dataclass, field

from symreg.errors import SpecError, SymregError
from symreg.runtime.progress import SILENT, Progress

PASSABLE, BLOCKED = ".GS", "@OTW"
MEASURES = ("runs", "discs", "watershed")

Cell = tuple[int, int]   # (row, col)


@dataclass(frozen=True)
class Grid:
    """A grid map: ``rows[r][c]`` is the character of row r, column c (passable: ``.GS``).
    ``first_line`` is the line of row 0 in its file, for errors at a cell (None for images)."""

    name: str
    rows: tuple[str, ...]
    path: str = "<map>"
    first_line: int | None = 5

    @property
    def height(self) -> int:
        return len(self.rows)

    @property
    def width(self) -> int:
        return len(self.rows[0])

    def free(self, cell: Cell) -> bool:
        r, c = cell
        return 0 <= r < self.height and 0 <= c < self.width and self.rows[r][c] in PASSABLE

    def free_array(self):
        """The free cells as a boolean numpy array (for the measures that work on images)."""
        import numpy as np

        codes = np.frombuffer("".join(self.rows).encode("latin-1"), dtype=np.uint8)
        return np.isin(codes, list(PASSABLE.encode())).reshape(self.height, self.width)

    def free_cells(self) -> list[Cell]:
        """Row-major."""
        import numpy as np

        return list(zip(*(axis.tolist() for axis in np.nonzero(self.free_array()))))

    def cell_error(self, cell: Cell, message: str) -> SymregError:
        """An error at the cell's line and column of the map file, where it has one."""
        r, c = cell
        if self.first_line is None:
            return SymregError(message)
        return SpecError(message, self.path, r + self.first_line, c + 1, self.rows[r])


def mask_rows(free) -> tuple[str, ...]:
    """A boolean array of free cells as the rows of a ``Grid`` ('.' free, '@' not)."""
    import numpy as np

    codes = np.where(free, ord("."), ord("@")).astype(np.uint8)
    return tuple(row.tobytes().decode("ascii") for row in codes)


# ----- narrowness --------------------------------------------------------------------------------
def narrow_by_runs(grid: Grid, width: int) -> dict[Cell, int]:
    """The open cells (all of room key 0) by the ``runs`` measure."""
    across, down = _runs(grid)
    return {x: 0 for x in across if min(across[x], down[x]) > width}


def _runs(grid: Grid) -> tuple[dict[Cell, int], dict[Cell, int]]:
    """For every free cell, the length of the free run through it across its row and down
    its column."""
    across: dict[Cell, int] = {}
    down: dict[Cell, int] = {}
    for lines, table, flip in ((grid.rows, across, False),
                               (["".join(col) for col in zip(*grid.rows)], down, True)):
        for i, line in enumerate(lines):
            j = 0
            while j < len(line):
                if line[j] not in PASSABLE:
                    j += 1
                    continue
                k = j
                while k < len(line) and line[k] in PASSABLE:
                    k += 1
                for m in range(j, k):
                    table[(m, i) if flip else (i, m)] = k - j
                j = k
    return across, down


def narrow_by_discs(grid: Grid, width: float, min_room: int = 0) -> dict[Cell, int]:
    """The open cells, each with the seed (room key) of the discs that cover it, by the
    ``discs`` measure. A cell's clearance is the distance from its centre to the nearest
    blocked cell's centre (the map's edge is blocked); the seeds are the cells whose clearance
    exceeds (W + 1) / 2 (a gap of w free cells gives its middle cell (w + 1) / 2), and a disc of
    that radius around a seed is free. A seed whose discs cover fewer than ``min_room`` cells
    of their own (a pocket between furniture) is dropped: its cells are narrow."""
    import numpy as np

    free = grid.free_array()
    radius = (width + 1) / 2
    reach = math.floor(radius)
    seeds = _clearance(free, reach + 1) > radius
    key = np.full(free.shape, -1, dtype=np.int64)
    for k, comp in enumerate(_components(zip(*np.nonzero(seeds)))):
        rows, cols = zip(*comp)
        key[list(rows), list(cols)] = k
    while True:
        big = np.iinfo(np.int64).max
        lowest = _dilate(np.where(key >= 0, key, big), radius, np.minimum, big)
        highest = _dilate(key, radius, np.maximum, -1)
        open_ = free & (highest >= 0) & (lowest == highest)
        area = np.bincount(lowest[open_], minlength=int(key.max()) + 1)
        small = (area < min_room) & (np.bincount(key[key >= 0], minlength=len(area)) > 0)
        if not small.any():
            break
        key[(key >= 0) & small[np.maximum(key, 0)]] = -1
    return {(int(r), int(c)): int(lowest[r, c]) for r, c in zip(*np.nonzero(open_))}


def _dilate(values, radius: float, pick, fill):
    """``pick`` (np.minimum or np.maximum) of ``values`` over the disc of ``radius`` around
    each cell (cells outside the map count as ``fill``): the disc is a stack of row segments,
    and a segment of half-width a is the half-width a - 1 one widened by a cell each side."""
    import numpy as np

    h, w = values.shape
    reach = math.floor(radius)
    half = {dr: math.floor(math.sqrt(radius * radius - dr * dr)) for dr in range(-reach, reach + 1)}
    out = np.full((h, w), fill, dtype=values.dtype)
    segment = values
    for a in range(0, reach + 1):
        if a:
            padded = np.pad(segment, ((0, 0), (1, 1)), constant_values=fill)
            segment = pick(padded[:, :-2], padded[:, 2:])
            segment = pick(segment, padded[:, 1:-1])
        rows = np.pad(segment, ((reach, reach), (0, 0)), constant_values=fill)
        for dr in (d for d in half if half[d] == a):
            pick(out, rows[reach - dr:reach - dr + h], out=out)
    return out


def _clearance(free, cap: int):
    """Euclidean distance from each cell's centre to the nearest blocked cell's centre, exact
    up to ``cap`` (larger distances are ``cap``); outside the map is blocked."""
    import numpy as np

    h, w = free.shape
    outside = np.pad(free, cap, constant_values=False)
    vertical = np.full((h, w), float(cap))   # to the nearest blocked cell of the column
    for d in range(cap, 0, -1):
        near = ~outside[cap - d:cap - d + h, cap:cap + w] | ~outside[cap + d:cap + d + h,
                                                                     cap:cap + w]
        vertical[near] = d
    vertical[~free] = 0.0
    # then along the row: the least d^2 + vertical^2 over the cells d columns away
    squared = np.pad(vertical ** 2, ((0, 0), (cap, cap)), constant_values=0.0)
    best = vertical ** 2
    for d in range(1, cap + 1):
        np.minimum(best, squared[:, cap - d:cap - d + w] + d * d, out=best)
        np.minimum(best, squared[:, cap + d:cap + d + w] + d * d, out=best)
    return np.minimum(np.sqrt(best), cap)


def watershed_rooms(grid: Grid, width: float, min_room: int = 0, progress: Progress = SILENT):
    """The rooms by the ``watershed`` measure, as an array of room numbers (1, 2, ...; 0 for
    free space that no seed reaches: a whole component of the free space, too small for a
    room). A gap of w cells has a clearance of floor((w + 1) / 2) at its middle (the distance
    from a cell's centre to a wall cell's), so the free space is eroded to the cells whose
    clearance exceeds floor((W + 1) / 2): it falls apart at the openings at most W wide (and
    at W + 1 for an odd W, which the cells cannot tell apart). ``min_room``: the fewest cells
    that a part of the eroded space covers with discs of that radius, and the fewest cells of
    each part of a deeper erosion that splits a part (smaller ones are pockets between
    furniture). Each room is 4-connected: it is the watershed basin of one connected seed.
    Each part is eroded inside its own bounding box, so a large map costs its parts' areas,
    not the map's area per part; ``progress`` counts the parts done."""
    import numpy as np
    from scipy import ndimage
    from skimage.segmentation import watershed

    free = grid.free_array()
    clearance = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1]
    radius = math.floor((width + 1) / 2)
    least = max(min_room, 1)
    markers = np.zeros(free.shape, dtype=np.int32)
    parts, count = ndimage.label(clearance > radius)
    far, (rows, cols) = ndimage.distance_transform_edt(parts == 0, return_indices=True)
    covered = np.bincount(parts[rows, cols][free & (far <= radius + 0.5)], minlength=count + 1)
    boxes = ndimage.find_objects(parts)
    todo = [(boxes[k - 1], parts[boxes[k - 1]] == k, radius)   # (box, part inside it, level)
            for k in range(1, count + 1) if covered[k] >= least]
    seeds = 0
    while todo:
        box, part, level = todo.pop()
        for deeper in np.arange(math.floor(level) + 1, clearance[box][part].max()):
            pieces, count = ndimage.label(part & (clearance[box] > deeper))
            big = _big(pieces, count, least)
            if len(big) >= 2:
                todo += [(box, pieces == k, deeper) for k in big]
                break
        else:
            seeds += 1
            markers[box][part] = seeds
        progress.round()
    return watershed(-clearance, markers, mask=free)


def _cells(labels, count: int) -> list[set[Cell]]:
    """The cells of each label 1..count that has some."""
    import numpy as np
    from scipy import ndimage

    out = []
    for k, box in enumerate(ndimage.find_objects(labels, count), start=1):
        if box is not None:
            rows, cols = np.nonzero(labels[box] == k)
            out.append({(int(r) + box[0].start, int(c) + box[1].start)
                        for r, c in zip(rows, cols)})
    return out


def _big(labels, count: int, least: int) -> list[int]:
    """The labels (1..count) of at least ``least`` cells."""
    import numpy as np

    sizes = np.bincount(labels.ravel(), minlength=count + 1)
    return [k for k in range(1, count + 1) if sizes[k] >= least]


# ----- the decomposition -------------------------------------------------------------------------
@dataclass
class Area:
    """A region of the decomposition: ``own`` cells (its room or corridor, merged nubs) and
    ``cells`` (``own`` plus its half of the doorways that lead out of it)."""

    kind: str     # "room", "corridor" or "doorway"
    own: set[Cell]
    cells: set[Cell] = field(default_factory=set)
    anchor: Cell = (0, 0)
    name: str = ""


@dataclass(frozen=True)
class Passage:
    """A two-way passage between areas ``a`` and ``b``; ``doorway`` numbers the doorway it
    belongs to (a doorway region's two passages share one)."""

    a: int
    b: int
    cost: int
    doorway: int


@dataclass
class Decomposition:
    grid: Grid
    areas: list[Area]
    passages: list[Passage]
    measure: str = "runs"
    width: float = 4
    doorway_cells: list[set[Cell]] = field(default_factory=list)   # per doorway
    doorway_names: list[str] = field(default_factory=list)
    min_room: int = 0
    per_gap: bool = False

    @property
    def doorways(self) -> int:
        return len(self.doorway_cells)

    def region_of(self) -> dict[Cell, int]:
        return {cell: i for i, area in enumerate(self.areas) for cell in area.cells}

    def degenerate(self) -> str | None:
        """Why this decomposition is unlikely to be what the map shows (rooms narrower than the
        width: the rooms hold less than a third of the free cells), or None."""
        free = sum(len(a.cells) for a in self.areas)
        rooms = sum(len(a.own) for a in self.areas if a.kind == "room")
        if free and not rooms:
            return "every free cell is narrow, so the map has no room"
        if 3 * rooms < free:
            return (f"the rooms hold only {100 * rooms // free}% of the free cells, the rest "
                    "is corridors and doorways: the width may be wider than the rooms")
        return None


def decompose(grid: Grid, measure: str = "runs", width: float = 4,
              weights: tuple[float, float] = (10, 14), min_room: int = 0,
              per_gap: bool = False, progress: Progress = SILENT) -> Decomposition:
    """Rooms, corridors and doorways of ``grid`` by the rule of the module docstring; passages
    cost the octile length at ``weights`` (straight, diagonal step), rounded; ``min_room``
    (``discs`` and ``watershed``): the fewest cells a room (a part of the eroded space) has;
    ``per_gap`` (``watershed``): every gap between two rooms a doorway of its own, not only
    those more than W apart; ``progress`` shows the phases of a large map."""
    if measure not in MEASURES:
        raise SymregError(f"unknown measure of narrowness {measure!r}")
    if not width >= 1:
        raise SymregError(f"the narrow width must be at least 1 cell (got {width:g})")
    if per_gap and measure != "watershed":
        raise SymregError("a door per gap needs the watershed measure (--segment watershed)")
    with progress.phase("rooms and doorways", "steps") as bar:
        if measure == "watershed":
            rooms = watershed_rooms(grid, width, min_room, bar)
            areas, doorways = _basins(grid, rooms, width, per_gap, bar)
        else:
            open_key = (narrow_by_runs(grid, width) if measure == "runs"
                        else narrow_by_discs(grid, width, min_room))
            areas, links = _rooms_and_pieces(grid, open_key)
        for area in areas:
            area.anchor = _anchor(area.own)
            area.cells = set(area.own)
    with progress.phase("passage lengths", "passages") as bar:
        if measure == "watershed":
            passages = [(a, b, _way(areas[a], areas[b], set(), weights, bar), d)
                        for d, (_, pairs) in enumerate(doorways) for a, b in pairs]
            cells = {d: doorway_cells for d, (doorway_cells, _) in enumerate(doorways)}
        else:
            passages, cells = _pieces_as_doorways(areas, links, weights, bar)
    return _name(grid, areas, passages, cells, measure, width, min_room, per_gap)


Link = tuple[int, int, set[Cell]]   # two areas and the narrow cells of a doorway between them


def _rooms_and_pieces(grid: Grid, open_key: dict[Cell, int]) -> tuple[list[Area], list[Link]]:
    """``runs`` and ``discs``: the open cells of one key, 4-connected, are rooms; each piece of
    narrow cells is merged into the one room it touches, a doorway between two, or a corridor
    with a doorway to each; two rooms (of two seeds) that touch cell to cell are joined by
    a doorway there."""
    areas = [Area("room", comp) for comp in _components(open_key, open_key)]
    room_of = {x: i for i, area in enumerate(areas) for x in area.own}
    touching = {tuple(sorted((room_of[x], room_of[n]))) for x in room_of
                for n in ((x[0] + 1, x[1]), (x[0], x[1] + 1))
                if room_of.get(n, room_of[x]) != room_of[x]}
    links: list[Link] = [(a, b, set()) for a, b in sorted(touching)]
    for piece in _components([x for x in grid.free_cells() if x not in open_key]):
        touching = sorted({room_of[n] for x in piece for n in _neighbours(x) if n in room_of})
        if len(touching) == 1:
            areas[touching[0]].own |= piece
        elif len(touching) == 2:
            links.append((touching[0], touching[1], piece))
        else:
            areas.append(Area("corridor", piece))
            links += [(len(areas) - 1, t, set()) for t in touching]
    return areas, links


def _pieces_as_doorways(areas: list[Area], links: list[Link], weights: tuple[float, float], bar):
    """The passages (a, b, cost, doorway) and each doorway's cells: where two areas touch,
    that is their passage, else their cheapest doorway, its cells split between them; each
    further one becomes a doorway region, whose two passages share its door."""
    costed = sorted(((_way(areas[a], areas[b], piece, weights, bar), a, b, i, piece)
                     for i, (a, b, piece) in enumerate(links)),
                    key=lambda t: (t[1], t[2], bool(t[4]), t[0], t[3]))
    passages: list[tuple[int, int, int, int]] = []   # a, b, cost, doorway (before renumbering)
    cells: dict[int, set[Cell]] = {}
    joined: set[tuple[int, int]] = set()
    for cost, a, b, i, piece in costed:
        cells[i] = set(piece) or _boundary(areas[a].own, areas[b].own)
        if (a, b) not in joined:      # the cheapest doorway of the pair: split between the two
            joined.add((a, b))
            for x, side in _split(piece, areas[a].own, areas[b].own).items():
                areas[a if side == 0 else b].cells.add(x)
            passages.append((a, b, cost, i))
        else:                         # a further one: a doorway region between them
            door = Area("doorway", set(piece), set(piece), _anchor(piece))
            areas.append(door)
            d = len(areas) - 1
            passages.append((a, d, _way(areas[a], door, set(), weights, bar), i))
            passages.append((d, b, _way(door, areas[b], set(), weights, bar), i))
    return passages, cells


Doorway = tuple[set[Cell], list[tuple[int, int]]]   # its cells, and the area pairs it joins


def _basins(grid: Grid, rooms, width: float, per_gap: bool,
            bar) -> tuple[list[Area], list[Doorway]]:
    """``watershed``: each basin is a room (4-connected), and each free component that no seed
    reached a corridor of its own (it touches no room). Two rooms are joined where their
    cells touch: a *gap* is a 4-connected set of the cells of two rooms next to each other,
    and the gaps of one pair at most W apart (an opening that furniture interrupts) are one
    doorway, unless ``per_gap``. The pair's largest doorway is its passage; every further
    one is cut out of the two rooms, one doorway region per gap, whose passages share the
    doorway's door. A gap whose cutting would split or empty a room, or that touches a third
    area or is no longer connected, stays in the rooms: the pair's passage (and its door)
    stands for it too. So the regions are connected, and regions that touch are connected
    through passages."""
    import numpy as np
    from scipy import ndimage

    free = grid.free_array()
    count = int(rooms.max())
    owner = rooms.astype(np.int64) - 1                # area index per cell; -1: none
    spare, spares = ndimage.label(free & (rooms == 0))
    owner[spare > 0] = spare[spare > 0] + count - 1
    kinds = ["room"] * count + ["corridor"] * spares
    boxes = ndimage.find_objects(owner + 1)
    doorways: list[Doorway] = []
    for a, b, touching in _touching(rooms):
        gaps = _components(touching)
        groups = [[g] for g in gaps] if per_gap else _near(gaps, width)
        groups.sort(key=lambda group: (-sum(map(len, group)), min(min(g) for g in group)))
        main: Doorway = (set().union(*groups[0]), [(a, b)])
        doorways.append(main)
        for group in groups[1:]:
            regions, cut = [], set()
            for gap in group:
                if _cut(owner, boxes, gap, a, b, len(kinds)):
                    regions.append(len(kinds))
                    kinds.append("doorway")
                    cut |= gap
                else:
                    main[0].update(gap)
            if regions:
                doorways.append((cut, [p for d in regions for p in ((a, d), (d, b))]))
        bar.round()
    return ([Area(kind, cells) for kind, cells in zip(kinds, _cells(owner + 1, len(kinds)))],
            doorways)


def _touching(rooms):
    """(a, b, cells) for every two rooms next to each other (area indices a < b: room - 1), with
    the cells of both that touch the other, in the order of the pairs."""
    import numpy as np

    found = []
    for near, far in ((rooms[:, :-1], rooms[:, 1:]), (rooms[:-1, :], rooms[1:, :])):
        r, c = np.nonzero((near != far) & (near > 0) & (far > 0))
        dr, dc = (0, 1) if near.shape[1] < rooms.shape[1] else (1, 0)
        low, high = np.minimum(near[r, c], far[r, c]), np.maximum(near[r, c], far[r, c])
        found += [np.stack([low, high, r, c], 1), np.stack([low, high, r + dr, c + dc], 1)]
    table = np.unique(np.concatenate(found), axis=0) if found else np.zeros((0, 4), int)
    out = []
    for (a, b), rows in _groups(table):
        out.append((int(a) - 1, int(b) - 1, {(int(r), int(c)) for r, c in rows}))
    return out


def _groups(table):
    """Rows of a sorted (a, b, r, c) table grouped by (a, b)."""
    import numpy as np

    if not len(table):
        return []
    starts = np.flatnonzero(np.any(np.diff(table[:, :2], axis=0) != 0, axis=1)) + 1
    return [((part[0, 0], part[0, 1]), part[:, 2:]) for part in np.split(table, starts)]


def _near(gaps: list[set[Cell]], width: float) -> list[list[set[Cell]]]:
    """The gaps grouped where two are at most ``width`` cells apart (row or column)."""
    import numpy as np
    from scipy.spatial import cKDTree

    cells = [(x, g) for g, gap in enumerate(gaps) for x in sorted(gap)]
    parent = list(range(len(gaps)))

    def find(g: int) -> int:
        while parent[g] != g:
            parent[g] = parent[parent[g]]
            g = parent[g]
        return g

    tree = cKDTree(np.array([x for x, _ in cells], dtype=float))
    for i, j in tree.query_pairs(width, p=np.inf):
        parent[find(cells[i][1])] = find(cells[j][1])
    groups: dict[int, list[set[Cell]]] = {}
    for g, gap in enumerate(gaps):
        groups.setdefault(find(g), []).append(gap)
    return list(groups.values())


def _cut(owner, boxes, gap: set[Cell], a: int, b: int, new: int) -> bool:
    """Make the cells of ``gap`` still in rooms a and b the area ``new``, if that leaves both
    rooms connected and not empty, and the new area connected, next to both and to no other
    area (so no other two areas stop touching)."""
    from scipy import ndimage

    mine = [x for x in gap if owner[x] in (a, b)]
    if not mine or len(_components(mine)) != 1:
        return False
    rows, cols = zip(*mine)
    before = owner[rows, cols].copy()
    owner[rows, cols] = new
    nearby = {int(owner[n]) for x in mine for n in _neighbours(x)
              if 0 <= n[0] < owner.shape[0] and 0 <= n[1] < owner.shape[1]}
    if {a, b} <= nearby <= {a, b, new, -1} and all(
            ndimage.label(owner[boxes[k]] == k)[1] == 1 for k in (a, b)):
        return True
    owner[rows, cols] = before
    return False
def _name(grid: Grid, areas: list[Area], passages, cells: dict[int, set[Cell]], measure: str,
          width: float, min_room: int, per_gap: bool) -> Decomposition:
    """Areas in row-major order of their first cell, named; passages and doorways renumbered,
    doorways named after their middle cell."""
    order = sorted(range(len(areas)), key=lambda i: min(areas[i].own))
    index = {old: new for new, old in enumerate(order)}
    areas = [areas[i] for i in order]
    for i, area in enumerate(areas):
        area.name = f"{area.kind}{i}_r{area.anchor[0]}_c{area.anchor[1]}"
    renamed = sorted((min(index[a], index[b]), max(index[a], index[b]), cost, doorway)
                     for a, b, cost, doorway in passages)
    doorway_ids: dict[int, int] = {}
    for _, _, _, d in renamed:
        doorway_ids.setdefault(d, len(doorway_ids))
    doorway_cells = [cells[d] for d in doorway_ids]
    names: list[str] = []
    for piece in doorway_cells:
        r, c = _anchor(piece)
        name = f"d_r{r}_c{c}"
        names.append(name if name not in names else f"{name}_{names.count(name)}")
    return Decomposition(grid, areas, [Passage(a, b, cost, doorway_ids[d])
                                       for a, b, cost, d in renamed], measure, width,
                         doorway_cells, names, min_room, per_gap)


def _neighbours(x: Cell):
    r, c = x
    return ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1))


def _components(cells, key: dict[Cell, int] | None = None) -> list[set[Cell]]:
    """4-connected components (of cells with the same ``key``, where given), in row-major
    order of their first cell."""
    todo = set(cells)
    out = []
    for x in sorted(todo):
        if x not in todo:
            continue
        todo.discard(x)
        comp, queue = {x}, deque([x])
        while queue:
            y = queue.popleft()
            for n in _neighbours(y):
                if n in todo and (key is None or key[n] == key[y]):
                    todo.discard(n)
                    comp.add(n)
                    queue.append(n)
        out.append(comp)
    return out


def _anchor(cells: set[Cell]) -> Cell:
    """The cell nearest the centroid (ties: row-major first)."""
    cr = sum(r for r, _ in cells) / len(cells)
    cc = sum(c for _, c in cells) / len(cells)
    return min(cells, key=lambda x: ((x[0] - cr) ** 2 + (x[1] - cc) ** 2, x))


def _boundary(a: set[Cell], b: set[Cell]) -> set[Cell]:
    """The cells of ``a`` next to ``b`` (where a corridor meets a room)."""
    return {x for x in a if any(n in b for n in _neighbours(x))}


def _split(piece: set[Cell], a: set[Cell], b: set[Cell]) -> dict[Cell, int]:
    """Each cell of a doorway piece to the side (0: a, 1: b) it is nearer to, by BFS inside
    the piece from the cells touching each side (so each half stays connected to its room)."""
    side: dict[Cell, int] = {}
    queue: deque[Cell] = deque()
    for s, room in ((0, a), (1, b)):
        for x in sorted(piece):
            if x not in side and any(n in room for n in _neighbours(x)):
                side[x] = s
                queue.append(x)
    while queue:
        x = queue.popleft()
        for n in _neighbours(x):
            if n in piece and n not in side:
                side[n] = side[x]
                queue.append(n)
    return side


def _way(a: Area, b: Area, piece: set[Cell], weights: tuple[float, float], bar) -> int:
    """Octile length of the shortest way from a's anchor to b's through their own cells and
    ``piece``, rounded (one more on the progress ``bar``)."""
    bar.round()
    return round(octile_path(a.own | b.own | piece, a.anchor, b.anchor, weights)[0])


def octile_path(allowed, source: Cell, target: Cell,
                weights: tuple[float, float] = (5, 7)) -> tuple[float, list[Cell]]:
    """The length and cells of a shortest octile way inside ``allowed`` (cells; straight and diagonal
    step costs ``weights``; a diagonal step only between two free orthogonal neighbours, the
    benchmarks' rule: no cutting corners). A* with the octile distance, which is exact in free
    space, so open rooms cost little more than the path."""
    straight, diagonal = weights
    tr, tc = target

    def h(x: Cell) -> float:
        dr, dc = abs(x[0] - tr), abs(x[1] - tc)
        return straight * abs(dr - dc) + min(diagonal, 2 * straight) * min(dr, dc)

    best, via = {source: 0}, {source: source}
    heap = [(h(source), 0, source)]
    while heap:
        _, d, x = heapq.heappop(heap)
        if x == target:
            path = [x]
            while path[-1] != source:
                path.append(via[path[-1]])
            return d, path[::-1]
        if d > best[x]:
            continue
        r, c = x
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                n = (r + dr, c + dc)
                if n == x or n not in allowed:
                    continue
                if dr and dc:
                    if (r + dr, c) not in allowed or (r, c + dc) not in allowed:
                        continue
                    step = diagonal
                else:
                    step = straight
                if d + step < best.get(n, math.inf):
                    best[n], via[n] = d + step, x
                    heapq.heappush(heap, (d + step + h(n), d + step, n))
    raise AssertionError(f"no way from {source} to {target} inside the given cells")

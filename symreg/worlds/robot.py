"""The free space a round robot can use (``symreg import ros --robot-radius``).

A SLAM map marks as free many cells no robot can stand on: single pixels inside wall lines,
slivers behind furniture, gaps between two wall segments narrower than the robot. Left in,
each becomes a region without a passage, and a label or start put on one makes a world whose
task is impossible. A robot of radius R can stand on a cell when the disc of radius R about
its centre is free: the cell's clearance (from its centre to the nearest wall cell's edge) is
at least R. The free space kept is what the robot's disc covers standing on such cells. Each
covered cell has a nearest cell to stand on; where two cells side by side have nearest
standing cells that the robot cannot move between nearby (another component, or no way over
standing cells within twice their distance), the discs meet from the two sides of an opening
narrower than the robot: both cells become wall (no standing cell does), and so do the pieces
this cuts off from every standing cell. So
the free space kept joins only what the robot can move between, and a gap narrower than the
robot is no shortcut.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from symreg.words import plural
from symreg.worlds.grid import Cell, Grid, mask_rows


@dataclass(frozen=True)
class Fit:
    """What fitting the robot removed: whole free components it cannot stand in (specks) and
    their cells, the other free cells it cannot reach, and the openings too narrow for it
    (one cell of each, row-major)."""

    grid: Grid
    specks: int = 0
    speck_cells: int = 0
    unreachable_cells: int = 0
    narrow_openings: list[Cell] = field(default_factory=list)


def fit_robot(grid: Grid, resolution: float, radius: float) -> Fit:
    """The free space of ``grid`` (cells ``resolution`` metres wide) that a robot of
    ``radius`` metres can use, by the rule of the module docstring (0: all of it)."""
    import numpy as np
    from scipy import ndimage

    free = grid.free_array()
    if radius <= 0 or not free.any():
        return Fit(grid)
    clearance = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] - 0.5
    stand = free & (clearance * resolution >= radius)
    places, _ = ndimage.label(stand)
    far, (rows, cols) = ndimage.distance_transform_edt(~stand, return_indices=True)
    covered = free & (far <= radius / resolution + 0.5) & stand.any()
    meets = np.zeros(free.shape, dtype=bool)
    for dr, dc in ((0, 1), (1, 0)):
        h, w = free.shape[0] - dr, free.shape[1] - dc
        r, c = np.nonzero(covered[:h, :w] & covered[dr:, dc:]
                          & ((rows[:h, :w] - rows[dr:, dc:]) ** 2
                             + (cols[:h, :w] - cols[dr:, dc:]) ** 2 > 4))
        for x, y in zip(zip(r.tolist(), c.tolist()), zip((r + dr).tolist(), (c + dc).tolist())):
            if _apart(stand, places, (int(rows[x]), int(cols[x])), (int(rows[y]), int(cols[y]))):
                meets[x] = meets[y] = True
    kept = covered & ~meets
    parts, _ = ndimage.label(kept)
    kept &= np.isin(parts, np.unique(parts[stand]))
    components, _ = ndimage.label(free)
    speck = free & ~np.isin(components, np.unique(components[stand]))
    openings, _ = ndimage.label(meets, np.ones((3, 3), dtype=bool))
    firsts = sorted((int(r.start), int(c.start)) for r, c in ndimage.find_objects(openings))
    return Fit(Grid(grid.name, mask_rows(kept), grid.path, grid.first_line),
               len(np.unique(components[speck])), int(speck.sum()),
               int((free & ~kept & ~speck & ~meets).sum()), firsts)


def _apart(stand, places, a: Cell, b: Cell) -> bool:
    """Whether the robot standing on ``a`` cannot reach ``b`` nearby: another component, or no
    way over standing cells of at most twice their distance (steps of one cell, diagonals
    too) joins them."""
    if places[a] != places[b]:
        return True
    h, w = stand.shape
    seen, frontier = {a}, [a]
    for _ in range(2 * max(abs(a[0] - b[0]), abs(a[1] - b[1])) + 2):
        step = []
        for r, c in frontier:
            for n in ((r + i, c + j) for i in (-1, 0, 1) for j in (-1, 0, 1)):
                if n not in seen and 0 <= n[0] < h and 0 <= n[1] < w and stand[n]:
                    seen.add(n)
                    step.append(n)
        if b in seen:
            return False
        frontier = step
    return True


def describe(fit: Fit, radius: float, where) -> str | None:
    """What the import says about the robot's fit (``where``: a cell's place as text), or
    None when nothing was removed."""
    parts = []
    if fit.specks:
        parts.append(f"{plural(fit.specks, 'free area')} too small for it "
                     f"({plural(fit.speck_cells, 'cell')}: specks, slivers)")
    if fit.narrow_openings:
        shown = ", ".join(where(x) for x in fit.narrow_openings[:5])
        more = len(fit.narrow_openings) - 5
        parts.append(f"{plural(len(fit.narrow_openings), 'opening')} narrower than it (at "
                     f"{shown}{f' and {more} more' if more > 0 else ''})")
    if fit.unreachable_cells:
        parts.append(f"{plural(fit.unreachable_cells, 'free cell')} in corners it cannot reach")
    if not parts:
        return None
    return (f"a robot of radius {radius:g} m (--robot-radius) fits through every other "
            f"opening; left out as walls: " + "; ".join(parts))


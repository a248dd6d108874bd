"""The free space a round robot can use (``symreg import ros --robot-radius``).

A SLAM map marks as free many cells no robot can stand on: single pixels inside wall lines,
slivers behind furniture, gaps between two wall segments narrower than the robot. Left in,
each becomes a region without a passage, and a label or start put on one makes a world whose
task is impossible. A robot of radius R can stand on a cell when the disc of radius R about
its centre is free: the cell's clearance (from its centre to the nearest wall cell's edge) is
at least R. The free space kept is what the robot's disc covers standing on such cells, each
cell given to the nearest place it can stand; where two places it cannot move between (two
components of the cells it can stand on) meet, at an opening narrower than the robot, their
cells that touch become wall. So the components of the free space kept are the places the
robot can move between.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from symreg.worlds.grid import Cell, Grid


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
    stands, count = ndimage.label(free & (clearance * resolution >= radius))
    if count:
        far, (rows, cols) = ndimage.distance_transform_edt(stands == 0, return_indices=True)
        place = np.where(free & (far <= radius / resolution + 0.5), stands[rows, cols], 0)
    else:
        place = np.zeros(free.shape, dtype=np.int32)
    meets = np.zeros(free.shape, dtype=bool)
    openings: dict[tuple[int, int], Cell] = {}      # two places -> the first cell they meet at
    for near, beyond, dr, dc in ((place[:, :-1], place[:, 1:], 0, 1),
                                 (place[:-1, :], place[1:, :], 1, 0)):
        r, c = np.nonzero((near != beyond) & (near > 0) & (beyond > 0))
        meets[r, c] = meets[r + dr, c + dc] = True
        for a, b, x in zip(near[r, c].tolist(), beyond[r, c].tolist(), zip(r.tolist(), c.tolist())):
            key = (min(a, b), max(a, b))
            openings[key] = min(openings.get(key, x), x)
    kept = (place > 0) & ~meets
    components, _ = ndimage.label(free)
    speck = free & ~np.isin(components, np.unique(components[stands > 0]))
    rows = tuple("".join("." if k else "@" for k in line) for line in kept.tolist())
    return Fit(Grid(grid.name, rows, grid.path, grid.first_line),
               len(np.unique(components[speck])), int(speck.sum()),
               int((free & ~kept & ~speck).sum()), sorted(openings.values()))


def describe(fit: Fit, radius: float, where) -> str | None:
    """What the import says about the robot's fit (``where``: a cell's place as text), or
    None when nothing was removed."""
    parts = []
    if fit.specks:
        parts.append(f"{fit.specks} speck{'s' if fit.specks != 1 else ''} of free space too "
                     f"small for the robot ({fit.speck_cells} cells)")
    if fit.narrow_openings:
        shown = ", ".join(where(x) for x in fit.narrow_openings[:5])
        more = len(fit.narrow_openings) - 5
        parts.append(f"{len(fit.narrow_openings)} opening"
                     f"{'s' if len(fit.narrow_openings) != 1 else ''} narrower than the robot "
                     f"(at {shown}{f' and {more} more' if more > 0 else ''})")
    if fit.unreachable_cells:
        parts.append(f"{fit.unreachable_cells} free cells in corners it cannot reach")
    if not parts:
        return None
    return (f"a robot of radius {radius:g} m (--robot-radius) fits through the other openings; "
            f"left out as walls: " + "; ".join(parts))


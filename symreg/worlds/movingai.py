"""MovingAI grid maps as topological worlds (``symreg import movingai``).

A MovingAI map (the 2D pathfinding benchmarks of movingai.com) is four header lines, ``type
octile``, ``height H``, ``width W``, ``map``, then H rows of W characters: ``.``, ``G`` and ``S``
are passable, ``@``, ``O``, ``T`` and ``W`` are not. It is cut into rooms, corridors and doorways
by ``grid.decompose`` with the ``runs`` measure: a free cell is narrow when the free run through
it, across its row or down its column, is at most ``narrow`` cells long. By default the width
is chosen from the map: the largest of 4, 3, 2, 1 at which the rooms hold at least a third of
the free cells (the doorways of the room maps are 1-2 cells wide, the corridors of the mazes 2
or 4, the passages between the dungeon's chambers 2-4; a room map with rooms of 3x3 cells needs
2). A passage costs ``cell_cost`` per straight step and ``round(cell_cost * sqrt 2)`` per
diagonal one (docs/real-maps.md).
"""

from __future__ import annotations

import math
from pathlib import Path

from symreg.worlds import WHERE_POSSIBLE
from symreg.errors import FileError, SpecError, SymregError
from symreg.runtime.progress import SILENT, Progress
from symreg.worlds.grid import BLOCKED, PASSABLE, Cell, Decomposition, Grid, decompose
from symreg.worlds.mapworld import Imported, srg_text as world_text, to_world

NARROW = 4
CELL_COST = 10


# ----- the map file ------------------------------------------------------------------------------
def parse_map(text: str, path: str = "<map>") -> Grid:
    """A ``Grid`` from MovingAI text; a ``SpecError`` at the offending line otherwise."""
    lines = text.split("\n")
    lines = [line[:-1] if line.endswith("\r") else line for line in lines]
    if lines[-1] == "":      # the final newline
        lines.pop()

    def error(number: int, message: str, column: int = 1) -> SpecError:
        source = lines[number - 1] if number <= len(lines) else ""
        return SpecError(message, path, number, column, source)

    def header(number: int, word: str) -> str:
        line = lines[number - 1] if number <= len(lines) else ""
        parts = line.split()
        if len(parts) != 2 or parts[0] != word:
            expected = {"type": "`type octile`", "height": "`height H`",
                        "width": "`width W`"}[word]
            raise error(number, f"not a MovingAI map: line {number} should be {expected}")
        return parts[1]

    if header(1, "type") != "octile":
        raise error(1, "not a MovingAI map of type octile (the only type of the 2D benchmarks)")
    size = {}
    for number, word in ((2, "height"), (3, "width")):
        value = header(number, word)
        if not value.isdigit() or int(value) == 0:
            raise error(number, f"the {word} must be a positive integer (got `{value}`)",
                        len(word) + 2)
        size[word] = int(value)
    if len(lines) < 4 or lines[3].strip() != "map":
        raise error(4, "not a MovingAI map: line 4 should be `map`")
    height, width = size["height"], size["width"]
    rows = lines[4:4 + height]
    for r, row in enumerate(rows):
        number = r + 5
        bad = next((c for c, ch in enumerate(row) if ch not in PASSABLE + BLOCKED), None)
        if bad is not None and bad < width:
            raise error(number, f"unknown map character {row[bad]!r} (passable: . G S; "
                                f"blocked: @ O T W)", bad + 1)
        if len(row) != width:
            raise error(number, f"row {r} has {len(row)} characters, the header says width "
                                f"{width}", min(len(row), width) + 1)
    if len(rows) < height:
        raise error(len(lines) + 1, f"the map has {len(rows)} rows, the header says height "
                                    f"{height}")
    extra = next((4 + height + i for i, line in enumerate(lines[4 + height:]) if line.strip()),
                 None)
    if extra is not None:
        raise error(extra + 1, f"more rows than the header's height {height}")
    return Grid(Path(path).stem, tuple(rows), path, 5)


BUNDLED = Path(__file__).resolve().parents[2] / "maps"


def find_map(name: str | Path) -> Path:
    """A map file: ``name`` itself when it exists, else the bundled map of that name in the
    source tree's maps folder (the benchmark's sizes name them, e.g. ``room-64-64-8``)."""
    path = Path(name)
    if path.is_file():
        return path
    bundled = BUNDLED / f"{name}.map"
    if bundled.is_file():
        return bundled
    raise SymregError(f"no map {name!r}: neither a file nor one of the maps in {BUNDLED}")


def read_map(path: str | Path) -> Grid:
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        raise FileError(f"cannot read the map: {error.strerror}", str(path)) from None
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise SpecError("not a MovingAI map: not an ASCII text file", str(path), 1, 1) from None
    return parse_map(text, str(path))


def choose_narrow(grid: Grid) -> int:
    """The default width: the largest of ``NARROW``, ..., 1 whose decomposition is not
    degenerate (``Decomposition.degenerate``), else ``NARROW``."""
    for width in range(NARROW, 0, -1):
        if decompose(grid, "runs", width).degenerate() is None:
            return width
    return NARROW


def decompose_map(grid: Grid, narrow: int | None = None, cell_cost: int = CELL_COST,
                  progress: Progress = SILENT) -> Decomposition:
    """The decomposition of a MovingAI grid (``narrow``: None chooses it from the map)."""
    if cell_cost < 1:
        raise SymregError(f"the cell cost must be at least 1 (got {cell_cost})")
    width = choose_narrow(grid) if narrow is None else narrow
    return decompose(grid, "runs", width, (cell_cost, round(cell_cost * math.sqrt(2))),
                     progress=progress)


def import_map(path: str | Path, *, doors: int | str = "all", seed: int = 0,
               task: str = "F goal", labels: dict[str, Cell] | None = None,
               start: Cell | None = None, cell_cost: int = CELL_COST,
               narrow: int | None = None, where_possible: bool = WHERE_POSSIBLE,
               progress: Progress = SILENT) -> Imported:
    """Read, decompose and build (see ``grid.decompose`` and ``mapworld.to_world``)."""
    return to_world(decompose_map(read_map(path), narrow, cell_cost, progress), doors, seed,
                    task, labels, start, where_possible)


def srg_text(imported: Imported) -> str:
    """The world as ``.srg``, with its doors' cells and the map in comments."""
    grid = imported.decomposition.grid
    return world_text(imported, f"# imported from the MovingAI map {Path(grid.path).name}: "
                                f"regions are its rooms, corridors and doorways "
                                f"(narrow: {imported.decomposition.width:g} cells; "
                                f"symreg/worlds/movingai.py)\n")

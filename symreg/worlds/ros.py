"""ROS occupancy maps (map_server / Nav2, what ``map_saver`` writes) as worlds
(``symreg import ros MAP.yaml``; docs/real-maps.md).

The YAML names ``image`` (PGM or PNG, relative to the YAML), ``resolution`` (metres per pixel),
``origin`` ([x, y, yaw] of the lower-left pixel in the map frame; image row 0 is the top, so
rows flip), ``occupied_thresh``, ``free_thresh``, ``negate`` and ``mode``. A pixel's occupancy is
p = (255 - x) / 255 (x / 255 with ``negate``); in ``trinary`` and ``scale`` mode p >
occupied_thresh is a wall, p < free_thresh is free and anything between is unknown; in ``raw``
mode the pixel is the occupancy in percent (over 100: unknown). Unknown cells are walls unless
``unknown="free"``. The grid is then cut by ``grid.decompose`` at a door width given in metres,
by the ``watershed`` measure (the rooms of an open plan, split where they narrow) or the
``discs`` one, and passages cost their octile length in centimetres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

from symreg.worlds import WHERE_POSSIBLE
from symreg.errors import FileError, SpecError, SymregError
from symreg.runtime.progress import SILENT, Progress
from symreg.worlds.grid import Cell, Decomposition, Grid, decompose, mask_rows
from symreg.worlds.mapworld import Imported, srg_text as world_text, to_world
from symreg.worlds.robot import describe, fit_robot

DOOR_WIDTH = 1.0      # metres: a doorway of ROS maps is 0.8-1 m
MIN_ROOM = 2.5        # square metres
ROBOT_RADIUS = 0.1    # metres: Nav2's robot_radius for a TurtleBot3 Burger
SEGMENTS = ("watershed", "discs")   # grid.MEASURES that suit ROS maps; the first is the default
COST_PER_METRE = 100  # passages cost centimetres
MODES = ("trinary", "scale", "raw")

Point = tuple[float, float]


@dataclass(frozen=True)
class RosMap:
    """A ROS map: its grid ('.' free, '@' not) and where its cells are in the map frame;
    ``image``: the grid as the image has it, before the robot was fitted (``robot.py``)."""

    grid: Grid
    resolution: float
    origin: tuple[float, float, float]
    yaml_path: str
    image: Grid | None = None

    def cell_at(self, point: Point) -> Cell:
        """The cell whose square holds ``point`` (map frame, metres)."""
        ox, oy, yaw = self.origin
        dx, dy = point[0] - ox, point[1] - oy
        u = math.cos(yaw) * dx + math.sin(yaw) * dy
        v = -math.sin(yaw) * dx + math.cos(yaw) * dy
        return self.grid.height - 1 - math.floor(v / self.resolution), \
            math.floor(u / self.resolution)

    def point_of(self, cell: Cell) -> Point:
        """The centre of ``cell`` in the map frame."""
        ox, oy, yaw = self.origin
        u = (cell[1] + 0.5) * self.resolution
        v = (self.grid.height - cell[0] - 0.5) * self.resolution
        return (ox + math.cos(yaw) * u - math.sin(yaw) * v,
                oy + math.sin(yaw) * u + math.cos(yaw) * v)

    def free_cell(self, point: Point, what: str) -> Cell:
        """The cell of ``point``, which must be in the map and free."""
        cell = self.cell_at(point)
        x, y = point
        if not (0 <= cell[0] < self.grid.height and 0 <= cell[1] < self.grid.width):
            raise SymregError(f"the point ({x:g}, {y:g}) of the {what} is outside the map "
                              f"{self.yaml_path}")
        if not self.grid.free(cell):
            why = ("free space too small for the robot (--robot-radius)"
                   if self.image is not None and self.image.free(cell) else "not free space")
            raise SymregError(f"the point ({x:g}, {y:g}) of the {what} is {why} in "
                              f"{self.yaml_path} (cell row {cell[0]}, col {cell[1]})")
        return cell

    def where(self, cell: Cell) -> str:
        """A cell as a point of the map frame, for messages."""
        x, y = self.point_of(cell)
        return f"({x:.2f}, {y:.2f})"


def read_ros(path: str | Path, unknown: str = "wall") -> RosMap:
    """The map of a map_server YAML file; a ``SpecError`` at the offending line otherwise."""
    import yaml

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise FileError(f"cannot read the map: {error.strerror}", str(path)) from None
    except UnicodeDecodeError:
        raise FileError("not a map YAML file but binary data (an image?): give the YAML file "
                        "that map_saver wrote beside the image", str(path)) from None
    lines = text.splitlines()

    def error(message: str, line: int, column: int = 1) -> SpecError:
        return SpecError(message, str(path), line, column,
                         lines[line - 1] if 0 < line <= len(lines) else "")

    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as problem:
        mark = getattr(problem, "problem_mark", None) or getattr(problem, "context_mark", None)
        reason = getattr(problem, "problem", None) or "not YAML"
        raise error(f"not a map YAML file: {reason}", mark.line + 1 if mark else 1,
                    mark.column + 1 if mark else 1) from None
    if not isinstance(data, dict) or node is None:
        raise error("not a map YAML file: it should be a mapping with `image`, `resolution` "
                    "and `origin`", 1)
    where = {str(k.value): (v.start_mark.line + 1, v.start_mark.column + 1)
             for k, v in node.value}

    def field(name: str, default=None):
        if name in data:
            return data[name], where[name]
        if default is None:
            raise error(f"the map YAML has no `{name}`", 1)
        return default, (1, 1)

    def number(name: str, value, at, low: float, high: float, what: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not low <= value <= high or (name == "resolution" and value == 0):
            raise error(f"`{name}` must be {what} (got {value!r})", *at)
        return float(value)

    image, at = field("image")
    if not isinstance(image, str) or not image:
        raise error(f"`image` must be a file name (got {image!r})", *at)
    image_at = at
    value, at = field("resolution")
    resolution = number("resolution", value, at, 0, math.inf, "a positive number of metres")
    origin, at = field("origin")
    if not (isinstance(origin, list) and len(origin) == 3 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in origin)):
        raise error(f"`origin` must be [x, y, yaw] (got {origin!r})", *at)
    thresholds = {}
    for name, default in (("occupied_thresh", 0.65), ("free_thresh", 0.196)):
        value, at = field(name, default)
        thresholds[name] = number(name, value, at, 0, 1, "between 0 and 1")
    if thresholds["free_thresh"] > thresholds["occupied_thresh"]:
        raise error("`free_thresh` must not exceed `occupied_thresh`",
                    *where.get("free_thresh", (1, 1)))
    negate, at = field("negate", 0)
    if negate not in (0, 1) or isinstance(negate, float):
        raise error(f"`negate` must be 0 or 1 (got {negate!r})", *at)
    mode, at = field("mode", "trinary")
    if mode not in MODES:
        raise error(f"`mode` must be trinary, scale or raw (got {mode!r})", *at)
    rows = _occupancy(path.parent / image, image_at, error, bool(negate), mode,
                      thresholds["occupied_thresh"], thresholds["free_thresh"], unknown)
    grid = Grid(path.stem if path.stem != "map" else path.parent.name or "map", rows,
                str(path), None)
    return RosMap(grid, resolution, tuple(float(v) for v in origin), str(path))


def _occupancy(image: Path, at, error, negate: bool, mode: str, occupied: float, free: float,
               unknown: str) -> tuple[str, ...]:
    """The image's rows as '.' (free) and '@' (wall; unknown too unless ``unknown`` is free)."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(image) as img:
            if img.mode in ("RGB", "RGBA", "LA", "P", "PA"):
                pixels = np.asarray(img.convert("RGB"), dtype=float).mean(axis=2)
            else:
                pixels = np.asarray(img.convert("L"), dtype=float)
    except FileNotFoundError:
        raise error(f"the image {image} does not exist", *at) from None
    except (OSError, UnidentifiedImageError) as problem:
        raise error(f"cannot read the image {image}: {problem}", *at) from None
    if mode == "raw":
        p = pixels / 100
        known = pixels <= 100
    else:
        p = pixels / 255 if negate else (255 - pixels) / 255
        known = np.ones(pixels.shape, dtype=bool)
    is_free = known & (p < free)
    if unknown == "free":
        is_free |= ~(known & (p > occupied))
    return mask_rows(is_free)


def decompose_ros(ros: RosMap, door_width: float = DOOR_WIDTH, min_room: float = MIN_ROOM,
                  segment: str = SEGMENTS[0], per_gap: bool = False,
                  progress: Progress = SILENT) -> Decomposition:
    """Rooms and doorways of a ROS map: ``door_width`` in metres (openings at most this wide are
    doorways), ``min_room`` in square metres (smaller pockets are not rooms), ``segment`` one
    of ``SEGMENTS``, ``per_gap``: a door for every gap (``grid.decompose``)."""
    if segment not in SEGMENTS:
        raise SymregError(f"--segment takes {' or '.join(SEGMENTS)} (got {segment!r})")
    if not door_width > 0:
        raise SymregError(f"the door width must be positive (got {door_width:g} m)")
    if not min_room >= 0:
        raise SymregError(f"the smallest room must be at least 0 m² (got {min_room:g})")
    width = max(1.0, door_width / ros.resolution)
    step = COST_PER_METRE * ros.resolution
    return decompose(ros.grid, segment, width, (step, step * math.sqrt(2)),
                     round(min_room / ros.resolution ** 2), per_gap, progress)


def no_room(ros: RosMap, door_width: float, min_room: float) -> str:
    """Why the map has no room, with the widest free space and what to try."""
    import numpy as np
    from scipy import ndimage

    clearance = ndimage.distance_transform_edt(np.pad(ros.grid.free_array(), 1))[1:-1, 1:-1]
    widest = int(clearance.max())
    at = ros.where(tuple(int(v) for v in np.unravel_index(clearance.argmax(), clearance.shape)))
    across = f"the widest is {(2 * widest - 1) * ros.resolution:g}-" \
             f"{2 * widest * ros.resolution:g} m across, at {at}"
    narrower = f"--door-width {(2 * widest - 2) * ros.resolution:g} or less"
    if widest > math.floor((max(1.0, door_width / ros.resolution) + 1) / 2):
        return (f"no room: the free spaces wider than the door width {door_width:g} m are each "
                f"smaller than --min-room {min_room:g} m² ({across}); try a smaller --min-room")
    if widest < 2:
        return (f"no room: no free space is wider than the door width {door_width:g} m "
                f"({across}), and at this resolution none is wide enough for a room")
    return (f"no room: no free space is wider than the door width {door_width:g} m ({across}); "
            f"try {narrower}")


def import_ros(path: str | Path, *, doors: int | str = "all", seed: int = 0,
               task: str = "F goal", labels: dict[str, Point] | None = None,
               start: Point | None = None, door_width: float = DOOR_WIDTH,
               min_room: float = MIN_ROOM, unknown: str = "wall",
               where_possible: bool = WHERE_POSSIBLE, segment: str = SEGMENTS[0],
               robot_radius: float = ROBOT_RADIUS, per_gap: bool = False,
               progress: Progress = SILENT) -> tuple[Imported, RosMap]:
    """Read, fit the robot, decompose and build; ``labels`` and ``start`` are points of the
    map frame."""
    if not robot_radius >= 0:
        raise SymregError(f"the robot radius must be at least 0 m (got {robot_radius:g})")
    image = read_ros(path, unknown)
    fit = fit_robot(image.grid, image.resolution, robot_radius)
    ros = replace(image, grid=fit.grid, image=image.grid)
    cells = {name: ros.free_cell(point, f"label {name}") for name, point in (labels or {}).items()}
    first = ros.free_cell(start, "start") if start is not None else None
    if not ros.grid.free_array().any():
        raise SymregError(f"{ros.yaml_path}: the map has no free space a robot of radius "
                          f"{robot_radius:g} m fits in (--robot-radius)")
    dec = decompose_ros(ros, door_width, min_room, segment, per_gap, progress)
    imported = to_world(dec, doors, seed, task, cells, first, where_possible)
    if not any(a.kind == "room" for a in dec.areas):
        imported.warning = no_room(ros, door_width, min_room)
    fitted = describe(fit, robot_radius, ros.where)
    if fitted:
        imported.remarks.append(fitted)
    return imported, ros


def srg_text(imported: Imported, ros: RosMap) -> str:
    """The world as ``.srg``, with the frame, the doors' cells and the map in comments."""
    x0, y0 = ros.point_of((ros.grid.height - 1, 0))
    return world_text(imported, (
        f"# imported from the ROS map {Path(ros.yaml_path).name}: regions are its rooms, "
        f"corridors and doorways (door width {imported.decomposition.width * ros.resolution:g} m;"
        f" symreg/worlds/ros.py)\n"
        f"# costs are centimetres; region names and `at` give grid cells: cell (row r, col c) is"
        f" {ros.resolution:g} m square, row 0 at the top of the image, and its centre is at "
        f"(x, y) = ({x0:g} + {ros.resolution:g} c, {y0:g} + {ros.resolution:g} "
        f"({ros.grid.height - 1} - r)) m in the map frame"
        + (f" rotated by yaw {ros.origin[2]:g} about the origin" if ros.origin[2] else "")
        + "\n"))

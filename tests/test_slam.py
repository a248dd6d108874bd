"""ROS SLAM maps: every import keeps the decomposition's promise or refuses in one sentence.

On random occupancy grids (rooms of any size, corridors, pillars, specks, unknown cells,
negated, at several resolutions, door widths, room sizes and robot radii) ``import_ros``
either raises a ``SymregError`` of one sentence or gives a world where the free space's
components are the regions' components with every door open, no region lacks a passage
unless it is its whole component, and the start and every label are in one component.
"""

from __future__ import annotations

import random
from collections import deque
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from symreg.errors import SymregError
from symreg.worlds.ros import import_ros

FREE, WALL, UNKNOWN = 254, 0, 205
ROOM_MAP = Path(__file__).resolve().parent.parent / "maps" / "room-64-64-8.map"


def write_ros(folder: Path, pixels, resolution: float, negate: bool = False) -> Path:
    """``pixels`` (rows of 0..255) as ``map.pgm`` with its ``map.yaml`` in ``folder``."""
    pixels = np.asarray(pixels, dtype=np.uint8)
    Image.fromarray(255 - pixels if negate else pixels).save(folder / "map.pgm")
    path = folder / "map.yaml"
    path.write_text(f"image: map.pgm\nresolution: {resolution}\norigin: [0.0, 0.0, 0.0]\n"
                    f"negate: {int(negate)}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return path


def room_grid(rows: int, cols: int, room: int, door: int) -> np.ndarray:
    """``rows`` x ``cols`` rooms of ``room`` cells a side, walls one cell thick, a doorway of
    ``door`` cells in the middle of every inner wall."""
    size = lambda n: n * (room + 1) + 1
    pixels = np.full((size(rows), size(cols)), FREE, dtype=np.uint8)
    pixels[::room + 1, :] = WALL
    pixels[:, ::room + 1] = WALL
    first = 1 + (room - door) // 2
    for k in range(1, rows):          # the doorways in the walls between rows of rooms
        for c in range(cols):
            pixels[k * (room + 1), c * (room + 1) + first:c * (room + 1) + first + door] = FREE
    for k in range(1, cols):
        for r in range(rows):
            pixels[r * (room + 1) + first:r * (room + 1) + first + door, k * (room + 1)] = FREE
    return pixels


@st.composite
def occupancy(draw) -> np.ndarray:
    """A random SLAM-like image: rows and columns of rooms of random sizes (thin ones are
    corridors), walls 1-2 cells thick with gaps of random widths, pillars, specks of free
    space inside walls and of wall inside rooms, and blocks of unknown cells."""
    heights = draw(st.lists(st.integers(1, 12), min_size=1, max_size=4))
    widths = draw(st.lists(st.integers(1, 12), min_size=1, max_size=4))
    wall = draw(st.integers(1, 2))
    edges = lambda sizes: np.cumsum([0] + [s + wall for s in sizes])
    rs, cs = edges(heights), edges(widths)
    pixels = np.full((rs[-1] + wall, cs[-1] + wall), FREE, dtype=np.uint8)
    for r in rs:
        pixels[r:r + wall, :] = WALL
    for c in cs:
        pixels[:, c:c + wall] = WALL
    h, w = pixels.shape
    for _ in range(draw(st.integers(0, 8))):       # gaps in the walls, pillars, unknown blocks
        r, c = draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1))
        dr, dc = draw(st.integers(1, 6)), draw(st.integers(1, 6))
        pixels[r:r + dr, c:c + dc] = draw(st.sampled_from((FREE, FREE, WALL, UNKNOWN)))
    for _ in range(draw(st.integers(0, 6))):       # specks
        r, c = draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1))
        pixels[r, c] = FREE if pixels[r, c] != FREE else WALL
    return pixels


@st.composite
def imports(draw) -> dict:
    return {"resolution": draw(st.sampled_from((0.05, 0.1, 0.25, 0.5))),
            "negate": draw(st.booleans()),
            "door_width": draw(st.sampled_from((0.1, 0.3, 0.5, 1.0, 2.0))),
            "min_room": draw(st.sampled_from((0.0, 0.01, 0.5, 2.5))),
            "segment": draw(st.sampled_from(("watershed", "watershed", "discs"))),
            "robot_radius": draw(st.sampled_from((0.0, 0.1, 0.3))),
            "unknown": draw(st.sampled_from(("wall", "free"))),
            "per_gap": draw(st.booleans())}


def check_import(folder: Path, pixels: np.ndarray, options: dict, places) -> None:
    """Import with ``options`` and the label and start at the cells ``places`` (their
    points); a refusal must be one sentence, anything else keeps the promise."""
    options = dict(options)
    res = options.pop("resolution")
    if options["segment"] == "discs":
        options["per_gap"] = False
    path = write_ros(folder, pixels, res, options.pop("negate"))
    h = pixels.shape[0]
    point = lambda cell: ((cell[1] + 0.5) * res, (h - cell[0] - 0.5) * res)
    start, goal = places
    try:
        imported, _ = import_ros(path, labels={"goal": point(goal)}, start=point(start),
                                 **options)
    except SymregError as error:
        assert "\n" not in str(error), str(error)
        return
    keeps_the_promise(imported)


def keeps_the_promise(imported) -> None:
    dec, world = imported.decomposition, imported.world
    free = set(dec.grid.free_cells())
    region = dec.region_of()
    assert sorted(region) == sorted(free), "the regions do not partition the free cells"
    assert sum(len(a.cells) for a in dec.areas) == len(free), "a cell in two regions"
    for area in dec.areas:
        assert len(_components(area.cells)) == 1, f"{area.name} is not connected"
    joined: dict[int, set[int]] = {i: set() for i in range(len(dec.areas))}
    for p in dec.passages:
        joined[p.a].add(p.b)
        joined[p.b].add(p.a)
    of_area = _graph_components(joined)
    for component in _components(free):
        areas = {region[x] for x in component}
        assert len({of_area[i] for i in areas}) == 1, "a free component in several parts"
        assert areas == {i for i in of_area if of_area[i] == of_area[region[min(component)]]}, \
            "regions joined by passages that are not joined in the map"
        lonely = [i for i in areas if not joined[i]]
        assert not lonely or areas == set(lonely), "a region without a passage in a larger part"
    index = {a.name: i for i, a in enumerate(dec.areas)}
    start = of_area[index[world.start]]
    assert all(of_area[index[r.name]] == start for r in world.regions if r.labels)


def _components(cells) -> list[set]:
    todo, out = set(cells), []
    while todo:
        first = todo.pop()
        comp, queue = {first}, deque([first])
        while queue:
            r, c = queue.popleft()
            for n in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                if n in todo:
                    todo.discard(n)
                    comp.add(n)
                    queue.append(n)
        out.append(comp)
    return out


def _graph_components(joined: dict[int, set[int]]) -> dict[int, int]:
    label: dict[int, int] = {}
    for s in joined:
        if s not in label:
            label[s], todo = s, [s]
            while todo:
                for y in joined[todo.pop()]:
                    if y not in label:
                        label[y] = s
                        todo.append(y)
    return label


def _places(draw, pixels: np.ndarray):
    free = list(zip(*np.nonzero(pixels == FREE)))
    return tuple(tuple(map(int, draw(st.sampled_from(free)))) for _ in range(2))


def _keep_the_promise(tmp_path, pixels, options, data) -> None:
    if (pixels == FREE).any():
        check_import(tmp_path, pixels, options, _places(data.draw, pixels))


@settings(max_examples=60)
@given(occupancy(), imports(), st.data())
def test_random_slam_maps_keep_the_promise(tmp_path, pixels, options, data):
    _keep_the_promise(tmp_path, pixels, options, data)


@pytest.mark.slow
@settings(max_examples=1000)
@given(occupancy(), imports(), st.data())
def test_random_slam_maps_keep_the_promise_long(tmp_path, pixels, options, data):
    _keep_the_promise(tmp_path, pixels, options, data)


# ----- the cases of the user trial ---------------------------------------------------------------
def room_map_pixels() -> np.ndarray:
    """maps/room-64-64-8.map as an image: free 254, wall 0."""
    rows = ROOM_MAP.read_text().split("\n")[4:68]
    return np.array([[FREE if ch == "." else WALL for ch in row] for row in rows], dtype=np.uint8)


def test_room_map_at_a_quarter_metre_imports(tmp_path, cli):
    """room-64-64-8 as a ROS map at 0.25 m a cell, default options: it used to end in an
    AssertionError from ``octile_path`` (exit 1); now its 7 x 7 cell rooms (1.75 m) are rooms."""
    path = write_ros(tmp_path, room_map_pixels(), 0.25)
    r = cli("import", "ros", path, "-o", tmp_path / "w.srg")
    assert r.code == 0 and "Traceback" not in r.err, r.err
    imported, _ = import_ros(path)
    keeps_the_promise(imported)
    assert sum(a.kind == "room" for a in imported.decomposition.areas) >= 56


@pytest.mark.parametrize("door", [0.05, 0.1, 0.15, 0.2, 0.3])
@pytest.mark.parametrize("room", [0.0, 0.01, 0.02, 0.05, 0.1])
def test_room_grid_at_five_centimetres(tmp_path, door, room):
    """The 32 x 32 room grid (8 x 8 rooms of 3 cells, doorways of one) at 0.05 m a cell, at 25
    door widths and room sizes, without the robot (its rooms are 15 cm wide): a door width of
    0.2 m used to crash; now each keeps the promise."""
    imported, _ = import_ros(write_ros(tmp_path, room_grid(8, 8, 3, 1), 0.05), door_width=door,
                             min_room=room, robot_radius=0)
    keeps_the_promise(imported)


def room_grid_32(seed: int) -> np.ndarray:
    """A 32 x 32 room grid as MovingAI's room-32-32-4 is drawn: 8 x 8 rooms of 3 cells, walls
    of one, and in 70 % of the walls between two rooms a one-cell doorway at a random place."""
    rng = random.Random(seed)
    pixels = np.full((33, 33), FREE, dtype=np.uint8)
    pixels[::4, :] = WALL
    pixels[:, ::4] = WALL
    for k in range(1, 8):
        for j in range(8):
            if rng.random() < 0.7:
                pixels[4 * k, 4 * j + 1 + rng.randrange(3)] = FREE
            if rng.random() < 0.7:
                pixels[4 * j + 1 + rng.randrange(3), 4 * k] = FREE
    return pixels


@pytest.mark.parametrize("seed", range(4))
def test_room_grid_at_half_a_metre_with_tiny_doors_and_rooms(tmp_path, seed):
    """Such a grid at 0.5 m a cell (rooms of 1.5 m, doorways of 0.5 m), ``--door-width 0.1
    --min-room 0.01``: the start's room used to get no passage although the map joins it to
    the room below (regret 0, the task impossible); now rooms that touch are joined."""
    imported, _ = import_ros(write_ros(tmp_path, room_grid_32(seed), 0.5), door_width=0.1,
                             min_room=0.01)
    keeps_the_promise(imported)
    dec = imported.decomposition
    start = next(i for i, a in enumerate(dec.areas) if a.name == imported.world.start)
    assert any(start in (p.a, p.b) for p in dec.passages)


def bookstore(tmp_path: Path) -> Path:
    """Two 2 m rooms joined by a 0.8 m doorway at 0.05 m a cell, inside a wall 0.2 m thick
    dotted with single free pixels (SLAM specks), one of them at (0.075, 2.325)."""
    pixels = np.pad(room_grid(1, 2, 40, 16), 3, constant_values=WALL)
    pixels[1, 1::5] = FREE
    return write_ros(tmp_path, pixels, 0.05)


def test_specks_are_not_regions(tmp_path, cli):
    """The specks are left out as walls (the import says how many), so the two rooms are the
    only regions; a goal on a speck is refused in one sentence."""
    path = bookstore(tmp_path)
    r = cli("import", "ros", path, "-o", tmp_path / "w.srg")
    assert r.code == 0, r.err
    assert "2 regions (2 rooms)" in r.err and "too small for it" in r.err, r.err
    r = cli("import", "ros", path, "--labels", "goal=0.075,2.325", "-o", tmp_path / "x.srg")
    assert r.code == 2 and "free space too small for the robot" in r.err, r.err
    assert len(r.err.strip().splitlines()) == 1 and not (tmp_path / "x.srg").exists()


def test_a_label_the_start_cannot_reach_is_named(tmp_path, cli):
    """Without the robot (radius 0) a speck is free space of its own: a goal there is refused,
    naming the label (it was accepted, and `solve` answered that the task was impossible)."""
    r = cli("import", "ros", bookstore(tmp_path), "--robot-radius", "0", "--labels",
            "goal=0.075,2.325", "--start=1,1", "-o", tmp_path / "w.srg")
    assert r.code == 2 and "the label goal" in r.err and "cannot be reached" in r.err, r.err
    assert not (tmp_path / "w.srg").exists()


def test_openings_narrower_than_the_robot_are_said(tmp_path, cli):
    """A 0.15 m gap between the two rooms (and a 0.8 m doorway): a robot of radius 0.1 m does
    not fit through the gap, and the import names where it is."""
    pixels = room_grid(1, 2, 40, 16)
    pixels[3:6, 41] = FREE
    path = write_ros(tmp_path, pixels, 0.05)
    r = cli("import", "ros", path, "-o", tmp_path / "w.srg")
    assert r.code == 0 and "1 opening narrower than it (at (2.08, 1.93))" in r.err, r.err
    imported, _ = import_ros(path)
    assert all(not imported.decomposition.grid.free((r, 41)) for r in (3, 4, 5))


def test_door_width_is_at_most(tmp_path):
    """--door-width 0.5 on 0.5 m openings (one cell at 0.5 m): they are doorways."""
    pixels = room_grid(2, 2, 3, 1)
    imported, _ = import_ros(write_ros(tmp_path, pixels, 0.5), door_width=0.5, min_room=1)
    assert [a.kind for a in imported.decomposition.areas] == ["room"] * 4
    assert imported.decomposition.doorways == 4


def test_no_room_says_the_widest_space_and_what_to_try(tmp_path, cli):
    """A 1.6 m square room at the defaults (door width 1 m, rooms of 2.5 m²)."""
    r = cli("import", "ros", write_ros(tmp_path, room_grid(1, 1, 32, 1), 0.05),
            "-o", tmp_path / "w.srg")
    assert r.code == 0
    warning = next(line for line in r.err.splitlines() if line.startswith("warning:"))
    assert "smaller than --min-room 2.5 m² (the widest is 1.55-1.6 m across" in warning
    assert warning.endswith("try a smaller --min-room")
    r = cli("import", "ros", write_ros(tmp_path, room_grid(1, 1, 32, 1), 0.05), "--door-width",
            "2", "--min-room", "1", "-o", tmp_path / "w.srg")
    warning = next(line for line in r.err.splitlines() if line.startswith("warning:"))
    assert "no free space is wider than the door width 2 m" in warning, warning
    assert "try --door-width 1.5 or less" in warning


def test_the_image_instead_of_the_yaml(tmp_path, cli):
    path = write_ros(tmp_path, room_grid(1, 1, 8, 1), 0.05).with_suffix(".pgm")
    r = cli("import", "ros", path, "-o", tmp_path / "w.srg")
    assert r.code == 2 and r.err.count("\n") == 1, r.err
    assert r.err.startswith(f"{path}: error: not a map YAML file but binary data"), r.err


def test_a_door_per_gap(tmp_path):
    """Two rooms whose wall has two gaps 0.5 m apart: by default (door width 1 m) one door
    stands for both; with ``per_gap`` each gap is a door of its own (a doorway region)."""
    pixels = room_grid(1, 2, 40, 1)
    pixels[1:-1, 41] = WALL
    pixels[10:20, 41] = pixels[30:40, 41] = FREE
    path = write_ros(tmp_path, pixels, 0.05)
    one, _ = import_ros(path)
    two, _ = import_ros(path, per_gap=True)
    assert one.decomposition.doorways == 1 and two.decomposition.doorways == 2
    assert [a.kind for a in two.decomposition.areas].count("doorway") == 1
    keeps_the_promise(two)


def test_import_has_limits_and_progress(tmp_path, cli, capsys):
    from symreg.runtime.progress import Progress

    path = bookstore(tmp_path)
    r = cli("import", "ros", path, "--max-memory", "1", "-o", tmp_path / "w.srg")
    assert r.code == 2 and "--max-memory 1 MiB is below" in r.err, r.err
    r = cli("import", "ros", path, "--timeout", "0.001", "-o", tmp_path / "w.srg")
    assert r.code == 2 and "the time limit of 0.001 s was reached" in r.err, r.err
    assert not (tmp_path / "w.srg").exists()
    r = cli("import", "movingai", ROOM_MAP, "--timeout", "0.001", "-o", tmp_path / "w.srg")
    assert r.code == 2 and "the time limit" in r.err and not (tmp_path / "w.srg").exists()
    capsys.readouterr()
    import_ros(path, progress=Progress(enabled=True))
    err = capsys.readouterr().err
    assert "rooms and doorways" in err and "passage lengths" in err


def test_the_front_door(tmp_path, cli):
    """``symreg.import_ros`` (and the two others) give what ``symreg.load`` reads from the
    file the command writes, and the decomposition."""
    import symreg

    path = bookstore(tmp_path)
    out = tmp_path / "w.srg"
    assert cli("import", "ros", path, "--labels", "goal=3,1", "-o", out).code == 0
    got = symreg.import_ros(path, labels={"goal": (3, 1)})
    assert got.spec.world == symreg.load(out).world and got.text == out.read_text()
    assert len(got.decomposition.areas) == 2 and " 2 regions (2 rooms)" in got.notes[0]
    assert symreg.solve(got.spec).regret is not None
    moving = symreg.import_movingai(ROOM_MAP, doors=4)
    assert moving.decomposition.doorways == 82 and moving.spec.world.doors
    graph = tmp_path / "g.graph"
    graph.write_text("p 3 3\ne 1 2 0.5 4\ne 2 3 1 2\ne 1 3 0.5 9\n")
    ctp = symreg.import_ctp(graph)
    assert ctp.decomposition is None and len(ctp.spec.world.regions) == 3


# ----- real SLAM maps (maps/SOURCES.md) ----------------------------------------------------------
ROS_MAPS = Path(__file__).resolve().parent.parent / "maps" / "ros"


@pytest.mark.parametrize("options", [{}, {"robot_radius": 0},
                                     pytest.param({"per_gap": True}, marks=pytest.mark.slow),
                                     pytest.param({"segment": "discs", "door_width": 2.0},
                                                  marks=pytest.mark.slow)])
@pytest.mark.parametrize("name", ["small_house", "bookstore", "turtlebot3_world"])
def test_real_slam_maps_keep_the_promise(name, options):
    imported, _ = import_ros(ROS_MAPS / name / "map.yaml", **options)
    keeps_the_promise(imported)


def test_bookstore_specks(tmp_path, cli):
    """The AWS bookstore's SLAM map: its 81 single free pixels inside wall lines used to be 81
    of its 89 regions; at the default robot they are left out, and a goal on one of them is
    refused (it used to be accepted, and `solve` said the task was impossible)."""
    path = ROS_MAPS / "bookstore" / "map.yaml"
    r = cli("import", "ros", path, "-o", tmp_path / "w.srg")
    assert r.code == 0 and "81 free areas too small for it (131 cells" in r.err, r.err
    assert r.err.startswith("bookstore: 10 regions (6 rooms, 2 corridors, 2 doorways)"), r.err
    imported, ros = import_ros(path, robot_radius=0)
    speck = next(a for a in imported.decomposition.areas if len(a.cells) == 1)
    x, y = ros.point_of(min(speck.cells))
    r = cli("import", "ros", path, "--labels", f"goal={x},{y}", "-o", tmp_path / "w.srg")
    assert r.code == 2 and "too small for the robot" in r.err, r.err


def test_turtlebot3_world_rooms():
    """The TurtleBot3 world (a hexagon with nine pillars): four rooms between the pillars,
    joined through the gaps between them."""
    imported, _ = import_ros(ROS_MAPS / "turtlebot3_world" / "map.yaml")
    dec = imported.decomposition
    assert [a.kind for a in dec.areas] == ["room"] * 4 and dec.doorways == 5

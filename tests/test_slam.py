"""ROS SLAM maps: every import keeps the decomposition's promise or refuses in one sentence.

On random occupancy grids (rooms of any size, corridors, pillars, specks, unknown cells,
negated, at several resolutions, door widths, room sizes and robot radii) ``import_ros``
either raises a ``SymregError`` of one sentence or gives a world where the free space's
components are the regions' components with every door open, no region lacks a passage
unless it is its whole component, and the start and every label are in one component.
"""

from __future__ import annotations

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


@settings(max_examples=60)
@given(occupancy(), imports(), st.data())
def test_random_slam_maps_keep_the_promise(tmp_path, pixels, options, data):
    if not (pixels == FREE).any():
        return
    check_import(tmp_path, pixels, options, _places(data.draw, pixels))


@pytest.mark.slow
@settings(max_examples=1000)
@given(occupancy(), imports(), st.data())
def test_random_slam_maps_keep_the_promise_long(tmp_path, pixels, options, data):
    if not (pixels == FREE).any():
        return
    check_import(tmp_path, pixels, options, _places(data.draw, pixels))

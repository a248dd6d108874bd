"""symreg.worlds.ros: ROS map_server maps (YAML + image) as worlds, points in metres, errors."""

from __future__ import annotations

import json

import math
from pathlib import Path

import pytest
from PIL import Image

from symreg.language.parser import parse
from symreg.worlds.ros import decompose_ros, import_ros, read_ros

HOUSE = Path(__file__).resolve().parent.parent / "maps" / "ros" / "small_house" / "map.yaml"
FREE, WALL, UNKNOWN = 254, 0, 205


def two_rooms(negate: bool = False) -> list[list[int]]:
    """A 40 x 80 cell image: two rooms of 38 x 38 cells (1.9 m at 0.05 m) side by side, a wall
    two cells thick between them with a doorway of 16 cells (0.8 m) in rows 12-27, and a
    block of unknown cells (furniture) in the right room."""
    rows = [[WALL] * 80 for _ in range(40)]
    for r in range(1, 39):
        for c in range(1, 79):
            if c not in (39, 40) or 12 <= r < 28:
                rows[r][c] = FREE
    for r in range(25, 30):
        for c in range(60, 66):
            rows[r][c] = UNKNOWN
    if negate:
        rows = [[255 - v for v in row] for row in rows]
    return rows


def write_map(tmp_path: Path, rows, yaml_text: str, image: str = "map.pgm") -> Path:
    img = Image.new("L", (len(rows[0]), len(rows)))
    img.putdata([v for row in rows for v in row])
    img.save(tmp_path / image)
    path = tmp_path / "map.yaml"
    path.write_text(yaml_text)
    return path


YAML = ("image: map.pgm\nresolution: 0.05\norigin: [-2.0, -1.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")


@pytest.mark.parametrize("negate", [False, True])
def test_two_rooms_trinary_and_negate(tmp_path, negate):
    """Both encodings give the same two rooms and one doorway; the origin is the lower-left
    pixel, so the image's top row is the largest y."""
    text = YAML.replace("negate: 0", f"negate: {int(negate)}")
    path = write_map(tmp_path, two_rooms(negate), text)
    ros = read_ros(path)
    assert ros.grid.rows[0] == "@" * 80 and ros.grid.rows[20][20] == "."
    assert ros.grid.rows[27][62] == "@"                     # unknown: a wall by default
    assert read_ros(path, "free").grid.rows[27][62] == "."
    dec = decompose_ros(ros, door_width=1.0)
    assert [a.kind for a in dec.areas] == ["room", "room"] and dec.doorways == 1
    # the lower-left pixel's lower-left corner is the origin; rows flip
    assert ros.cell_at((-2.0 + 0.025, -1.0 + 0.025)) == (39, 0)
    assert ros.cell_at((-2.0 + 0.025, -1.0 + 40 * 0.05 - 0.025)) == (0, 0)
    assert ros.point_of((39, 0)) == pytest.approx((-1.975, -0.975))


def test_labels_in_metres_land_where_a_person_points(tmp_path, cli):
    """RViz shows the left room at x < 0 and the right one at x > 0 (origin -2, -1); the
    label `kitchen` at (1.0, 0.0) is in the right room, the start (-1.0, 0.5) in the left;
    the world checks and solves: its one doorway is a door, where possible."""
    path = write_map(tmp_path, two_rooms(), YAML)
    out = tmp_path / "w.srg"
    r = cli("import", "ros", path, "--task", "F kitchen", "--labels", "kitchen=1.0,0.0",
            "--start=-1.0,0.5", "-o", out)
    assert r.code == 0, r.err
    world = parse(out.read_text()).world
    assert world.where_possible and len(world.doors) == 1
    kitchen = next(x for x in world.regions if "kitchen" in x.labels)
    start = next(x for x in world.regions if x.name == world.start)
    assert kitchen.at[0] > 40 > start.at[0]                 # columns: right and left room
    # the cost is the way between the anchors in centimetres: the two anchors (the rooms'
    # centroids, the furniture pulling the right one a cell to the left) are 39-40 cells
    # (2 m) apart on one row through the doorway, give or take a diagonal
    cost = next(e.cost for e in world.edges)
    assert 195 <= cost <= 200 + 4 * (math.sqrt(2) - 1) * 5 + 1
    assert cli("check", out).code == 0
    r = cli("solve", out, "--quiet")
    assert r.code in (0, 1), r.err


def test_flipped_origin_with_yaw(tmp_path):
    """A yaw of pi turns the map about its origin: the image's right column is at x < 0."""
    path = write_map(tmp_path, two_rooms(), YAML.replace("[-2.0, -1.0, 0.0]", "[0.0, 0.0, 3.141592653589793]"))
    ros = read_ros(path)
    r, c = ros.cell_at((-3.5, -1.0))
    assert (r, c) == (19, 70)
    assert ros.point_of((19, 70)) == pytest.approx((-3.525, -1.025))


@pytest.mark.parametrize("yaml_text, where, message", [
    ("image: map.pgm\nresolution: [0.05\n", ":3:1:", "not a map YAML file"),
    ("- a\n- b\n", ":1:1:", "should be a mapping"),
    ("image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", ":1:8:", "does not exist"),
    (YAML.replace("occupied_thresh: 0.65", "occupied_thresh: 1.5"), ":5:18:", "between 0 and 1"),
    (YAML.replace("free_thresh: 0.196", "free_thresh: -0.1"), ":6:14:", "between 0 and 1"),
    (YAML.replace("resolution: 0.05", "resolution: zero"), ":2:13:", "positive number"),
    (YAML.replace("[-2.0, -1.0, 0.0]", "[1, 2]"), ":3:9:", "[x, y, yaw]"),
    ("image: map.pgm\norigin: [0, 0, 0]\n", ":1:1:", "no `resolution`"),
    (YAML + "mode: fancy\n", ":7:7:", "trinary, scale or raw"),
])
def test_bad_yaml(tmp_path, cli, yaml_text, where, message):
    path = write_map(tmp_path, two_rooms(), yaml_text)
    r = cli("import", "ros", path, "-o", tmp_path / "w.srg")
    assert r.code == 2, r.err
    first = r.err.splitlines()[0]
    assert first.startswith(f"{path}{where} error: ") and message in first, r.err
    assert not (tmp_path / "w.srg").exists() and "Traceback" not in r.err


def test_missing_yaml(tmp_path, cli):
    r = cli("import", "ros", tmp_path / "none.yaml")
    assert r.code == 2 and r.err.startswith(f"{tmp_path / 'none.yaml'}: error: cannot read")


@pytest.mark.parametrize("options, message", [
    (["--labels", "goal=9,9"], "the point (9, 9) of the label goal is outside the map"),
    (["--labels", "goal=-1.97,-0.97"], "is not free space"),
    (["--labels", "goals=1,0"], "did you mean `goal`?"),
])
def test_bad_points(tmp_path, cli, options, message):
    path = write_map(tmp_path, two_rooms(), YAML)
    r = cli("import", "ros", path, *options)
    assert r.code == 2 and message in r.err, r.err


# ----- the small house (AWS RoboMaker, maps/SOURCES.md) ------------------------------------------
# Points in the map frame (metres, as RViz shows them) of the rooms a person sees on the map:
# the room under the long partition on the left, the bedroom above it, the hall in the middle.
LOWER_LEFT, BEDROOM, HALL = (-6.0, -5.0), (-6.0, -0.5), (0.5, -1.0)


@pytest.fixture(scope="module")
def house():
    return import_ros(HOUSE, door_width=2.0, task="F goal", labels={"goal": LOWER_LEFT},
                      start=HALL, segment="discs", min_room=2.0)


def test_small_house_rooms(house):
    """By discs at a door width of 2 m, the room under the partition is a room of its own, entered from
    the rest by the two gaps at the partition's ends (0.95 m at the outer wall, about 1.8 m
    at the inner one); the bedroom and the hall are one room (the opening between them is
    3.3 m wide)."""
    imported, ros = house
    dec = imported.decomposition
    region = dec.region_of()
    of = {name: dec.areas[region[ros.cell_at(p)]] for name, p in
          (("lower", LOWER_LEFT), ("bedroom", BEDROOM), ("hall", HALL))}
    assert of["lower"].kind == "room" and of["lower"] is not of["hall"]
    assert of["bedroom"] is of["hall"]
    lower = dec.areas.index(of["lower"])
    doorways = {p.doorway for p in dec.passages if lower in (p.a, p.b)}
    assert len(doorways) == 2
    ends = sorted(ros.point_of(_middle(dec.doorway_cells[d]))[0] for d in doorways)
    assert ends[0] < -8.0 < -4.0 < ends[1]     # one at each end of the partition (x -8.4..-3.9)


def _middle(cells):
    cells = sorted(cells)
    return cells[len(cells) // 2]


def _house_srg(house, tmp_path) -> Path:
    from symreg.worlds.ros import srg_text
    imported, ros = house
    assert imported.doors == imported.decomposition.doorways > 0      # every doorway a door
    out = tmp_path / "house.srg"
    out.write_text(srg_text(imported, ros))
    return out


def test_small_house_solves_with_every_doorway_unknown(house, tmp_path, cli):
    out = _house_srg(house, tmp_path)
    assert cli("check", out).code == 0
    r = cli("solve", out, "--quiet", "--engine", "symbolic")
    assert r.code == 0, r.out + r.err
    assert "regret" in r.out


def test_small_house_solves_with_the_default_engine(house, tmp_path, cli):
    """auto (the search: two-way doorways, a reversible world) and the symbolic layers agree."""
    out = _house_srg(house, tmp_path)
    regrets = []
    for engine in ("auto", "symbolic"):
        r = cli("solve", out, "--quiet", "--json", "--engine", engine)
        assert r.code == 0, r.out + r.err
        regrets.append(json.loads(r.out)["regret"])
    assert regrets[0] == regrets[1]

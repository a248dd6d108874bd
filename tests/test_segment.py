"""grid.py's watershed measure: rooms of known maps (drawn here) and of the small house."""

from __future__ import annotations

from pathlib import Path

from symreg.worlds.grid import Grid, decompose
from symreg.worlds.ros import decompose_ros, import_ros, read_ros

HOUSE = Path(__file__).resolve().parent.parent / "maps" / "ros" / "small_house" / "map.yaml"


def draw(height: int, width: int, walls: list[tuple[int, int, int, int]]) -> Grid:
    """A map with its border walled and the given rectangles (r0, r1, c0, c1 inclusive) walls."""
    rows = [["@" if r in (0, height - 1) or c in (0, width - 1) else "." for c in range(width)]
            for r in range(height)]
    for r0, r1, c0, c1 in walls:
        for r in range(r0, r1 + 1):
            for c in range(c0, c1 + 1):
                rows[r][c] = "@"
    return Grid("drawn", tuple("".join(row) for row in rows), first_line=None)


def check(dec):
    """Every free cell in one region, each doorway between two regions."""
    cells = [x for a in dec.areas for x in a.cells]
    assert sorted(cells) == dec.grid.free_cells()
    for d in range(dec.doorways):
        ends = {i for p in dec.passages if p.doorway == d for i in (p.a, p.b)}
        assert len(ends) in (2, 3)


def room_at(dec, cell):
    return dec.areas[dec.region_of()[cell]]


def test_four_rooms_and_their_doorways():
    """Four 30 x 30 rooms in a 2 x 2 block, inner walls 2 thick; doorways of 8 cells between
    the top two, the left two and the right two (none between the bottom two): at a door
    width of 12 cells the rooms are exactly the four and the doorways exactly the three."""
    grid = draw(64, 64, [(31, 32, 1, 6), (31, 32, 15, 50), (31, 32, 59, 62),   # door cols 7-14, 51-58
                         (1, 10, 31, 32), (19, 62, 31, 32)])                     # door rows 11-18
    dec = decompose(grid, "watershed", 12, min_room=100)
    check(dec)
    assert [a.kind for a in dec.areas] == ["room"] * 4 and dec.doorways == 3
    rooms = [room_at(dec, x) for x in ((15, 15), (15, 48), (48, 15), (48, 48))]
    assert len({id(a) for a in rooms}) == 4
    index = {id(a): i for i, a in enumerate(dec.areas)}
    pairs = {tuple(sorted((p.a, p.b))) for p in dec.passages}
    want = {tuple(sorted((index[id(rooms[a])], index[id(rooms[b])])))
            for a, b in ((0, 1), (0, 2), (1, 3))}
    assert pairs == want


def test_open_plan_l_shape():
    """An L of two 40 x 40 squares side by side, one opening 24 cells wide between them
    (half its side): at a door width of 12 the erosion joins them, a deeper one splits
    them, so they are two rooms with one doorway at the opening."""
    grid = draw(42, 82, [(1, 8, 41, 41), (33, 40, 41, 41)])     # a thin stub each side
    dec = decompose(grid, "watershed", 12, min_room=20)
    check(dec)
    assert [a.kind for a in dec.areas] == ["room", "room"] and dec.doorways == 1
    assert room_at(dec, (20, 10)) is not room_at(dec, (20, 70))
    door = sorted(dec.doorway_cells[0])
    assert all(36 <= c <= 46 and 9 <= r <= 32 for r, c in door)


# the rooms a person sees on the small house (points of the map frame, metres)
BEDROOM, LOWER, HALL, DINING = (-6.0, -0.5), (-6.0, -5.0), (0.5, -1.0), (8.0, -2.5)


def test_small_house_rooms_a_person_sees():
    """At the defaults (door width 1 m): the bedroom, the room under the partition, the hall
    and the dining room are four different rooms; the room under the partition has its two
    gaps as doorways (one at each end of the partition)."""
    ros = read_ros(HOUSE)
    dec = decompose_ros(ros)
    check(dec)
    rooms = [room_at(dec, ros.cell_at(p)) for p in (BEDROOM, LOWER, HALL, DINING)]
    assert all(a.kind == "room" for a in rooms) and len({id(a) for a in rooms}) == 4
    lower = dec.areas.index(rooms[1])
    ends = sorted(ros.point_of(min(dec.doorway_cells[p.doorway]))[0]
                  for p in dec.passages if lower in (p.a, p.b))
    assert ends[0] < -8.0 and ends[-1] > -4.5


def test_small_house_imports_and_solves(tmp_path, cli):
    out = tmp_path / "house.srg"
    r = cli("import", "ros", HOUSE, "--labels", "goal=-6,-5", "--start=0.5,-1", "-o", out)
    assert r.code == 0, r.err
    assert cli("check", out).code == 0
    r = cli("solve", out, "--quiet")
    assert r.code == 0, r.out + r.err

"""symreg.worlds.movingai: the room/doorway decomposition of grid maps, the worlds built from it, the
``import movingai`` command and its errors."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from symreg.errors import SpecError, SymregError
from symreg.engines.explicit import ExplicitEngine
from symreg.worlds.generate import as_spec
from symreg.worlds.grid import Grid
from symreg.worlds.mapworld import embedded_map, to_world
from symreg.worlds.movingai import decompose_map as decompose, import_map, parse_map, read_map, srg_text
from symreg.language.parser import parse
from symreg.engines.symbolic import SymbolicEngine

MAPS = Path(__file__).resolve().parent.parent / "maps"
BUNDLED = ["room-64-64-16", "room-64-64-8", "maze-32-32-2", "maze-32-32-4", "den101d"]


def grid(*rows: str) -> Grid:
    return parse_map(f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n"
                     + "\n".join(rows) + "\n")


# Two 3x3 rooms joined by a one-cell doorway in the wall between them; the left room has a
# one-cell alcove in its top wall (merged into it).
TWO_ROOMS = grid("@@@.@@@@@",
                 "@...@...@",
                 "@.......@",
                 "@...@...@",
                 "@@@@@@@@@")
# Three rooms side by side; the middle and right rooms are joined by two doorways.
THREE_ROOMS = grid("@@@@@@@@@@@@@",
                   "@...@...@...@",
                   "@.......@...@",
                   "@...@.......@",
                   "@...@...@...@",
                   "@...@.......@",
                   "@@@@@@@@@@@@@")
# A one-wide corridor (row 5) under three rooms, each entered from it.
CORRIDOR = grid("@@@@@@@@@@@@@",
                "@...@...@...@",
                "@...@...@...@",
                "@...@...@...@",
                "@@.@@@.@@@.@@",
                "@...........@",
                "@@@@@@@@@@@@@")
# Only narrow cells (a one-wide maze), and a pocket cut off from it.
NARROW_ONLY = grid("@@@@@@",
                   "@....@",
                   "@@@@.@",
                   "@....@",
                   "@@@@@@",
                   "@.@@@@")
SMALL = 2   # the hand-drawn rooms are 3 cells wide: narrow means at most 2 here
HAND_DRAWN = {"two_rooms": TWO_ROOMS, "three_rooms": THREE_ROOMS, "corridor": CORRIDOR,
              "narrow_only": NARROW_ONLY}


@pytest.fixture(scope="module")
def bundled():
    return {name: decompose(read_map(MAPS / f"{name}.map")) for name in BUNDLED}


def kinds(dec) -> list[str]:
    return [a.kind for a in dec.areas]


def pairs(dec) -> list[tuple[str, str]]:
    return sorted((dec.areas[p.a].name, dec.areas[p.b].name) for p in dec.passages)


# ----- invariants --------------------------------------------------------------------------------
def check_invariants(dec) -> None:
    """Every free cell in exactly one region; each region connected; cells of different
    regions that touch are joined by a passage; and two cells are connected in the grid iff
    their regions are connected with every door open."""
    g = dec.grid
    free = set(g.free_cells())
    seen: list = []
    for area in dec.areas:
        seen += area.cells
        assert area.own <= area.cells and area.anchor in area.own
        assert _components(area.cells) == 1, f"{area.name} is not connected"
    assert sorted(seen) == sorted(free), "the regions do not partition the free cells"
    region = dec.region_of()
    joined = {(p.a, p.b) for p in dec.passages} | {(p.b, p.a) for p in dec.passages}
    for (r, c) in free:
        for n in ((r + 1, c), (r, c + 1)):
            if n in free and region[n] != region[(r, c)]:
                assert (region[(r, c)], region[n]) in joined
    cell_component = _label_components(free)
    area_component = _graph_components(len(dec.areas), joined)
    # the grid's components and the region graph's correspond one to one (a bijection)
    pairs = {(cell_component[x], area_component[region[x]]) for x in free}
    assert len(pairs) == len(set(cell_component.values())) == len(set(area_component.values()))


def _label_components(cells) -> dict:
    label, todo = {}, set(cells)
    for start in sorted(cells):
        if start in label:
            continue
        label[start] = start
        queue = deque([start])
        while queue:
            r, c = queue.popleft()
            for n in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                if n in todo and n not in label:
                    label[n] = start
                    queue.append(n)
    return label


def _components(cells) -> int:
    return len(set(_label_components(cells).values()))


def _graph_components(n: int, joined) -> dict:
    label = {}
    for s in range(n):
        if s in label:
            continue
        label[s], todo = s, [s]
        while todo:
            x = todo.pop()
            for a, b in joined:
                if a == x and b not in label:
                    label[b] = s
                    todo.append(b)
    return label


@pytest.mark.parametrize("name", BUNDLED)
def test_invariants_on_the_bundled_maps(bundled, name):
    check_invariants(bundled[name])


@pytest.mark.parametrize("name", HAND_DRAWN)
def test_invariants_on_hand_drawn_maps(name):
    check_invariants(decompose(HAND_DRAWN[name], SMALL))
    check_invariants(decompose(HAND_DRAWN[name]))


@settings(max_examples=60)
@given(st.integers(3, 9), st.integers(3, 9), st.data(), st.integers(1, 4))
def test_invariants_on_random_maps(height, width, data, narrow):
    rows = ["".join(data.draw(st.sampled_from("..@")) for _ in range(width))
            for _ in range(height)]
    check_invariants(decompose(grid(*rows), narrow))


# ----- counts a person can check -----------------------------------------------------------------
def test_two_rooms():
    dec = decompose(TWO_ROOMS, SMALL)
    assert kinds(dec) == ["room", "room"]
    assert (0, 3) in dec.areas[0].cells                      # the alcove joins the left room
    assert pairs(dec) == [("room0_r2_c2", "room1_r2_c6")]
    # anchors (2, 2) and (2, 6): four straight steps through the doorway (2, 4)
    assert dec.passages[0].cost == 40
    assert decompose(TWO_ROOMS, SMALL, cell_cost=3).passages[0].cost == 12


def test_three_rooms_and_a_double_doorway():
    dec = decompose(THREE_ROOMS, SMALL)
    assert kinds(dec) == ["room", "room", "room", "doorway"]
    # left-middle: one doorway; middle-right: two, the second a region of its own whose two
    # passages are one doorway
    assert dec.doorways == 2 + 1
    assert len(dec.passages) == 4
    doorway = dec.areas[3]
    assert len(doorway.cells) == 1 and doorway.kind == "doorway"
    shared = [p.doorway for p in dec.passages if 3 in (p.a, p.b)]
    assert len(shared) == 2 and shared[0] == shared[1]


def test_corridor_under_three_rooms():
    """Where an entrance meets the corridor, the cell lies on two long runs (down through the
    room, along the corridor): it is open, a one-cell junction. The corridor between two
    junctions is a doorway; its ends, touching one junction each, merge into it."""
    dec = decompose(CORRIDOR, SMALL)
    rooms = [a for a in dec.areas if a.kind == "room"]
    # the three rooms, the middle junction, the end junctions with the corridor's ends
    assert sorted(len(a.own) for a in rooms) == [1, 2, 2, 9, 9, 9]
    assert {(5, 1), (5, 2)} <= next(a.own for a in rooms if (5, 2) in a.own)
    assert dec.doorways == len(dec.passages) == 3 + 2


# Found by the random test: with narrow = 3 the crossings at the four corners are open (one
# column and one row of 4-5 cells meet there); the ring between them is narrow everywhere.
RING = grid(".@@@.",
            ".....",
            "..@@.",
            ".....")


def test_corridor_touching_four_junctions():
    dec = decompose(RING, 3)
    assert sorted(kinds(dec)) == ["corridor"] + ["room"] * 4
    corridor = kinds(dec).index("corridor")
    touching = {p.a if p.b == corridor else p.b for p in dec.passages if corridor in (p.a, p.b)}
    assert len(touching) == 4 and all(kinds(dec)[t] == "room" for t in touching)
    check_invariants(dec)


def test_narrow_only_map_is_corridors():
    dec = decompose(NARROW_ONLY, 4)      # no free run is longer than 4
    assert kinds(dec) == ["corridor", "corridor"]    # the maze and the cut-off pocket
    assert dec.passages == []


def test_room_map_has_16_rooms_and_one_doorway_per_wall_gap(bundled):
    dec = bundled["room-64-64-16"]
    assert kinds(dec).count("room") == 16
    assert all(len(a.own) >= 15 * 15 for a in dec.areas if a.kind == "room")
    # the doorways are the gaps (runs of free cells) in the inner walls: rows and columns
    # 16, 32 and 48
    rows = read_map(MAPS / "room-64-64-16.map").rows
    lines = [rows[i] for i in (16, 32, 48)] + ["".join(r[j] for r in rows) for j in (16, 32, 48)]
    gaps = sum(len([run for run in line.split("@") if run]) for line in lines)
    assert dec.doorways == gaps == 31
    # a doorway region for each gap beyond the first between the same two rooms
    between = {}
    for p in dec.passages:
        between.setdefault(p.doorway, set()).update(
            {p.a, p.b} - {i for i, a in enumerate(dec.areas) if a.kind == "doorway"})
    assert kinds(dec).count("doorway") == gaps - len({frozenset(v) for v in between.values()})


@pytest.mark.parametrize("name", ["maze-32-32-2", "maze-32-32-4"])
def test_mazes_are_trees_of_corridors(bundled, name):
    """Both are perfect mazes (one way between any two cells): the regions (corridor
    stretches between junctions) and doorways form a tree."""
    dec = bundled[name]
    assert dec.doorways == len(dec.areas) - 1 == len(dec.passages)
    assert len(dec.areas) > 20


def test_dungeon_chambers(bundled):
    """den101d: seven chambers (a person counts them on the map), joined by eight passages."""
    dec = bundled["den101d"]
    assert kinds(dec) == ["room"] * 7
    assert dec.doorways == 8


# ----- the world ---------------------------------------------------------------------------------
def test_world_round_trip_names_and_coordinates(tmp_path):
    imported = import_map(MAPS / "den101d.map", doors=3, seed=2, task="F (food & F exit)")
    world = imported.world
    text = srg_text(imported)
    assert parse(text).world == world
    assert len(world.doors) == 3 == imported.doors
    for region, area in zip(world.regions, imported.decomposition.areas):
        r, c = area.anchor
        assert region.name == area.name and region.name.endswith(f"_r{r}_c{c}")
        assert region.at == (float(c), float(r))
    assert {"food", "exit"} <= {label for r in world.regions for label in r.labels}
    path = tmp_path / "den.srg"
    path.write_text(text)
    backdrop = embedded_map(path)
    assert backdrop.grid.rows == read_map(MAPS / "den101d.map").rows
    assert backdrop.cells == {a.name: a.cells for a in imported.decomposition.areas}
    assert embedded_map(MAPS.parent / "specs" / "motivating.srg") is None
    assert import_map(MAPS / "den101d.map", doors=3, seed=2, task="F (food & F exit)") \
        .world == world


def test_doors_are_two_way_and_seen_from_both_sides():
    world = import_map(MAPS / "room-64-64-16.map", doors="all").world
    assert len(world.doors) == 31
    for fact in world.facts:
        edges = [e for e in world.edges if e.door == fact.name]
        ends = {x for e in edges for x in (e.source, e.target)}
        assert fact.revealed_at == ends and len(edges) in (2, 4)
    assert import_map(MAPS / "room-64-64-16.map", doors="none").world.doors == ()


def test_labels_name_the_region_of_a_cell():
    imported = import_map(MAPS / "room-64-64-16.map", task="F p1 & F p2",
                          labels={"p1": (50, 50), "p2": (18, 0)})
    world, region = imported.world, imported.decomposition.region_of()
    assert "p1" in world.labels(imported.decomposition.areas[region[(50, 50)]].name)
    assert "p2" in world.labels(imported.decomposition.areas[region[(18, 0)]].name)
    assert world.start == imported.decomposition.areas[region[(0, 1)]].name


def test_few_doors_keep_the_labels_reachable():
    """With no more doors than off the known ways to the labels, the task can be done with
    every door closed; the explicit engine agrees with the symbolic one."""
    imported = import_map(MAPS / "den101d.map", doors=4, seed=1, task="F exit")
    assert imported.labels_reachable and imported.spare >= 4
    spec = as_spec(imported.world)
    explicit = ExplicitEngine(spec).solve("exact")
    symbolic = SymbolicEngine(spec).solve("exact")
    assert explicit.winnable and symbolic.winnable
    assert explicit.evaluation.regret == symbolic.evaluation.regret
    everything = import_map(MAPS / "den101d.map", doors="all", task="F exit",
                            where_possible=False)     # owed everywhere: said unreachable
    assert not everything.labels_reachable and "cannot be reached" in everything.summary()


# ----- the command line --------------------------------------------------------------------------
@pytest.mark.parametrize("name, options", [
    ("room-64-64-16", ["--doors", "12", "--task", "F p1", "--labels", "p1=50,50"]),
    ("maze-32-32-2", ["--doors", "8", "--task", "F exit", "--labels", "exit=30,31"]),
    ("maze-32-32-4", ["--doors", "8", "--task", "F (key & F exit)", "--seed", "3"]),
    ("den101d", ["--doors", "6", "--task", "F (food & F exit)", "--start", "33,5"]),
])
def test_import_then_solve(cli, tmp_path, name, options):
    out = tmp_path / "w.srg"
    r = cli("import", "movingai", MAPS / f"{name}.map", "-o", out, *options)
    assert r.code == 0, r.err
    assert r.out == "" and "regions" in r.err
    r = cli("solve", out, "--quiet")
    assert r.code == 0, r.out + r.err
    assert "regret" in r.out


def test_import_all_doors_then_solve_says_why(cli, tmp_path):
    out = tmp_path / "r.srg"
    r = cli("import", "movingai", MAPS / "room-64-64-16.map", "--doors", "all", "--task", "F p1",
            "--labels", "p1=50,50", "--must", "-o", out)
    assert r.code == 0 and "cannot be reached" in r.err
    r = cli("solve", out, "--quiet")
    assert r.code == 1 and "cannot be done at all" in r.out


HEADER = "type octile\nheight 2\nwidth 3\nmap\n"


@pytest.mark.parametrize("text, where, message", [
    ("hello\n", ":1:1:", "line 1 should be `type octile`"),
    ("type tile\nheight 2\nwidth 3\nmap\n...\n...\n", ":1:1:", "type octile"),
    ("type octile\nheight x\nwidth 3\nmap\n...\n...\n", ":2:8:", "positive integer"),
    ("type octile\nheight 2\nwide 3\nmap\n...\n...\n", ":3:1:", "`width W`"),
    ("type octile\nheight 2\nwidth 3\nmop\n...\n...\n", ":4:1:", "should be `map`"),
    (HEADER + "...\n..\n", ":6:3:", "row 1 has 2 characters, the header says width 3"),
    (HEADER + "...\n.x.\n", ":6:2:", "unknown map character 'x'"),
    (HEADER + "...\n", ":6:1:", "the map has 1 rows, the header says height 2"),
    (HEADER + "...\n...\n...\n", ":7:1:", "more rows than the header's height 2"),
    (b"\xff\xfe", ":1:1:", "not an ASCII text file"),
])
def test_bad_maps(cli, tmp_path, text, where, message):
    path = tmp_path / "bad.map"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    r = cli("import", "movingai", path, "-o", tmp_path / "w.srg")
    assert r.code == 2
    first = r.err.splitlines()[0]
    assert first.startswith(f"{path}{where} error: ") and message in first, r.err
    assert "Traceback" not in r.err
    assert not (tmp_path / "w.srg").exists()


@pytest.mark.parametrize("options, message", [
    (["--labels", "p1=1,0"],
     "bad.map:6:1: error: the cell of the label p1 (row 1, col 0) is a wall"),
    (["--labels", "p1=9,9"], "outside the 3x3 map"),
    (["--start", "1,0"], "the cell of the start (row 1, col 0) is a wall"),
    (["--doors", "3"], "the map has 0 doorways, so it can have 0 to 0 doors (got 3)"),
    (["--doors", "many"], "--doors takes all, none or a count"),
    (["--task", "G p1"], "safety property"),
    (["--cell-cost", "0"], "cell cost must be at least 1"),
])
def test_bad_options(cli, tmp_path, options, message):
    path = tmp_path / "bad.map"
    path.write_text("type octile\nheight 3\nwidth 3\nmap\n...\n@@.\n...\n")   # one corridor
    r = cli("import", "movingai", path, "--task", "F p1", "--narrow", "4", *options)
    assert r.code == 2 and message in r.err, r.err
    assert len(r.err.strip().splitlines()) in (1, 3)   # a sentence (and the line with a caret)


def test_library_errors_are_typed():
    with pytest.raises(SpecError):
        parse_map("type octile\n", "x.map")
    with pytest.raises(SymregError, match="no free cell"):
        to_world(decompose(grid("@@", "@@")))


def test_missing_map_file(cli, tmp_path):
    """No position exists in a file that cannot be read: none is given."""
    r = cli("import", "movingai", tmp_path / "none.map")
    assert r.code == 2, r.err
    assert r.err.strip() == f"{tmp_path / 'none.map'}: error: cannot read the map: No such file " \
                            "or directory"


# ----- the width, the plot, labels, door names, door order ---------------------------------------
def room_map(n: int = 8, size: int = 3, doorways: int = 90, seed: int = 0) -> list[str]:
    """n x n rooms of size x size cells, walls one cell thick, and ``doorways`` one-cell gaps
    between neighbouring rooms (a random spanning tree first): room-32-32-4's layout."""
    import random
    rng = random.Random(seed)
    side = n * (size + 1) + 1
    g = [["@"] * side for _ in range(side)]
    for i in range(n):
        for j in range(n):
            for r in range(size):
                for c in range(size):
                    g[1 + i * (size + 1) + r][1 + j * (size + 1) + c] = "."
    pairs = [((i, j), (i + di, j + dj)) for i in range(n) for j in range(n)
             for di, dj in ((0, 1), (1, 0)) if i + di < n and j + dj < n]
    rng.shuffle(pairs)
    parent: dict = {}

    def find(x):
        while parent.get(x, x) != x:
            x = parent[x]
        return x

    tree, rest = [], []
    for a, b in pairs:
        if find(a) != find(b):
            parent[find(a)] = find(b)
            tree.append((a, b))
        else:
            rest.append((a, b))
    for (i, j), (k, _) in tree + rest[:doorways - len(tree)]:
        off = rng.randrange(size)
        if k == i:
            g[1 + i * (size + 1) + off][(j + 1) * (size + 1)] = "."
        else:
            g[(i + 1) * (size + 1)][1 + j * (size + 1) + off] = "."
    return ["".join(r) for r in g]


def test_width_is_chosen_from_the_map():
    """Rooms of 3x3 cells: a width of 4 makes every room narrow; the default finds the 64
    rooms and 90 doorways a person counts, and the other maps keep 4."""
    rooms = grid(*room_map())
    dec = decompose(rooms)
    assert kinds(dec) == ["room"] * 64 and dec.doorways == 90
    check_invariants(dec)
    assert decompose(rooms, 4).degenerate() is not None
    for name in BUNDLED:
        assert decompose(read_map(MAPS / f"{name}.map")).width == 4


def test_degenerate_width_is_said(cli, tmp_path):
    path = tmp_path / "rooms.map"
    rows = room_map()
    path.write_text(f"type octile\nheight {len(rows)}\nwidth {len(rows)}\nmap\n" + "\n".join(rows))
    r = cli("import", "movingai", path, "--narrow", "4", "-o", tmp_path / "w.srg")
    assert r.code == 0 and "warning: the rooms hold only" in r.err
    r = cli("import", "movingai", path, "-o", tmp_path / "w.srg")
    assert r.code == 0 and "warning" not in r.err and "64 rooms" in r.err


def test_plot_of_the_decomposition(cli, tmp_path):
    png = tmp_path / "dec.png"
    r = cli("import", "movingai", MAPS / "den101d.map", "--doors", "3", "--plot", png,
            "-o", tmp_path / "w.srg")
    assert r.code == 0, r.err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_labels_the_task_does_not_use_are_errors(cli, tmp_path):
    """A typo in --labels is an error with a suggestion, not a silently seeded world; a seeded
    proposition is named on stderr with its room."""
    r = cli("import", "movingai", MAPS / "den101d.map", "--task", "F kitchen",
            "--labels", "kichen=33,5", "-o", tmp_path / "w.srg")
    assert r.code == 2 and not (tmp_path / "w.srg").exists()
    assert r.err.strip() == ("--labels names `kichen`, which the task 'F kitchen' does not use; "
                             "did you mean `kitchen`?")
    r = cli("import", "movingai", MAPS / "den101d.map", "--task", "F kitchen & F exit",
            "--labels", "exit=33,5", "-o", tmp_path / "w.srg")
    assert r.code == 0
    world = parse((tmp_path / "w.srg").read_text()).world
    room = next(x.name for x in world.regions if "kitchen" in x.labels)
    assert f"the task's proposition `kitchen` labels {room}, chosen by the seed" in r.err
    assert "`exit`" not in r.err


def test_doors_are_named_after_their_cells_with_their_cells_kept(tmp_path):
    """Door names say where the doorway is; the .srg keeps each door's cells."""
    imported = import_map(MAPS / "room-64-64-16.map", doors=5, seed=1)
    text = srg_text(imported)
    dec = imported.decomposition
    assert len(imported.door_doorways) == 5
    for door in imported.world.doors:
        d = imported.door_doorways[door.name]
        cells = dec.doorway_cells[d]
        r, c = (int(v) for v in door.name[3:].split("_c"))
        assert (r, c) in cells and door.name == f"d_r{r}_c{c}"
        line = next(x for x in text.splitlines() if x.startswith(f"# door {door.name} "))
        listed = set()
        for run in line.split(": cells ")[1].split():
            row, _, cols = run.partition(":")
            a, _, b = cols.partition("-")
            listed |= {(int(row), k) for k in range(int(a), int(b or a) + 1)}
        assert listed == cells
        # the doorway's cells touch both regions its door joins
        joined = {x for e in imported.world.edges if e.door == door.name
                  for x in (e.source, e.target)}
        region = dec.region_of()
        near = {dec.areas[region[n]].name for (rr, cc) in cells
                for n in ((rr + 1, cc), (rr - 1, cc), (rr, cc + 1), (rr, cc - 1), (rr, cc))
                if n in region}
        assert joined <= near


def test_fewer_doors_are_a_subset_of_more():
    """One seeded order of the doorways, its first N unknown."""
    worlds_by_n = {n: import_map(MAPS / "room-64-64-8.map", doors=n, seed=3, task="F p1",
                                 labels={"p1": (60, 60)}).world for n in (8, 16, 24, 32)}
    doors = {n: {d.name for d in w.doors} for n, w in worlds_by_n.items()}
    assert len(doors[16]) == 16 and doors[8] < doors[16] < doors[24] < doors[32]


def test_import_is_where_possible_unless_must(tmp_path):
    assert import_map(MAPS / "den101d.map").world.where_possible     # the default
    text = srg_text(import_map(MAPS / "den101d.map", where_possible=True))
    assert 'where possible' in text and parse(text).world.where_possible
    assert not import_map(MAPS / "den101d.map", where_possible=False).world.where_possible

"""World generators for tests and benchmarks: families of partially-known maps as ``World``s.

Every generator is deterministic per seed (its own ``random.Random(seed)``) and returns a world
that ``printer.to_srg`` can print and ``parser.parse`` reads back equal. Every generated world is
winnable with every door closed: the uncertain passages are shortcuts over a known backbone.

- ``city(size, doors, seed)``: a size x size grid of cells with two-way streets; ``doors`` of the
  streets are uncertain two-way doors (revealed from both ends). Firefighting task: fetch an
  extinguisher without crossing the fire, then reach the fire. All doors are two-way, so the best
  response's winning-move restriction never binds here.
- ``rooms(rooms, doors, seed)``: a corridor with rooms hanging off it, entered one way; a room's
  exits (ahead to the corridor, or back) may be doors, seen only from inside or also through a
  window from the corridor. A room whose exits are all unseen doors is a trap the robot must not
  enter, although the optimistic shortest path goes through it: there the restriction binds.
  Task ``F goal``.
- ``patterns(size, k, seed)``: the city grid with every street known and ``k`` cells whose
  successors follow one of three patterns (the paper's own model), seen on arrival; every
  pattern keeps the cell's streets of the spanning tree, so every world stays winnable.
- ``building(rooms, doors, seed)``: a floor plan in metres: parallel corridors joined at their
  west end, rooms on both sides of each; a room's entrance, its walls to the rooms beside it and
  to the room behind it (across to the next corridor) may be doors. Costs are decimetres between
  centres. Only the entrances of the labelled rooms (printers, a kitchen) are always known, so
  nearly every passage into or between rooms can be a door (the dense regime). Task ``F (printer
  & F kitchen)``.

- ``delaunay(nodes, uncertain, seed)``: the random graphs of the Canadian Traveller
  literature, as a ``ctp.Graph`` (``ctp.to_world`` makes the world, ``ctp.graph_text`` the
  file): points uniform in a square, their Delaunay triangulation, Euclidean costs, start and
  goal the two points farthest apart, every edge (or each with probability ``uncertain``)
  blocked with a probability drawn uniformly. Unlike the others, some of its worlds have no
  way to the goal: the task is owed where possible (or a rescue passage is added).

``scale_costs(world, factor)`` multiplies every cost (metric distances: the same world with
costs x10 should cost an engine no more than twice as much).
"""

from __future__ import annotations

import math
import random
from dataclasses import replace

from symreg.worlds.ctp import Graph, GraphEdge
from symreg.errors import SymregError
from symreg.model import CLOSED, OPEN, Door, Edge, Environment, Pattern, Region, World
from symreg.language.parser import Spec, parse
from symreg.language.printer import to_srg
from symreg.words import plural

FIREFIGHTING_TASK = "(!fire U extinguisher) & F fire"
FAMILIES = ("city", "rooms", "patterns", "building", "movingai", "delaunay")
BUILDING_TASK = "F (printer & F kitchen)"


# ----- the city grid ---------------------------------------------------------------------------
def cell(col: int, row: int) -> str:
    return f"c{col}_{row}"


def city_capacity(size: int) -> int:
    """How many streets of a size x size city can be doors: those outside a spanning tree."""
    return (size - 1) ** 2 if size >= 2 else 0


def city(size: int, doors: int, seed: int = 0) -> World:
    """A size x size grid city with ``doors`` uncertain two-way streets (see the module doc).

    Regions ``c{col}_{row}`` drawn at (col, row); start ``c0_0`` (label ``base``); street costs
    1-3; max(2, size // 4) cells hold an ``extinguisher``; the ``fire`` is a cell in the far
    corner area. The known streets contain a random spanning tree in which the fire is a leaf,
    so an extinguisher can always be fetched without crossing the fire, with every door closed.
    Environments: ``all_open``, ``all_closed``, ``random``.
    """
    _check_int("size", size)
    _check_int("doors", doors)
    _check_int("seed", seed)
    if size < 2:
        raise SymregError(f"a city needs size >= 2 (got {size})")
    capacity = city_capacity(size)
    if not 0 <= doors <= capacity:
        raise SymregError(f"a {size}x{size} city has {plural(capacity, 'street')} outside a "
                          f"spanning tree, so it can have 0 to {capacity} doors (got {doors})")
    rng = random.Random(seed)
    cells = [(c, r) for r in range(size) for c in range(size)]
    start = (0, 0)

    # The fire: a random cell among those farthest from the start (Manhattan distance).
    far = [p for p in cells if p[0] + p[1] >= 2 * (size - 1) - max(1, size // 3) + 1]
    fire = rng.choice(far)

    # Streets, in a canonical order: row-major, east then north neighbour.
    streets: list[tuple[tuple[int, int], tuple[int, int]]] = []
    for c, r in cells:
        if c + 1 < size:
            streets.append(((c, r), (c + 1, r)))
        if r + 1 < size:
            streets.append(((c, r), (c, r + 1)))
    costs = {s: rng.randint(1, 3) for s in streets}

    # A random spanning tree of the grid without the fire (still connected: the grid is
    # 2-connected), then the fire attached by one street: the fire is a leaf of the tree.
    tree = _spanning_tree([p for p in cells if p != fire],
                          [s for s in streets if fire not in s], rng)
    tree.add(rng.choice([s for s in streets if fire in s]))
    spare = [s for s in streets if s not in tree]
    assert len(spare) == capacity
    door_streets = set(rng.sample(spare, doors))

    # Labels: extinguishers anywhere but the start and the fire.
    count = min(max(2, size // 4), size * size - 2)
    extinguishers = set(rng.sample([p for p in cells if p not in (start, fire)], count))
    regions = []
    for p in cells:
        labels = set()
        if p == start:
            labels.add("base")
        if p == fire:
            labels.add("fire")
        if p in extinguishers:
            labels.add("extinguisher")
        regions.append(Region(cell(*p), frozenset(labels), (float(p[0]), float(p[1]))))

    edges, door_list = [], []
    for s in streets:
        a, b = cell(*s[0]), cell(*s[1])
        name = None
        if s in door_streets:
            name = f"d{len(door_list)}"
            door_list.append(Door(name))
        edges += [Edge(a, b, costs[s], name), Edge(b, a, costs[s], name)]
    return _world(f"city{size}_d{doors}_s{seed}", regions, cell(*start), edges, door_list,
                  FIREFIGHTING_TASK, rng)


def _spanning_tree(nodes, links, rng: random.Random) -> set:
    """A random spanning tree (Kruskal over shuffled links); the graph must be connected."""
    parent = {n: n for n in nodes}

    def find(n):
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    order = list(links)
    rng.shuffle(order)
    tree = set()
    for a, b in order:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
            tree.add((a, b))
    assert len(tree) == len(nodes) - 1, "the grid without the fire is connected"
    return tree


# ----- corridor and rooms with one-way doors ---------------------------------------------------
def rooms_capacity(rooms: int) -> int:
    """How many doors ``rooms(rooms, ...)`` can have: entry, exit ahead and exit back per room."""
    return 3 * rooms if rooms >= 1 else 0


def rooms(rooms: int, doors: int, seed: int = 0) -> World:
    """A corridor h0 .. h{rooms} (known, two-way, costs 3-5; start h0 ``base``, h{rooms}
    ``goal``) with one room per corridor cell: room ``r{i}`` is entered one way from h{i}
    (cost 1) and left one way ahead to h{i+2} (cost 1, a shortcut) or back to h{i} (cost 1-2).

    ``doors`` of these 3 * rooms one-way passages, chosen at random, are doors (an entry door is
    seen from the corridor, being its source); an exit door ahead is also seen through a window
    from h{i} with probability 1/2. Task ``F goal``. Environments: ``all_open``,
    ``all_closed``, ``random``.
    """
    n = rooms
    _check_int("rooms", n)
    _check_int("doors", doors)
    _check_int("seed", seed)
    if n < 1:
        raise SymregError(f"the rooms family needs at least 1 room (got {n})")
    capacity = rooms_capacity(n)
    if not 0 <= doors <= capacity:
        raise SymregError(f"{plural(n, 'room')} {'has' if n == 1 else 'have'} "
                          f"{_door_places(capacity)}, so 0 to {capacity} doors (got {doors})")
    rng = random.Random(seed)
    hall = [f"h{i}" for i in range(n + 1)]
    room = [f"r{i}" for i in range(n)]
    regions = []  # interleaved h0 r0 h1 r1 ... h{n}: neighbours get neighbouring indices
    for i, h in enumerate(hall):
        labels = {"base"} if i == 0 else {"goal"} if i == n else set()
        regions.append(Region(h, frozenset(labels), (2.0 * i, 0.0)))
        if i < n:
            regions.append(Region(room[i], frozenset(), (2.0 * i + 1, 1.0)))

    # (source, target, cost, kind); kinds are the door slots.
    passages = []
    for i in range(n):
        passages.append((hall[i], hall[i + 1], rng.randint(3, 5), "hall"))
    for i in range(n):
        passages.append((hall[i], room[i], 1, "entry"))
        passages.append((room[i], hall[min(i + 2, n)], 1, "ahead"))
        passages.append((room[i], hall[i], rng.randint(1, 2), "back"))
    slots = [k for k, p in enumerate(passages) if p[3] != "hall"]
    gated = set(rng.sample(slots, doors))
    windows = {k for k in sorted(gated) if passages[k][3] == "ahead" and rng.random() < 0.5}

    edges, door_list = [], []
    for k, (a, b, cost, kind) in enumerate(passages):
        if kind == "hall":
            edges += [Edge(a, b, cost), Edge(b, a, cost)]
            continue
        name = None
        if k in gated:
            name = f"d{len(door_list)}"
            i = int(a[1:]) if kind != "entry" else int(b[1:])
            seen = frozenset({hall[i]}) if k in windows else frozenset()
            door_list.append(Door(name, seen))
        edges.append(Edge(a, b, cost, name))
    return _world(f"rooms{n}_d{doors}_s{seed}", regions, hall[0], edges, door_list, "F goal", rng)


# ----- the city grid with successor patterns ----------------------------------------------------
def patterns_capacity(size: int) -> int:
    """An upper bound on the pattern cells of ``patterns(size, ...)``: every cell but the start
    and the fire (a cell qualifies when at least two of its streets are off the tree)."""
    return size * size - 2 if size >= 2 else 0


def patterns(size: int, k: int, seed: int = 0) -> World:
    """``city(size, 0, seed)`` with ``k`` cells ``successors``-gated: three distinct options,
    each the cell's tree streets plus a random subset of its other streets (names, labels,
    costs and task as the city's). Environments: ``first`` (every option 1), ``random``."""
    _check_int("patterns", k)
    base = city(size, 0, seed)
    rng = random.Random(seed)
    tree = _tree_neighbours(base)
    cells = [r.name for r in base.regions if r.name != base.start and "fire" not in r.labels]
    rng.shuffle(cells)
    chosen = []
    for x in cells:
        others = sorted(e.target for e in base.out_edges[x] if e.target not in tree[x])
        if len(chosen) < k and len(others) >= 2:
            options = set()
            while len(options) < 3:
                extra = frozenset(o for o in others if rng.random() < 0.5)
                options.add(frozenset(tree[x]) | extra)
            chosen.append(Pattern(x, tuple(sorted(options, key=sorted))))
    if len(chosen) < k:
        raise SymregError(f"a {size}x{size} grid (seed {seed}) has "
                          f"{plural(len(chosen), 'cell')} that can have three successor "
                          f"patterns, fewer than {k}")
    chosen.sort(key=lambda p: base.region_index[p.region])
    values = tuple(rng.randrange(3) for _ in chosen)
    return World(f"patterns{size}_p{k}_s{seed}", base.regions, base.start, base.edges, (),
                 tuple(chosen), base.task, (Environment("first", (0,) * k),
                                            Environment("random", values)))


def _tree_neighbours(world: World) -> dict[str, set]:
    """The streets every world keeps: a breadth-first spanning tree of the known grid, built
    so that the fire stays a leaf (as in ``city``); it is rebuilt from the world itself."""
    fire = next(r.name for r in world.regions if "fire" in r.labels)
    tree: dict[str, set] = {r.name: set() for r in world.regions}
    seen, todo = {world.start}, [world.start]
    while todo:
        x = todo.pop(0)
        if x == fire:
            continue
        for e in world.out_edges[x]:
            if e.target not in seen:
                seen.add(e.target)
                tree[x].add(e.target)
                tree[e.target].add(x)
                todo.append(e.target)
    return tree


def scale_costs(world: World, factor: int) -> World:
    """The same world with every cost multiplied by ``factor``."""
    _check_int("cost scale", factor)
    if factor < 1:
        raise SymregError(f"the cost scale must be at least 1 (got {factor})")
    edges = tuple(replace(e, cost=e.cost * factor) for e in world.edges)
    return replace(world, name=world.name if factor == 1 else f"{world.name}_x{factor}",
                   edges=edges)


# ----- a building: corridors, rooms off them ----------------------------------------------------
def _building_plan(rooms: int) -> tuple[int, int, list[tuple[int, str, int]]]:
    """Corridors, columns per corridor, and the room slots (corridor, side "s"/"n", column
    1..columns) in filling order: column by column along each corridor in turn."""
    corridors = max(1, round(math.sqrt(rooms / 8)))
    columns = max(1, math.ceil(rooms / (2 * corridors)))
    slots = [(c, side, x) for c in range(corridors) for x in range(1, columns + 1)
             for side in ("s", "n")][:rooms]
    return corridors, columns, slots


def _building_links(slots) -> list[tuple[tuple, tuple]]:
    """Pairs of room slots that share a wall: beside each other, or back to back across the
    rooms' row between corridor c (north side) and c + 1 (south side)."""
    present = set(slots)
    links = []
    for c, side, x in slots:
        if (c, side, x + 1) in present:
            links.append(((c, side, x), (c, side, x + 1)))
        if side == "n" and (c + 1, "s", x) in present:
            links.append(((c, side, x), (c + 1, "s", x)))
    return links


def _building_labelled(rooms: int) -> int:
    return min(3, rooms)     # two printers and a kitchen (one printer with two rooms)


def building_capacity(rooms: int) -> int:
    """How many doors ``building(rooms, ...)`` can have: every entrance but the labelled
    rooms', and every wall between two rooms."""
    if rooms < 2:
        return 0
    _, _, slots = _building_plan(rooms)
    return len(slots) + len(_building_links(slots)) - _building_labelled(rooms)


def building(rooms: int, doors: int, seed: int = 0) -> World:
    """A building with ``rooms`` rooms and ``doors`` uncertain two-way doors (see the module doc).

    Corridor ``c`` is the row of hall cells ``h{c}_{x}`` (x = 0 .. columns; x = 0 is the west
    stairwell, joined to the next corridor's); room ``r{c}{s|n}{x}`` lies south or north of
    hall cell x. Columns are 3-6 m wide and room rows 3-5 m deep (seeded), corridors 2 m; every
    cost is the distance between the two centres in decimetres (known halls included). Start
    ``h0_0`` (label ``base``); two rooms hold a ``printer``, one the ``kitchen``, and their
    entrances are known, so the task can be done with every door closed. Environments:
    ``all_open``, ``all_closed``, ``random``.
    """
    n = rooms
    _check_int("rooms", n)
    _check_int("doors", doors)
    _check_int("seed", seed)
    if n < 2:
        raise SymregError(f"a building needs at least 2 rooms, for a printer and a kitchen "
                          f"(got {n})")
    capacity = building_capacity(n)
    if not 0 <= doors <= capacity:
        raise SymregError(f"a building with {n} rooms has {_door_places(capacity)}, so 0 to "
                          f"{capacity} doors (got {doors})")
    rng = random.Random(seed)
    corridors, columns, slots = _building_plan(n)
    widths = [3.0] + [float(rng.randint(3, 6)) for _ in range(columns)]
    xs = [sum(widths[:x]) + widths[x] / 2 for x in range(columns + 1)]
    depths = {(c, side): float(rng.randint(3, 5)) for c in range(corridors) for side in "sn"}
    hall_y, room_y, y = [], {}, 0.0
    for c in range(corridors):     # south to north: rooms, corridor (2 m), rooms
        room_y[(c, "s")] = y + depths[(c, "s")] / 2
        y += depths[(c, "s")]
        hall_y.append(y + 1.0)
        y += 2.0
        room_y[(c, "n")] = y + depths[(c, "n")] / 2
        y += depths[(c, "n")]

    def hall(c, x):
        return f"h{c}_{x}"

    def room(slot):
        c, side, x = slot
        return f"r{c}{side}{x}"

    centre = {hall(c, x): (xs[x], hall_y[c]) for c in range(corridors) for x in range(columns + 1)}
    centre.update({room(s): (xs[s[2]], room_y[s[:2]]) for s in slots})

    def cost(a, b):
        return max(1, round(10 * math.dist(centre[a], centre[b])))

    printers_kitchen = rng.sample(slots, _building_labelled(n))
    labels = {room(s): {"kitchen" if i == 0 else "printer"} for i, s in enumerate(printers_kitchen)}
    labels[hall(0, 0)] = {"base"}
    regions = [Region(name, frozenset(labels.get(name, ())), (round(p[0], 2), round(p[1], 2)))
               for name, p in centre.items()]

    known = [(hall(c, x), hall(c, x + 1)) for c in range(corridors) for x in range(columns)]
    known += [(hall(c, 0), hall(c + 1, 0)) for c in range(corridors - 1)]
    slotted = [(hall(s[0], s[2]), room(s)) for s in slots]
    slotted += [(room(a), room(b)) for a, b in _building_links(slots)]
    always = {(hall(s[0], s[2]), room(s)) for s in printers_kitchen}
    gated = set(rng.sample([p for p in slotted if p not in always], doors))

    edges, door_list = [], []
    for a, b in known + slotted:
        name = None
        if (a, b) in gated:
            name = f"d{len(door_list)}"
            door_list.append(Door(name))
        edges += [Edge(a, b, cost(a, b), name), Edge(b, a, cost(a, b), name)]
    return _world(f"building{n}_d{doors}_s{seed}", regions, hall(0, 0), edges, door_list,
                  BUILDING_TASK, rng)


# ----- the Canadian Traveller's random graphs ----------------------------------------------------
def delaunay(nodes: int, uncertain: float = 1.0, seed: int = 0) -> Graph:
    """``nodes`` points uniform in [1, 100]^2 (``delaunay_points``) and the edges of their
    Delaunay triangulation (matplotlib's), each costing its Euclidean length rounded (at least
    1), sorted by their endpoints. Each edge is uncertain with probability ``uncertain``,
    blocked then with a probability uniform over 0.001 .. 0.999 (in steps of 0.001, so that
    the file is short and exact), else certain (probability 0)."""
    from matplotlib.tri import Triangulation

    if not 0 <= uncertain <= 1:
        raise SymregError(f"the share of uncertain edges is between 0 and 1 (got {uncertain})")
    _check_int("seed", seed)
    rng = random.Random(seed)
    points = _delaunay_points(nodes, rng)
    try:
        triangles = Triangulation([p[0] for p in points], [p[1] for p in points])
    except (ValueError, RuntimeError) as error:   # degenerate points (all on a line)
        raise SymregError(f"no Delaunay triangulation of these points: {error}") from None
    edges = []
    for u, v in sorted(tuple(sorted((int(a) + 1, int(b) + 1))) for a, b in triangles.edges):
        cost = max(1, round(math.dist(points[u - 1], points[v - 1])))
        p = rng.randrange(1, 1000) / 1000 if rng.random() < uncertain else 0.0
        edges.append(GraphEdge(u, v, p, cost))
    share = "" if uncertain == 1 else f"_u{round(100 * uncertain)}"
    return Graph(f"delaunay{nodes}{share}_s{seed}", nodes, tuple(edges))


def delaunay_points(nodes: int, seed: int = 0) -> list[tuple[float, float]]:
    """The points of ``delaunay(nodes, _, seed)`` in vertex order: first and last the two
    farthest apart (start and goal), the others in the order they were drawn."""
    return _delaunay_points(nodes, random.Random(seed))


def _delaunay_points(nodes: int, rng: random.Random) -> list[tuple[float, float]]:
    _check_int("nodes", nodes)
    if nodes < 3:
        raise SymregError(f"a Delaunay graph needs at least 3 nodes (got {nodes})")
    points = [(rng.uniform(1, 100), rng.uniform(1, 100)) for _ in range(nodes)]
    pairs = [(i, j) for i in range(nodes) for j in range(i + 1, nodes)]
    start, goal = max(pairs, key=lambda ij: math.dist(points[ij[0]], points[ij[1]]))
    return ([points[start]] + [p for i, p in enumerate(points) if i not in (start, goal)]
            + [points[goal]])


# ----- shared ------------------------------------------------------------------------------------
def _world(name, regions, start, edges, doors, task, rng: random.Random) -> World:
    k = len(doors)
    environments = (Environment("all_open", (OPEN,) * k),
                    Environment("all_closed", (CLOSED,) * k),
                    Environment("random", tuple(rng.choice((CLOSED, OPEN)) for _ in range(k))))
    return World(name, tuple(regions), start, tuple(edges), tuple(doors), (), task, environments)


def _door_places(capacity: int) -> str:
    return f"{plural(capacity, 'passage')} that can be {'a door' if capacity == 1 else 'doors'}"


def _check_int(what: str, value) -> None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise SymregError(f"{what} must be an integer (got {value!r})")


def generate(family: str, size, doors: int, seed: int = 0) -> World:
    """``city(size, doors, seed)``, ``rooms(size, ...)`` or ``building(size, ...)`` by family;
    for ``movingai``, ``size`` names a map (``movingai.find_map``), imported with its defaults
    (task ``F goal``; winnable with every door closed only while ``doors`` is at most the
    import's ``spare`` count, see ``mapworld.to_world``); for ``delaunay``, ``size`` nodes with
    ``doors`` percent of the edges uncertain, the task where possible."""
    if family == "city":
        return city(size, doors, seed)
    if family == "rooms":
        return rooms(size, doors, seed)
    if family == "patterns":
        return patterns(size, doors, seed)
    if family == "building":
        return building(size, doors, seed)
    if family == "movingai":
        from symreg.worlds.movingai import find_map, import_map
        return import_map(find_map(size), doors=doors, seed=seed,   # owed as the bench says
                          where_possible=False).world
    if family == "delaunay":
        from symreg.worlds.ctp import to_world
        return to_world(delaunay(size, doors / 100, seed))
    raise SymregError(f"unknown world family {family!r}; choose one of {', '.join(FAMILIES)}")


def capacity(family: str, size) -> int:
    """The largest door count ``generate(family, size, ...)`` accepts."""
    if family == "city":
        return city_capacity(size)
    if family == "rooms":
        return rooms_capacity(size)
    if family == "patterns":
        return patterns_capacity(size)
    if family == "building":
        return building_capacity(size)
    if family == "movingai":
        from symreg.worlds.movingai import decompose_map, find_map, read_map
        return decompose_map(read_map(find_map(size))).doorways
    if family == "delaunay":
        return 100
    raise SymregError(f"unknown world family {family!r}; choose one of {', '.join(FAMILIES)}")


def as_spec(world: World) -> Spec:
    """The world as a checked ``Spec`` (with its task automaton), via its ``.srg`` text."""
    return parse(to_srg(world), f"<{world.name}>", default_name=world.name)

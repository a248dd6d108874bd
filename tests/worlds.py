"""Hypothesis strategies for small random valid worlds, shared by the property tests.

``worlds(...)`` draws ``World`` objects built directly (``World.__post_init__`` checks rule A3),
valid in the sense of docs/language.md: every such world can be printed by ``symreg.language.printer.to_srg`` and
parsed back unchanged. They are *not* guaranteed to be winnable: filter with the engine if a test
needs that, or use ``chain=True`` to make every region reachable in the underlying graph.

Usage::

    from worlds import worlds, world_and_text

    @given(worlds(max_regions=4, max_doors=2, patterns=False))
    def test_something(world): ...
"""

from __future__ import annotations

import functools

from hypothesis import strategies as st

from symreg.automaton import translate
from symreg.model import Door, Edge, Environment, Pattern, Region, World
from symreg.language.printer import to_srg

TASKS = ("F a", "F a & F b", "(!b U a) & F b", "F(a & F b)", "a", "X F a", "F a | F b",
         "true", "false")
"""Co-safe (guarantee) tasks over the labels ``a`` and ``b``."""

LABELS = ("a", "b", "c")


@functools.lru_cache(maxsize=None)
def _propositions(task: str) -> frozenset[str]:
    return frozenset(translate(task).aps)


@st.composite
def worlds(draw, min_regions: int = 1, max_regions: int = 5, max_doors: int = 3,
           patterns: bool = True, max_environments: int = 2, tasks=TASKS, labels=LABELS,
           max_cost: int = 5, max_passages: int | None = None, self_loops: bool = True,
           seen_at: bool = True, coordinates: bool = True, chain: bool = False,
           region_names=None, door_names=None, name: str = "random") -> World:
    """A random valid ``World``.

    min_regions, max_regions: how many regions (named ``r0, r1, ...`` unless region_names is given).
    max_doors: at most this many doors (``d0, d1, ...``); each gates one or more edges (several
        door lines may share one door) and is listed in the order of its first edge, as the
        parser builds it. 0 gives worlds without doors.
    patterns: whether regions without door out-edges may get a successor pattern (its options,
        distinct, cover all of the region's out-edges; an option may be empty).
    max_environments: named environments ``env1, env2, ...`` with random fact values (0: none).
    tasks: the task is drawn from this sequence of co-safe formulas (default TASKS).
    labels: each region's labels are a random subset of these.
    max_cost: edge costs are drawn from 0..max_cost.
    max_passages: at most this many passages drawn (a two-way one counts once); default
        2 per region.
    self_loops: whether an edge may go from a region to itself.
    seen_at: whether doors may get extra ``seen at`` regions.
    coordinates: whether regions may get drawing coordinates (finite floats).
    chain: add non-door two-way edges r0 <-> r1 <-> ... (every region reachable in the graph;
        a pattern may still gate them, and costs are random).
    region_names, door_names: sequences of identifiers to draw names from instead of the default
        ones (e.g. to include keywords such as ``open`` or ``at``); they must not overlap.
    name: the world's name.
    """
    n = draw(st.integers(min_regions, max_regions))
    if region_names is None:
        names = [f"r{i}" for i in range(n)]
    else:
        names = draw(st.lists(st.sampled_from(list(region_names)), min_size=n, max_size=n,
                              unique=True))
    door_pool = [f"d{i}" for i in range(max_doors)] if door_names is None else list(door_names)
    doors_here = draw(st.lists(st.sampled_from(door_pool), max_size=max_doors, unique=True)
                      if door_pool and max_doors else st.just([]))

    regions = []
    for x in names:
        point = None
        if coordinates and draw(st.booleans()):
            coord = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
            point = (draw(coord), draw(coord))
        regions.append(Region(x, frozenset(draw(st.sets(st.sampled_from(labels)))), point))

    # Passages: (source, target, cost, door), both directions for a two-way one.
    edges: dict[tuple[str, str], Edge] = {}
    region = st.sampled_from(names)
    cost = st.integers(0, max_cost)

    def add(a: str, b: str, c: int, door: str | None, twoway: bool) -> None:
        for pair in [(a, b), (b, a)] if twoway and a != b else [(a, b)]:
            if pair not in edges:
                edges[pair] = Edge(pair[0], pair[1], c, door)

    if chain:
        for a, b in zip(names, names[1:]):
            add(a, b, draw(cost), None, True)
    limit = 2 * n if max_passages is None else max_passages
    for _ in range(draw(st.integers(0, limit))):
        a, b = draw(region), draw(region)
        if a == b and not self_loops:
            continue
        door = draw(st.none() | st.sampled_from(doors_here)) if doors_here else None
        add(a, b, draw(cost), door, draw(st.booleans()))
    edge_list = list(edges.values())

    door_order = list(dict.fromkeys(e.door for e in edge_list if e.door is not None))
    doors = []
    for d in door_order:
        extra = draw(st.sets(region, max_size=2)) if seen_at else set()
        doors.append(Door(d, frozenset(extra)))

    pattern_list = []
    if patterns:
        for x in names:
            out = [e.target for e in edge_list if e.source == x]
            if any(e.door for e in edge_list if e.source == x) or not draw(st.booleans()):
                continue
            options = draw(st.lists(st.sets(st.sampled_from(out)) if out else st.just(set()),
                                    min_size=1, max_size=3))
            missing = set(out) - set().union(*options)
            options[-1] = options[-1] | missing
            unique = list(dict.fromkeys(frozenset(o) for o in options))
            pattern_list.append(Pattern(x, tuple(unique)))

    task = draw(st.sampled_from(list(tasks)))
    unused = _propositions(task) - set().union(*(r.labels for r in regions))
    if unused:    # a task proposition must label a region (the language refuses it otherwise)
        regions[0] = Region(regions[0].name, regions[0].labels | unused, regions[0].at)
    world = World(name, tuple(regions), draw(region), tuple(edge_list),
                  tuple(doors), tuple(pattern_list), task)
    environments = []
    for i in range(draw(st.integers(0, max_environments))):
        values = tuple(draw(st.integers(0, len(f.domain) - 1)) for f in world.facts)
        environments.append(Environment(f"env{i + 1}", values))
    return World(world.name, world.regions, world.start, world.edges, world.doors,
                 world.patterns, world.task, tuple(environments))


def world_and_text(**kwargs):
    """A strategy for ``(world, to_srg(world))``; keyword arguments go to ``worlds``."""
    return worlds(**kwargs).map(lambda w: (w, to_srg(w)))


SHORTCUT_TASKS = ("F a", "F a & F b", "(!b U a) & F b", "F(a & F b)", "X F a", "false",
                  "F a | F b", "!a U b", "F(b & X a)")


def shortcut_world(rng, max_regions: int = 5, max_doors: int = 3) -> World:
    """A world where uncertainty is likely to matter: a known, mostly two-way backbone with
    expensive passages (cost 2-8) from the start r0 to the last region (labelled ``a``), cheap
    doors (cost 0-2, one- or two-way, some gating several passages, some seen elsewhere) whose
    sources are not the start, a few extra known passages (often one-way: traps are possible),
    and sometimes one region with successor patterns. Not always winnable.

    ``tests/worlds.py`` draws valid worlds of every shape, but almost none of them has a
    positive regret; this one gives about one winnable world in eight with regret > 0.
    """
    n = rng.randint(2, max_regions) if rng.random() < 0.3 else rng.randint(3, max_regions)
    names = [f"r{i}" for i in range(n)]
    a_at = {names[-1]} | set(rng.sample(names[1:], rng.randint(0, 1)))
    b_at = set(rng.sample(names[1:], rng.randint(0, min(2, n - 1))))
    regions = tuple(Region(x, frozenset({"a"} if x in a_at else ()) | frozenset(
        {"b"} if x in b_at else ())) for x in names)
    edges: dict[tuple[str, str], Edge] = {}

    def add(s: str, t: str, cost: int, door: str | None, twoway: bool) -> None:
        for pair in [(s, t), (t, s)] if twoway else [(s, t)]:
            edges.setdefault(pair, Edge(pair[0], pair[1], cost, door))

    for i in range(1, n):
        add(names[rng.randint(max(0, i - 2), i - 1)], names[i], rng.randint(2, 8), None,
            rng.random() < 0.8)
    for d in [f"d{i}" for i in range(rng.choice([0, 1, 1, 2, 2, 3][:2 * max_doors]))]:
        for _ in range(rng.choice([1, 1, 2, 3])):
            for _attempt in range(5):
                s = rng.choice(names[1:])
                t = rng.choice(sorted(a_at | b_at) if rng.random() < 0.6 else names)
                if s != t and (s, t) not in edges:
                    add(s, t, rng.randint(0, 2), d, rng.random() < 0.5)
                    break
    for _ in range(rng.randint(0, 2)):
        s, t = rng.sample(names, 2)
        add(s, t, rng.randint(2, 8), None, rng.random() < 0.33)
    edge_list = tuple(edges.values())
    used = list(dict.fromkeys(e.door for e in edge_list if e.door))
    doors = tuple(Door(d, frozenset(rng.sample(names, rng.randint(0, 1)))) for d in used)
    patterns: list[Pattern] = []
    for x in names[1:]:
        out = [e.target for e in edge_list if e.source == x]
        if (patterns or not out or any(e.door for e in edge_list if e.source == x)
                or rng.random() > 0.3):
            continue
        options = [set(rng.sample(out, rng.randint(1, len(out)))) for _ in range(rng.randint(2, 3))]
        options[-1] |= set(out) - set().union(*options)
        unique = tuple(dict.fromkeys(frozenset(o) for o in options))
        if len(unique) > 1:
            patterns.append(Pattern(x, unique))
    task = rng.choice(SHORTCUT_TASKS)
    if "b" in task and not b_at:    # a task proposition must label a region (as in ``worlds``)
        regions = regions[:-1] + (Region(names[-1], regions[-1].labels | {"b"}),)
    return World("shortcut", regions, "r0", edge_list, doors, tuple(patterns), task)


def grid_world(rng, max_doors: int = 4) -> World:
    """A small grid (2x2 to 3x3) with mostly unit costs (some 0 and 2), a known spanning tree,
    two-way doors on up to ``max_doors`` other streets, one or two goal cells (``a``) and, half
    of the time, one cell with successor patterns: many equally good routes, so that the
    strategies attaining a value differ in their worst and best cases (tie-breaking)."""
    w, h = rng.choice([(2, 2), (2, 3), (3, 3), (2, 4)])
    cells = [(x, y) for y in range(h) for x in range(w)]

    def name(c: tuple[int, int]) -> str:
        return f"c{c[0]}{c[1]}"

    goals = set(rng.sample(cells[1:], rng.choice([1, 1, 2])))
    regions = tuple(Region(name(c), frozenset({"a"} if c in goals else ())) for c in cells)
    streets = [(a, b) for a in cells for b in cells
               if a < b and abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1]
    rng.shuffle(streets)
    tree = {c: c for c in cells}

    def root(c):
        while tree[c] != c:
            c = tree[c]
        return c

    edges: list[Edge] = []
    doors: list[Door] = []
    for a, b in streets:
        cost = rng.choice([1, 1, 1, 1, 2, 0])
        if root(a) != root(b):
            tree[root(a)] = root(b)
            door = None
        elif rng.random() < 0.8 and len(doors) < max_doors:
            door = f"d{len(doors)}"
            doors.append(Door(door, frozenset()))
        else:
            continue
        edges += [Edge(name(a), name(b), cost, door), Edge(name(b), name(a), cost, door)]
    patterns = []
    free = [name(c) for c in cells[1:] if c not in goals
            and not any(e.door and e.source == name(c) for e in edges)]
    if free and rng.random() < 0.5:
        x = rng.choice(free)
        out = sorted(e.target for e in edges if e.source == x)
        options = {frozenset(rng.sample(out, rng.randint(1, len(out)))) for _ in range(3)}
        options.add(frozenset(out))
        if len(options) > 1:
            patterns.append(Pattern(x, tuple(sorted(options, key=sorted))))
    return World("grid", regions, name(cells[0]), tuple(edges), tuple(doors), tuple(patterns),
                 "F a")


# ----- named worlds ----------------------------------------------------------------------------
# Small worlds with hand-derived values (checked on every engine in test_engine_suite.py, the
# brute force in test_bruteforce.py, and every engine against both in test_differential.py).

# Algorithm 1 fooled by a second route. The robot must visit a (r3) and b (r2). Going for a
# first (r0 r1 r3, or r0 r3 directly, both cost 6) shows door d0 at r3: open, r3 -> r2 finishes
# at 7; closed, the robot walks back (15, against 12 in hindsight). Going for b first costs 12
# in every world. True regrets: a-first 3 (closed: 15 - 12), b-first 5 (open: 12 - 7).
# Eq. (8) scores a move by its worst cost minus the best cost of the *other* moves at the same
# vertex. With two routes to r3 each one is scored against the other's best case, 7, from the
# world where d0 is open, while its worst case, 15, happens where d0 is closed: 15 - 7 = 8.
# b-first is scored 12 - 7 = 5, so Algorithm 1 goes for b. Without the second route
# (r0 <-> r3), the only alternative to r1 is b-first, 15 - 12 = 3, and it chooses right.
SECOND_ROUTE = """\
world second_route
region r0
region r1
region r2 : b
region r3 : a
start r0
edge r0 <-> r1 cost 3
edge r0 <-> r2 cost 3
edge r1 <-> r3 cost 3
edge r0 <-> r3 cost 6
door d0 : r3 -> r2 cost 1
task "F a & F b"
environment open { d0 open }
environment closed { d0 closed }
"""


# Algorithm 1 compares worlds that are not the same world, and its eq. (19) value is not the
# regret of its strategy. From r0: via r1 (5) to r3 (6) is safe, 11; r2 (3) shows both doors:
# d0 open, r2 -> r3 at 0 (3 in all); d0 closed and d1 open, r2 r1 r3 (10); both closed, back
# through r0 (17, against 11 in hindsight). Going to r2 first has true regret 6. Eq. (8) scores
# it aVal - cVal = 17 - 6, the 6 being r1's best case (r0 r1 r2 r3 with both doors open, a world
# where hindsight pays 3): 11. Going to r1 first scores 13 - 3 = 10 (its worst case, r0 r1 r2 r1
# r3 with d1 open and d0 closed, against r2's best case from a world where d0 is open). So
# Algorithm 1 goes to r1 and claims 10, but that strategy's true regret is 8 (r0 r1 r3 = 11
# where d0 is open and d1 closed, against r0 r2 r3 = 3).
TWO_DOORS = """\
world two_doors
region r0
region r1
region r2
region r3 : a
start r0
edge r0 <-> r1 cost 5
edge r0 <-> r2 cost 3
edge r1 <-> r3 cost 6
door d0 : r2 -> r3 cost 0
door d1 : r1 <-> r2 cost 1 seen at r2
task "F a"
"""


# The best response must itself win in every world (eq. 6: min over Stra_phi). Door e is a
# one-way way into room r, whose only exit is door d to the target t; d can be seen from p.
# In the world where both are open, the cheapest path is s r t (2), but entering r without
# knowing d may trap the robot, so the best response there looks from p first: s p s r t (8).
# Against that, going straight to t (10) has regret 2; against the unrestricted 2 it would be 8,
# and the detour through p would look better (6), which is wrong.
TRAP = """\
world trap
region s
region p
region r
region t : a
start s
edge s -> t cost 10
edge s <-> p cost 3
door e : s -> r cost 1
door d : r -> t cost 1 seen at p
task "F a"
"""


# One-way doors into rooms whose exit may be closed: the best response in hindsight may not
# enter them (it must win in every world), so B is not the optimistic distance.
BINDING = {
    "trap": """
region s
region room
region goal : a
start s
edge s -> room cost 1
door d : room -> goal cost 1
edge s -> goal cost 10
task "F a"
""",
    "trap_with_look": """
region s
region hall
region room
region goal : a
start s
edge s -> hall cost 1
edge hall -> s cost 1
edge hall -> room cost 1
door d : room -> goal cost 1 seen at hall
edge s -> goal cost 9
task "F a"
""",
    "two_rooms": """
region s
region r1, r2
region goal : a
start s
edge s -> r1 cost 1
edge s -> r2 cost 2
door d1 : r1 -> goal cost 1
door d2 : r2 -> goal cost 1
edge r2 -> s cost 1
edge s -> goal cost 7
task "F a"
""",
    # Entering the room wins for knowing d1 (seen from the hall), but the play leaves by d2,
    # seen only inside: a play found with d1 open says nothing of B once d1 is known closed.
    "exit_seen_elsewhere": """
region s
region hall, room, side
region goal : a
start s
edge s <-> hall cost 3
edge s -> room cost 1
door d1 : room -> side cost 1 seen at hall
edge side -> goal cost 1
door d2 : room -> goal cost 1
edge s -> goal cost 10
task "F a"
""",
}


# Two strategies of the same minimum regret 4 with worst cases 20 and 18: a
# warehouse. The derivation is in test_tie_break.py.
WAREHOUSE = """\
# Aisle A is one-way for robots (a1 -> a2 -> a3), aisle B is two-way.
# The sorter's exit gates follow one of three daily patterns, seen only at the sorter.
world warehouse
region dock : dock
region j1
region a1
region a2
region a3
region b1
region b2
region j2
region rack_a : item
region rack_b : item
region sorter
region pack : packing
region returns
start dock
edge dock <-> j1 cost 1
edge j1 -> a1 cost 1
edge a1 -> a2 cost 1
edge a2 -> a3 cost 1
edge a3 -> j2 cost 1
edge j1 <-> b1 cost 2
edge b1 <-> b2 cost 2
edge b2 <-> j2 cost 2
edge b2 <-> rack_b cost 1
door rack_a_gate : a2 <-> rack_a cost 1 seen at a1
edge j2 <-> sorter cost 1
edge sorter -> pack cost 1
edge sorter -> returns cost 1
edge returns -> pack cost 4
successors sorter : {pack, j2} | {returns, j2} | {j2}
edge j2 <-> returns cost 3
task "F (item & F packing)"
environment good_day { sorter = 1, rack_a_gate open }
environment returns_day default closed { sorter = {returns, j2} }
environment jammed default open { sorter = 3 }
"""


# A task owed where possible, solved by hand (docs/design.md, "Tasks where possible"): two ways
# to the goal r3, through doors a and b seen at their sources. Looking at a first has regret 4
# (both closed: the robot stops after 1 + 1 + 2 = 4, where the best response pays 0), worst case
# 5 (a closed, b open) and best case 2; looking at b first has regret 5.
CUT_OFF = """\
region r0
region r1, r2
region r3 : goal
start r0
edge r0 <-> r1 cost 1
edge r0 <-> r2 cost 2
door a : r1 -> r3 cost 1
door b : r2 -> r3 cost 1
task "F goal" where possible
"""

"""Canadian Traveller Problem graphs (the instance format of the CTP literature) as worlds.

The format (``symreg import ctp``, docs/ctp.md): blank lines and comment lines ``c ...``
anywhere; one line ``p V E``; then E lines ``e u v p w``, an undirected edge between vertices
u and v (numbered from 1) of positive integer cost w, blocked with probability p. The traveller
starts at vertex 1 and must reach vertex V; an edge's status is seen at either endpoint.

As a world: regions ``v1`` .. ``vV``, ``vV`` labelled ``goal``; the k-th edge of the file is
the two-way door ``ek`` (one fact gating both directions, so it is seen from both ends) with
its probability. An edge that cannot be blocked (p = 0) is a known passage and one that always
is (p = 1) is left out: regret ranges over the worlds that can happen. With every edge
uncertain some world leaves no way to the goal, so the task is ``F goal where possible``,
or any task can be made winnable by an always-open rescue passage from start to goal.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from symreg.worlds import WHERE_POSSIBLE
from symreg.automaton import TaskError, translate
from symreg.errors import FileError, SpecError, SymregError
from symreg.model import Door, Edge, Region, World
from symreg.language.printer import as_name, to_srg
from symreg.words import plural

GOAL = "goal"
RESCUE = "rescue"   # the region halfway along a rescue passage when start and goal are adjacent
_INT = re.compile(r"[+-]?[0-9]+\Z")
_NUMBER = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?\Z")


@dataclass(frozen=True)
class GraphEdge:
    u: int
    v: int
    p: float     # the probability that the edge is blocked
    cost: int


@dataclass(frozen=True)
class Graph:
    name: str
    vertices: int
    edges: tuple[GraphEdge, ...]


def read_graph(path: str | Path) -> Graph:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise FileError(f"cannot read the graph: {error.strerror}", str(path)) from None
    except UnicodeDecodeError:
        raise SpecError("not a CTP graph: not a UTF-8 text file", str(path), 1, 1) from None
    return parse_graph(text, str(path), as_name(Path(path).stem, "ctp_"))


def parse_graph(text: str, path: str = "<graph>", name: str = "ctp") -> Graph:
    """The graph in ``text``; a SpecError at the line and column of the first problem."""
    header: tuple[int, int, int, str] | None = None     # V, E, its line and its text
    edges: list[GraphEdge] = []
    first: dict[tuple[int, int], int] = {}               # endpoints -> line of the edge
    lines = text.splitlines()
    for number, line in enumerate(lines, 1):
        fields = [(m.group(), m.start() + 1) for m in re.finditer(r"\S+", line)]
        if not fields or fields[0][0] == "c":
            continue

        def error(message: str, at: int = 0) -> SpecError:
            column = fields[at][1] if at < len(fields) else len(line) + 1
            return SpecError(message, path, number, column, line)

        kind = fields[0][0]
        if kind == "p":
            if header is not None:
                raise error(f"a second `p` line; the graph was announced at line {header[2]}")
            if len(fields) != 3:
                raise error(f"`p` takes two fields, V (vertices) and E (edges), not "
                            f"{len(fields) - 1}", min(len(fields), 3))
            count = [_integer(fields[i][0]) for i in (1, 2)]
            for i in (0, 1):
                if count[i] is None or count[i] < 0:
                    raise error(f"{('V', 'E')[i]} `{fields[i + 1][0]}` is not a whole number",
                                i + 1)
            if count[0] < 2:
                raise error(f"a CTP graph has at least 2 vertices, a start and a goal (V is "
                            f"{count[0]})", 1)
            header = (count[0], count[1], number, line)
        elif kind == "e":
            if header is None:
                raise error("an edge before the `p V E` line")
            if len(fields) != 5:
                raise error(f"`e` takes four fields u v p w (endpoints, blocking probability, "
                            f"cost), not {len(fields) - 1}", min(len(fields), 5))
            ends = []
            for i in (1, 2):
                end = _integer(fields[i][0])
                if end is None or not 1 <= end <= header[0]:
                    raise error(f"endpoint `{fields[i][0]}` is not a vertex: they are numbered "
                                f"1 to {header[0]}", i)
                ends.append(end)
            if ends[0] == ends[1]:
                raise error(f"the edge joins vertex {ends[0]} to itself", 2)
            pair = (min(ends), max(ends))
            if pair in first:
                raise error(f"a second edge between vertices {pair[0]} and {pair[1]}; the "
                            f"first is at line {first[pair]}", 1)
            p = float(fields[3][0]) if _NUMBER.match(fields[3][0]) else math.nan
            if not 0 <= p <= 1:
                raise error(f"probability `{fields[3][0]}` is not a number between 0 and 1", 3)
            cost = _integer(fields[4][0])
            if cost is None or cost < 1:
                raise error(f"cost `{fields[4][0]}` is not a positive integer", 4)
            if len(edges) == header[1]:
                raise error(f"more edges than the {header[1]} that the `p` line at line "
                            f"{header[2]} announces")
            first[pair] = number
            edges.append(GraphEdge(ends[0], ends[1], p, cost))
        else:
            raise error(f"a line of a CTP graph starts with `c`, `p` or `e`, not `{kind}`")
    if header is None:
        raise SpecError("not a CTP graph: no `p V E` line", path, max(len(lines), 1), 1,
                        lines[-1] if lines else "")
    if len(edges) != header[1]:
        raise SpecError(f"the `p` line announces {header[1]} edges but the file has "
                        f"{len(edges)}", path, header[2], 1, header[3])
    return Graph(name, header[0], tuple(edges))


def _integer(text: str) -> int | None:
    return int(text) if _INT.match(text) else None


def graph_text(graph: Graph, comments: tuple[str, ...] = ()) -> str:
    """The graph in the CTP format (``parse_graph`` reads back the same edges)."""
    lines = [f"c {c}" for c in comments] + [f"p {graph.vertices} {len(graph.edges)}"]
    lines += [f"e {e.u} {e.v} {_probability(e.p)} {e.cost}" for e in graph.edges]
    return "\n".join(lines) + "\n"


def _probability(p: float) -> str:
    """The shortest text that reads back as ``p`` (0 and 1 without a decimal point)."""
    return str(int(p)) if p in (0, 1) else repr(p)


def vertex(i: int) -> str:
    return f"v{i}"


def to_world(graph: Graph, task: str = "F " + GOAL, where_possible: bool = WHERE_POSSIBLE,
             rescue: int | str | None = None) -> World:
    """The graph as a world (see the module doc); ``rescue``: the cost of an always-open
    passage between start and goal, or "sum" for every edge's cost together (through a region
    ``rescue`` halfway, at costs rescue // 2 and the rest, where an edge already joins them)."""
    if rescue == "sum":
        rescue = max(1, sum(e.cost for e in graph.edges))
    try:
        propositions = translate(task).aps
    except TaskError as error:
        raise SymregError(f"the task {task!r}: {error.message}") from None
    other = sorted(set(propositions) - {GOAL})
    if other:
        raise SymregError(f"the task {task!r} names `{other[0]}`, but a CTP graph has one "
                          f"label, `{GOAL}` (vertex {graph.vertices})")
    start, goal = vertex(1), vertex(graph.vertices)
    regions = [Region(vertex(i), frozenset({GOAL}) if i == graph.vertices else frozenset())
               for i in range(1, graph.vertices + 1)]
    edges: list[Edge] = []
    doors: list[Door] = []
    for k, e in enumerate(graph.edges, 1):
        if e.p == 1:
            continue
        door = None
        if e.p > 0:
            door = f"e{k}"
            doors.append(Door(door, p_closed=e.p))
        a, b = vertex(e.u), vertex(e.v)
        edges += [Edge(a, b, e.cost, door), Edge(b, a, e.cost, door)]
    if rescue is not None:
        if rescue < 1:
            raise SymregError(f"the rescue passage costs a positive integer, not {rescue}")
        if any({e.source, e.target} == {start, goal} for e in edges):
            if rescue < 2:
                raise SymregError(f"vertices 1 and {graph.vertices} are joined by an edge, so "
                                  f"the rescue passage goes through a region of its own and "
                                  f"costs at least 2 (not {rescue})")
            regions.append(Region(RESCUE))
            half = rescue // 2
            edges += [Edge(start, RESCUE, half), Edge(RESCUE, start, half),
                      Edge(RESCUE, goal, rescue - half), Edge(goal, RESCUE, rescue - half)]
        else:
            edges += [Edge(start, goal, rescue), Edge(goal, start, rescue)]
    return World(graph.name, tuple(regions), start, tuple(edges), tuple(doors), (), task,
                 where_possible=where_possible)


def srg_text(world: World, source: str) -> str:
    """The world as ``.srg``, after a comment that says where it comes from."""
    return (f"# {source}: vertex 1 the start, the last one the goal, each uncertain edge ek a "
            f"door seen at both ends (symreg/worlds/ctp.py)\n" + to_srg(world))


def summary(world: World, graph: Graph) -> str:
    """What ``import ctp`` tells its user."""
    certain = [e.p for e in graph.edges if e.p in (0, 1)]
    parts = [plural(len(world.doors), "unknown door")]
    if certain.count(0):
        parts.append(f"{certain.count(0)} known (p = 0)")
    if certain.count(1):
        parts.append(f"{certain.count(1)} left out (p = 1)")
    return (f"{world.name}: {plural(graph.vertices, 'node')}, "
            f"{plural(len(graph.edges), 'edge')} ({', '.join(parts)}); task {world.task!r}"
            + (" where possible" if world.where_possible else ""))

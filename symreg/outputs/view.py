"""A strategy file as one self-contained web page (``symreg view``): the map, its doors, and
every play the strategy makes, to click through in a browser with no server and no network.

The page cannot run a BDD, so the strategy's whole play tree is computed here: every agent
vertex (region, task stage, knowledge) it reaches from the start in some world, found by
following the file's own ``Controller.choose`` through every reveal, with its move and, per
answer at the target, the next vertex. The page's script walks that tree in the world the user
sets. A world's regret needs the best response's cost there: where the winning-move
restriction cannot bind (``search.arena.binding``, or every passage two-way), that is the cheapest
path to acceptance in the fixed world, which the script finds itself by Dijkstra; elsewhere it
is tabulated for every world when they are few, else for the named worlds and the witness.
The witness (a world where the strategy's regret is attained) comes from the tree's ends:
each end's knowledge K is completed to a world where B(K) is attained.
"""

from __future__ import annotations

import json
import math
from itertools import product
from importlib import resources
from pathlib import Path
from typing import Optional

from symreg.errors import SymregError
from symreg.runtime.files import write_atomic
from symreg.model import OPEN, Spec, World
from symreg.reason import ending, stop_ending
from symreg.strategy import Controller, StrategyFile

MAX_VERTICES = 20_000
"""Agent vertices a page holds at most (each is a few dozen bytes of JSON; a play walks one
branch of them)."""

MAX_TABULATED = 1024
"""Where the best response is not a fixed-world shortest path, the worlds tabulated at most."""

MAX_COMPLETIONS = 256
"""Worlds an end of the play tree is completed to at most, for the witness (patterns the robot
has not seen take every value)."""

TEMPLATE = "view.html"
DATA_MARK = "/*SYMREG-DATA*/null"


def write_page(spec: Spec, file: StrategyFile, path: str | Path, backend: str = "cudd",
               limit: int = MAX_VERTICES) -> dict:
    """Check ``file`` against the spec's world and write its page to ``path``; returns the
    page's data (what the script reads)."""
    data = page_data(spec, file, backend, limit)
    write_atomic(path, render(data))
    return data


def render(data: dict) -> str:
    """The page: the template with the data inlined (``</`` escaped, so no text in it can
    end the script element)."""
    template = resources.files("symreg.outputs").joinpath(TEMPLATE).read_text(encoding="utf-8")
    text = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return template.replace(DATA_MARK, text, 1)


def page_data(spec: Spec, file: StrategyFile, backend: str = "cudd",
              limit: int = MAX_VERTICES) -> dict:
    """Everything the page's script reads: the drawing, the world's facts and passages, the
    task's step table, the play tree, the named worlds, the witness and the B it needs."""
    from symreg.api import make_engine
    from symreg.engines.search.arena import binding

    world = spec.world
    file.check_world(world)
    tree = play_tree(world, file, Controller(file, backend), limit)
    engine = make_engine(spec, backend=backend)     # the engine `simulate --strategy` asks

    def best(values: tuple) -> Optional[int]:
        """B of a complete world (None: no play does the task there, so B is 0 where the
        task is owed only where possible)."""
        return engine.best_response_cost(values)

    named = [{"name": e.name, "values": list(e.values)} for e in world.environments]
    # (the rule's plays are not in the tree, and the file's regret is its certificate's bound)
    witness = None if tree.rule_ends else _witness(world, best, tree, file)
    worlds = [tuple(e["values"]) for e in named] + ([tuple(witness["values"])] if witness else [])
    dijkstra = _two_way(world) or not binding(world, spec.automaton)
    if not dijkstra and world.environment_count <= MAX_TABULATED:
        worlds = list(world.all_environments())
    return {
        "world": world.name, "method": file.method, "tie_break": file.tie_break,
        "values": file.doc["values"], "where_possible": world.where_possible,
        **_drawing(spec),
        "regions": [{"name": r.name, "labels": sorted(r.labels)} for r in world.regions],
        "start": world.region_index[world.start],
        "edges": [[world.region_index[e.source], world.region_index[e.target], e.cost,
                   *_gate(world, e)] for e in world.edges],
        "facts": [{"name": f.name, "kind": f.kind, "domain": list(f.domain)}
                  for f in world.facts],
        "revealed_at": [list(world.revealed_at[x]) for x in world.region_names],
        "stages": file.doc["stages"],
        "tree": tree.to_json(),
        "rule": _rule(file) if tree.rule_ends else None,
        "environments": named, "witness": witness,
        "dijkstra": dijkstra,
        "best": {",".join(map(str, w)): best(w) for w in worlds},
    }


def _rule(file: StrategyFile) -> list:
    """The file's exploration rule as the page plays it (``symreg.explore``): per region, its
    passages [target, cost, the door's fact index or -1]."""
    return [[[t, w, gate.bit_length() - 1] for t, w, gate in passages]
            for passages in file.doc["rule"]["out"]]


def _two_way(world: World) -> bool:
    """Every passage has one back under the same door, and no pattern: the robot can always
    go back the way it came, so every move of a winning start wins, and the best response in
    a world is its cheapest path."""
    passages = {(e.source, e.target, e.door) for e in world.edges}
    return not world.patterns and all((t, s, d) in passages for s, t, d in passages)


def _gate(world: World, edge) -> list:
    """[fact index, the values under which the edge exists], or [-1, []] for a known one."""
    gate = world.gates.get(edge)
    return [-1, []] if gate is None else [gate[0], sorted(gate[1])]


class PlayTree:
    """The vertices a strategy visits, numbered in the order they are found. A vertex is
    [region, target, the move's cost, {answer: vertex}], where the target is DONE, STUCK or
    GAVE_UP where the play ends,
    and an answer is the values of the facts the target reveals that the vertex does not
    know, in fact order, joined by commas; ``roots`` are keyed likewise by the start's facts."""

    def __init__(self) -> None:
        self.ids: dict[tuple, int] = {}
        self.vertices: list[list] = []
        self.roots: dict[str, int] = {}
        self.why: dict[int, str] = {}       # a vertex where the strategy stops: why
        self.loops: dict[int, str] = {}     # a vertex a play comes back to: what it means
        self.ends: list[tuple[int, tuple, float]] = []  # (vertex, knowledge, cost; inf: a loop)
        self.rule_ends = 0                  # vertices where the rule takes over

    def to_json(self) -> dict:
        return {"roots": self.roots, "vertices": self.vertices,
                "why": {str(k): v for k, v in self.why.items()},
                "loops": {str(k): v for k, v in self.loops.items()}}


def _answer(values) -> str:
    return ",".join(map(str, values))


DONE, STUCK, GAVE_UP, RULE = -2, -1, -3, -4
"""How a play ends at a vertex: the task done; no move, or none that is passable (the strategy
fails there); the file stops there because the task, owed only where possible, is impossible in
every world that agrees with what the robot knows (``Controller.gives_up``). RULE: the file's
exploration rule decides from there (the table has no move), which the page computes itself;
such a vertex holds its task stage where the others hold a move's cost. A play the rule leads
never meets the table again: the table's vertices of one knowledge lie on one path of its
moves, which ends where the rule took over, so a play meeting one would go round a loop, and
an anytime answer's plays end (its certificate bounds them)."""


def play_tree(world: World, file: StrategyFile, controller: Controller,
              limit: int = MAX_VERTICES) -> PlayTree:
    """Every vertex the strategy visits from the start, in some world (``relation_by_play``
    does the same walk for a strategy in memory), up to where a file's exploration rule takes
    over (``RULE``: the page plays the rule itself, at any size); more than ``limit`` is an
    error."""
    step, accepting = file.doc["stages"]["step"], set(file.doc["stages"]["accepting"])
    index = world.region_index
    tree = PlayTree()
    todo: list[tuple[tuple, int]] = []      # vertices found, with the cost of reaching them

    def vertex(v: tuple, cost: int) -> int:
        if v in tree.ids:
            return tree.ids[v]
        if len(tree.vertices) == limit:
            raise SymregError(f"the strategy visits more than {limit} knowledge states "
                              f"(region, task stage, knowledge), more than a page holds; "
                              f"view a world with fewer doors the robot sees")
        tree.ids[v] = len(tree.vertices)
        tree.vertices.append([index[v[0]], DONE, 0, {}])
        todo.append((v, cost))
        return tree.ids[v]

    q0 = step[file.doc["stages"]["initial"]][index[world.start]]
    for k in world.reveal(world.no_knowledge, world.start):
        tree.roots[_answer(k[i] for i in world.revealed_at[world.start])] = \
            vertex((world.start, q0, k), 0)
    while todo:
        v, cost = todo.pop()
        x, q, k = v
        record = tree.vertices[tree.ids[v]]
        if q in accepting:
            tree.ends.append((tree.ids[v], k, cost))
            continue
        if controller.gives_up(v):
            record[1] = GAVE_UP
            tree.why[tree.ids[v]] = stop_ending(world, x, k)
            tree.ends.append((tree.ids[v], k, cost))
            continue
        if controller.rule is not None and controller.table_move(v) < 0:
            record[1], record[2] = RULE, q
            tree.rule_ends += 1
            continue
        target = controller.choose(v)
        edge = next((e for e in world.out_edges[x] if e.target == target
                     and world.exists(e, k)), None)
        if edge is None:
            record[1] = STUCK
            tree.why[tree.ids[v]] = (ending(world, x, k, looped=False) if target is None else
                                     f"the strategy moves from {x} to {target}, which is not "
                                     "passable")
            tree.ends.append((tree.ids[v], k, cost))
            continue
        record[1], record[2] = index[target], edge.cost
        q2 = step[q][index[target]]
        new = [i for i in world.revealed_at[target] if k[i] is None]
        for k2 in world.reveal(k, target):
            u = (target, q2, k2)
            if u in tree.ids:   # plays that meet know the same, so took the same way: a loop
                tree.loops[tree.ids[u]] = ending(world, target, k2, looped=True)
                tree.ends.append((tree.ids[u], k2, math.inf))
            record[3][_answer(k2[i] for i in new)] = vertex(u, cost + edge.cost)
    return tree


def _witness(world: World, best, tree: PlayTree, file: StrategyFile) -> Optional[dict]:
    """A world where the strategy's regret is attained: of the play tree's ends, the one of
    most regret, its knowledge K completed where B(K) = min B over K's completions is attained.
    For doors that is T_opt(K), every door K does not know open (docs/design.md, Fact 3);
    patterns K does not know take every value, up to ``MAX_COMPLETIONS`` worlds an end. Where
    the strategy does not guarantee the task, a world where it fails instead. Offered only
    where it agrees with the regret the file states."""
    worst, where = -math.inf, None
    for v, k, cost in tree.ends:
        worlds = _completions(world, k)
        if worlds is None:
            return None
        b, completion = min(((best(w) or 0, w) for w in worlds), key=lambda bw: bw[0])
        end = tree.vertices[v][1]       # (a loop's cost is infinite)
        regret = math.inf if end == STUCK else cost - b
        if regret > worst:
            worst, where = regret, completion
    stated = file.doc["values"].get("regret")
    if where is None or (worst != math.inf and worst != stated):
        return None
    return {"name": "witness" if worst != math.inf else "a world where the strategy fails",
            "values": list(where), "regret": None if worst == math.inf else worst}


def _completions(world: World, k: tuple) -> Optional[list[tuple]]:
    """The completions of knowledge k that may attain B(k): unknown doors open, unknown
    patterns at every value; None when they are more than ``MAX_COMPLETIONS``."""
    choices = [(v,) if v is not None else (OPEN,) if f.kind == "door" else range(len(f.domain))
               for f, v in zip(world.facts, k)]
    if math.prod(len(c) for c in choices) > MAX_COMPLETIONS:
        return None
    return list(product(*choices))


def _drawing(spec: Spec) -> dict:
    """Where everything is drawn, in SVG user units (y downwards): the regions, the passages
    (through the map's cells when the .srg carries its map, as ``symreg import movingai``
    writes it), each door's mark, and the map's walls as runs of cells per row."""
    from symreg.worlds.mapworld import embedded_map
    from symreg.outputs.plot import crossing, known_area, layout, leg, passages

    world = spec.world
    backdrop = embedded_map(spec.path)
    pos = layout(world)
    if backdrop is None:      # the plots' y goes up, the page's down
        pos = {name: (x, -y) for name, (x, y) in pos.items()}
    route = backdrop if backdrop is not None and set(world.region_names) <= set(
        backdrop.cells) else None
    lines, marks = [], {}
    for e, back in passages(world):
        gate = world.gates.get(e)
        points = leg(pos, route, e.source, e.target)
        lines.append({"ends": [world.region_index[e.source], world.region_index[e.target]],
                      "points": [[round(x, 2), round(y, 2)] for x, y in points],
                      "fact": -1 if gate is None else gate[0], "one_way": back is None})
        if gate is not None and gate[0] not in marks:
            f = world.facts[gate[0]]
            x, y = crossing(pos, route, e.source, e.target) if f.kind == "door" else pos[e.source]
            marks[gate[0]] = [round(x, 2), round(y, 2)]
    for i, f in enumerate(world.facts):     # a door seen somewhere but gating nothing
        marks.setdefault(i, list(pos[min(f.revealed_at)]) if f.revealed_at else [0, 0])
    xs, ys = [p[0] for p in pos.values()], [p[1] for p in pos.values()]
    if backdrop is not None:    # the known area, not the canvas (a SLAM map is mostly unknown)
        grid = backdrop.grid
        left, right, top, bottom = known_area(
            (x for cells in backdrop.cells.values() for x in cells), grid.width, grid.height)
        box = [left, top, right - left, bottom - top]
    else:
        box = [min(xs), min(ys), max(xs) - min(xs), max(ys) - min(ys)]
    unit = max(box[2], box[3], 1) / max(math.sqrt(len(world.regions)) + 1,
                                        ON_MAP if backdrop is not None else 0)
    pad = unit * 0.6 if backdrop is None else 0
    points = [marks[i] for i in range(len(world.facts))]
    return {"at": [[round(pos[n][0], 2), round(pos[n][1], 2)] for n in world.region_names],
            "passages": lines, "marks": points,
            "walls": _walls(backdrop.grid) if backdrop is not None else [],
            "box": [round(box[0] - pad, 2), round(box[1] - pad, 2), round(box[2] + 2 * pad, 2),
                    round(box[3] + 2 * pad, 2)],
            "unit": round(unit, 3), "mark": round(mark_size(points, MARK * unit), 3),
            "on_map": backdrop is not None}


MARK = 0.3   # a fact's mark, in the page's unit, where the marks are far enough apart
ON_MAP = 10  # on a map, the page's unit is at most a tenth of the known area: a few rooms
             # on a map are not a few boxes on a page, and the map shows their size


def mark_size(points: list, largest: float) -> float:
    """The side of the facts' square marks: ``largest``, or less where two marks would
    overlap (nine doors between pillars are nine squares, not one blob)."""
    gaps = [max(abs(p[0] - q[0]), abs(p[1] - q[1])) for i, p in enumerate(points)
            for q in points[i + 1:]]
    return min([largest] + [0.8 * g for g in gaps if g > 0])


def _walls(grid) -> list[list[int]]:
    """[row, first column, length] of every run of blocked cells."""
    runs = []
    for r, row in enumerate(grid.rows):
        c = 0
        while c < grid.width:
            if grid.free((r, c)):
                c += 1
                continue
            start = c
            while c < grid.width and not grid.free((r, c)):
                c += 1
            runs.append([r, start, c - start])
    return runs

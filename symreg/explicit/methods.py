"""The synthesis methods on the explicit arena, each returning a positional strategy table.

- ``exact``: the min-max game with terminal payoff -B(K) (DESIGN.md, Fact 2): minimum regret;
- ``worst-case``: the min-max game with payoff 0 (the standard game-based planner);
- ``optimistic``: free-space assumption, replanning at every vertex as if unknown doors were
  open (and unknown successor patterns allowed every successor);
- ``paper``: Algorithm 1 of the paper, in ``paper.py``.
"""

from __future__ import annotations

import heapq
from typing import Optional

from ..model import Knowledge
from .arena import Arena, Vertex
from .evaluate import BestResponse

Table = dict[Vertex, Optional[str]]


def exact(arena: Arena, best: BestResponse) -> tuple[Table, float]:
    values, strategy = arena.minmax(lambda v: -best(v[2])[0])
    return {v: m.target for v, m in strategy.items()}, max(values[v] for v in arena.initial)


def worst_case(arena: Arena) -> tuple[Table, float]:
    values, strategy = arena.minmax(lambda v: 0)
    return {v: m.target for v, m in strategy.items()}, max(values[v] for v in arena.initial)


def optimistic(arena: Arena) -> Table:
    """At (x, q, K) take the first step of a shortest path in the world where every fact K does
    not know is as favourable as it can be; ties go to fewer steps, then to edge order."""
    distances: dict[Knowledge, dict] = {}
    table: Table = {}
    for v in arena.vertices:
        if arena.accepting(v):
            continue
        x, q, k = v
        if k not in distances:
            distances[k] = _optimistic_distances(arena, k)
        dist = distances[k]
        choices = [((m.cost + dist[(m.target, m.outcomes[0][1])][0],
                     dist[(m.target, m.outcomes[0][1])][1] + 1), i, m.target)
                   for i, m in enumerate(arena.moves[v])
                   if (m.target, m.outcomes[0][1]) in dist]
        table[v] = min(choices)[2] if choices else None
    return table


def _optimistic_distances(arena: Arena, k: Knowledge) -> dict[tuple[str, int], tuple[int, int]]:
    """(cost, steps) from each product state (x, q) to acceptance in the optimistic world of K."""
    world, dfa = arena.world, arena.automaton
    back: dict[tuple[str, int], list] = {}
    states = [(x, q) for x in world.region_names for q in range(dfa.num_states)]
    for x, q in states:
        if q in dfa.accepting:
            continue
        for e in world.out_edges[x]:
            gate = world.gates.get(e)
            if gate is None or k[gate[0]] in gate[1] or (k[gate[0]] is None and gate[1]):
                back.setdefault((e.target, dfa.step(q, world.labels(e.target))), []).append(
                    ((x, q), e.cost))
    dist: dict[tuple[str, int], tuple[int, int]] = {}
    heap = [((0, 0), s) for s in states if s[1] in dfa.accepting]
    while heap:
        d, s = heapq.heappop(heap)
        if s in dist:
            continue
        dist[s] = d
        for p, w in back.get(s, ()):
            if p not in dist:
                heapq.heappush(heap, ((d[0] + w, d[1] + 1), p))
    return dist


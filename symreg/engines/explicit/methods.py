"""The synthesis methods on the explicit arena, each returning a positional strategy table.

- ``exact``: the min-max game with terminal payoff -B(K) (docs/design.md, Fact 2): minimum regret;
- ``worst-case``: the min-max game with payoff 0 (the standard game-based planner);
  both break ties among the moves attaining their value as ``Arena.strategy`` says;
- ``optimistic``: free-space assumption, replanning at every vertex as if unknown doors were
  open (and unknown successor patterns allowed every successor);
- ``paper``: Algorithm 1 of the paper, in ``paper.py``.
"""

from __future__ import annotations

import heapq
from functools import lru_cache
from typing import Callable, Optional

from symreg.model import CLOSED, Knowledge
from symreg.engines.explicit.arena import INF, Arena, Vertex, canonical
from symreg.engines.explicit.evaluate import BestResponse

Table = dict[Vertex, Optional[str]]


def exact(arena: Arena, best: BestResponse, tie_break: str = "none") -> Table:
    return arena.strategy(arena.minmax(lambda v: -best(v[2])[0]), tie_break)


def worst_case(arena: Arena, tie_break: str = "none") -> Table:
    return arena.strategy(arena.minmax(lambda v: 0), tie_break)


def optimistic(arena: Arena) -> Table:
    """At (x, q, K) take the first step of a shortest path in the world where every fact K does
    not know is as favourable as it can be (K is a static parameter of that plan)."""
    plan = free_space(arena.world, arena.automaton)
    return {v: plan(v) for v in arena.vertices if not arena.terminal(v)}


def free_space(world, dfa, plans: int = 1024) -> Callable[[Vertex], Optional[str]]:
    """The optimistic method as a rule a robot computes online, at any size: at (x, q, K) the
    first step of ``optimistic_plan`` for K (None: stop). The last ``plans`` plans are kept; in
    a door world T_opt(K) depends only on the doors K knows closed, so one plan serves every K
    with the same ones."""
    doors_only = not world.patterns

    @lru_cache(maxsize=plans)
    def plan(k: Knowledge) -> dict:
        return optimistic_plan(world, dfa, k)

    def choose(v: Vertex) -> Optional[str]:
        x, q, k = v
        if doors_only:
            k = tuple(CLOSED if value == CLOSED else None for value in k)
        return plan(k).get((x, q))
    return choose


def optimistic_plan(world, dfa, k: Knowledge) -> dict:
    """The canonical shortest-path strategy over product states (x, q) in T_opt(k)."""
    def moves(s):
        x, q = s
        out = []
        for e in world.out_edges[x]:
            gate = world.gates.get(e)
            if gate is None or k[gate[0]] in gate[1] or (k[gate[0]] is None and gate[1]):
                out.append((e.target, e.cost, ((e.target, dfa.step(q, world.labels(e.target))),)))
        return out

    states = [(x, q) for x in world.region_names for q in range(dfa.num_states)]
    accepting = lambda s: s[1] in dfa.accepting  # noqa: E731
    back: dict = {}
    for s in states:
        if not accepting(s):
            for _, w, (t,) in moves(s):
                back.setdefault(t, []).append((s, w))
    dist: dict = {}
    heap = [(0, s) for s in states if accepting(s)]
    while heap:
        d, s = heapq.heappop(heap)
        if s in dist:
            continue
        dist[s] = d
        for p, w in back.get(s, ()):
            if p not in dist:
                heapq.heappush(heap, (d + w, p))
    value = {s: dist.get(s, INF) for s in states}
    return canonical(states, value, accepting, moves, world.region_index)

"""Distances from the start over the world's passages, for the bounds of the symbolic engine
(B's search, the envelope): the plain play's cost, and the product states by their distance
with every passage open, as BDDs."""

from __future__ import annotations

import bisect
import heapq
from typing import Callable, Optional

from symreg.automaton import TaskAutomaton
from symreg.model import Edge, World


def distances_from_start(enc) -> Callable:
    """t -> the (x, q) whose distance g0 from the start, every passage open, is at most t."""
    g0 = _distances(enc.world, enc.automaton, lambda e: True)
    steps, sets, u = [], [], enc.bdd.false
    for (x, q), g in sorted(g0.items(), key=lambda item: item[1]):
        u |= enc.region(x) & enc.stage(q)
        if steps and steps[-1] == g:
            sets[-1] = u
        else:
            steps.append(g)
            sets.append(u)

    def near(t):
        i = bisect.bisect_right(steps, t)
        return sets[i - 1] if i else enc.bdd.false
    return near


def plain_distance(world: World, dfa: TaskAutomaton) -> Optional[int]:
    """The least cost of finishing the task over the passages no hidden fact gates: a play
    that exists, and wins, in every world (None where there is none)."""
    plain = _distances(world, dfa, lambda e: e not in world.gates)
    return min((g for (x, q), g in plain.items() if q in dfa.accepting), default=None)


def _distances(world: World, dfa: TaskAutomaton, passable: Callable[[Edge], bool]) -> dict:
    """The least cost from the start to each (x, q) over the passable edges (none out of an
    accepting stage: the task is done there)."""
    q0 = dfa.step(dfa.initial, world.labels(world.start))
    dist = {(world.start, q0): 0}
    heap = [(0, world.start, q0)]
    while heap:
        g, x, q = heapq.heappop(heap)
        if g > dist[(x, q)] or q in dfa.accepting:
            continue
        for e in world.out_edges[x]:
            if passable(e):
                v, h = (e.target, dfa.step(q, world.labels(e.target))), g + e.cost
                if v not in dist or h < dist[v]:
                    dist[v] = h
                    heapq.heappush(heap, (h, *v))
    return dist

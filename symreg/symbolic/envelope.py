"""The envelope: the vertices an optimal strategy may visit, found from bounds before any value
layer is built (docs/design.md, "The symbolic algorithms"). Door worlds only, where the bounds
hold.

An optimal strategy that reaches v = (x, q, K) with cost g has g + V(v) <= V(start): every
continuation from v is the end of one of its plays. Three bounds turn that into a set computed
without a forward image over the knowledge (which explodes: the knowledge gathered along every
path):

- g >= g0(x, q), the distance from the start with every door open;
- V(v) >= d_opt(v) - B(K) (regret; d_opt(v) for the worst case): no play is shorter in T_opt(K),
  and a play there ends knowing K_end with T_opt(K_end) = T_opt(K), so B(K_end) = B(K);
- V(start) <= U = d_plain - min B(K0) (d_plain for the worst case): the plan over the passages no
  door gates costs d_plain in every world, and B only grows along a play.

So P = {v : g0(x, q) + d_opt(v) <= U + B(K)} holds every vertex of every optimal strategy. The
layers restricted to P are the exact values at those vertices (elsewhere in P an upper bound),
and the moves that attain them there are the same, so the extracted strategy is too.
"""

from __future__ import annotations

import bisect
import heapq
from typing import Callable, Optional

from typing import TYPE_CHECKING

from ..automaton import TaskAutomaton
from ..model import Edge, World
from .arena import SymbolicArena
from .layers import Layers, value_layers

if TYPE_CHECKING:  # best imports plain_distance from here
    from .best import BestResponse


def envelope(arena: SymbolicArena, best: BestResponse, optimistic: Callable[[], Layers],
             regret: bool) -> Optional[object]:
    """P over (x, q, K) for the regret (``regret``) or the worst-case game; None where the
    bounds do not hold (a hidden fact that is not a door). ``optimistic()`` gives the layers
    of d_opt (``optimistic_distances``), asked for only where the bounds hold."""
    enc, bdd = arena.enc, arena.enc.bdd
    world, dfa = enc.world, enc.automaton
    bound = plain_distance(world, dfa)
    if any(f.kind != "door" for f in world.facts) or bound is None:  # (None: not winnable)
        return None
    d_opt = optimistic()
    levels = [(0, bdd.true)]
    if regret:
        bound -= min(best.value_of(enc.knowledge(k))
                     for k in world.reveal(world.no_knowledge, world.start))
        values, sets = best.values, best.layers.sets
        levels = [(b, u & ~sets[i - 1] if i else u) for i, (b, u) in enumerate(zip(values, sets))]
    near = distances_from_start(enc)
    inside, previous = bdd.false, bdd.false
    for c, d in zip(d_opt.values, d_opt.sets):
        # where d_opt = c: g0 <= bound + B(K) - c, built from small sets over K and over
        # (x, q) first, then one conjunction with the large ring (rooms 32 / 48: 3111 pairs of
        # values, each a conjunction with a large layer before)
        allowed = bdd.false
        for b, knowledge in levels:
            allowed |= knowledge & near(bound + b - c)
        inside |= d & ~previous & allowed
        previous = d
    return inside & enc.invariant


def optimistic_distances(arena: SymbolicArena, progress=None) -> Layers:
    """d_opt(x, q, K): the distance to acceptance over the passages some completion of K has,
    K a static parameter."""
    return value_layers(arena, lambda c: arena.enc.accepting, [0], reveal="none",
                        moves=arena.optimistic_moves, progress=progress)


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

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

from typing import Callable, Optional

from symreg.engines.symbolic.arena import SymbolicArena
from symreg.engines.symbolic.best import BestResponse
from symreg.engines.symbolic.distances import distances_from_start, plain_distance
from symreg.engines.symbolic.layers import Layers, value_layers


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

"""Value-layered fixpoints (docs/design.md): a value function as sets D_c = {v : Val(v) <= c}.

Costs are integers, so each layer is a least fixpoint over the layers before it, through
predecessors (``value_layers``: the game's values; ``world_layers``: the distances in every
world at once, for B(K)):

    D_c = mu Z. D_prev | Term_c | U_{w>0} Pre_w(D_{c-w}) | Pre_0(Z)

Only values where something can change are visited: the terminal values, then c + w for each
layer value c that added vertices and each positive edge cost w. The iterates of each layer's
fixpoint are kept (``ranks``): a vertex that enters at iterate j > 0 has a zero-cost move into
iterate j - 1, so a strategy taken from them cannot loop on zero-cost cycles. Every set a
function here returns is over (x, q, K) (strategies: and x'; ``world_layers``: (x, q, S, C) in
the same variables), which is asserted on the largest layer and on the strategy.
"""

from __future__ import annotations

import bisect
import heapq
from dataclasses import dataclass, field
from typing import Callable, Optional

from symreg.engines.symbolic.arena import RevealMode, SymbolicArena, check_reveal, least_fixpoint


@dataclass
class Layers:
    values: list = field(default_factory=list)   # ascending, the values where D changes
    sets: list = field(default_factory=list)     # D_c for each value
    ranks: list = field(default_factory=list)    # per layer: the new vertices of each iterate
    targets: list = field(default_factory=list)  # per layer: D_c seen from the mover
    false: object = None

    def at(self, c):
        """D_c: the largest layer whose value is <= c (false below the first)."""
        i = bisect.bisect_right(self.values, c)
        return self.sets[i - 1] if i else self.false

    def value_of(self, point) -> Optional[float]:
        """The value of one vertex (a cube), or None when it is in no layer (infinite)."""
        lo, hi = 0, len(self.sets)
        while lo < hi:
            mid = (lo + hi) // 2
            if (point & self.sets[mid]) == self.false:
                lo = mid + 1
            else:
                hi = mid
        return self.values[lo] if lo < len(self.sets) else None

    @property
    def final(self):
        return self.sets[-1] if self.sets else self.false


def value_layers(arena: SymbolicArena, terminal: Callable, terminal_values: list,
                 reveal: RevealMode = "all", moves=None, stop=None, progress=None) -> Layers:
    """Backward: the value layers of the game whose moves are ``moves`` (default: the arena's)
    and whose environment answers as ``reveal`` says ("all": min-max, "some": cooperative,
    "none": a fixed world), D_c = mu Z. D_prev | Term_c | U_{w>0} Pre_w(D_{c-w}) | Pre_0(Z).

    ``terminal(c)`` is the set of terminal vertices whose payoff is <= c (increasing in c);
    ``terminal_values`` the payoffs that occur. Each layer is seen from the mover once
    (``arena.target``) and shared by every edge cost. Stops early once ``stop`` is inside a
    layer."""
    check_reveal(reveal)
    moves = arena.moves if moves is None else moves
    layers = _layered(arena, moves, terminal, terminal_values,
                      seen=lambda z: arena.target(z, reveal),
                      step=lambda target, w: arena.pre_of_target(target, w, moves),
                      stop=stop, progress=progress)
    _assert_support(arena, [layers.final], arena.current_vars)
    return layers


def world_layers(arena: SymbolicArena, terminal, moves, inside=None, stop=None,
                 progress=None) -> Layers:
    """Backward, in every world at once: over (x, q, S, C), S the facts the robot knows and C
    the world (``arena.seen_in_a_world``), D_c = {vertices from which ``moves`` reach
    ``terminal`` with cost <= c}. The environment does not answer (C is fixed); arriving at a
    region adds the facts seen there to S. ``inside(c)``, where given, keeps in D_c only the
    vertices in it (decreasing in c): the layers stop where it is empty."""
    bdd = arena.enc.bdd
    layers = _layered(arena, moves, lambda c: terminal, [0],
                      seen=lambda z: arena.enc.prime(arena.seen_in_a_world(z)),
                      step=lambda target, w: bdd.and_exists(moves[w], target,
                                                            arena.enc.next_vars),
                      stop=stop, inside=inside, progress=progress)
    _assert_support(arena, [layers.final], arena.current_vars)
    return layers


def _layered(arena: SymbolicArena, moves, terminal: Callable, terminal_values: list,
             seen: Callable, step: Callable, stop=None, inside=None, progress=None) -> Layers:
    """The layering both functions share: ``step(seen(D), w)`` is what a cost-w move adds
    from layer D, kept only ``inside(c)`` where given. Only values where something can change
    are visited: the terminal values, then c + w for each value c that added vertices and
    each positive edge cost w. (Stepping only the vertices that entered at c - w, which an
    image allows, was slower: docs/bench/decisions.md, "B(K) in every world at once".)"""
    bdd = arena.enc.bdd
    positive = [w for w in sorted(moves) if w > 0]
    layers = Layers(false=bdd.false)
    heap = sorted(set(terminal_values))
    done = set()
    d = bdd.false
    while heap:
        c = heapq.heappop(heap)
        if c in done:
            continue
        done.add(c)
        keep = bdd.true if inside is None else inside(c)
        if keep == bdd.false:
            break
        z = terminal(c)
        for w in positive:
            i = bisect.bisect_right(layers.values, c - w)
            if i:
                z |= step(layers.targets[i - 1], w)
        z = d | (z & keep)
        ranks = [z & ~d]
        if 0 in moves:
            z, added = least_fixpoint(z, lambda u: step(seen(u), 0) & keep)
            ranks += added[1:]
        if z == d:
            continue
        layers.values.append(c)
        layers.sets.append(z)
        layers.ranks.append(ranks)
        layers.targets.append(seen(z))
        d = z
        if progress:
            progress(c)
        if stop is not None and (stop & ~d) == bdd.false:
            break
        for w in positive:
            if c + w not in done:
                heapq.heappush(heap, c + w)
    return layers


def _assert_support(arena: SymbolicArena, sets, allowed) -> None:
    for u in sets:
        assert arena.enc.bdd.support(u) <= allowed, arena.enc.bdd.support(u) - allowed


def attractor(arena: SymbolicArena, target, progress=None):
    """mu Z. target | CPre(Z) over the moves of every cost at once: the winning region (costs
    do not matter here, so one relation and one reveal per round); ``progress()`` after each
    round."""
    every = {0: arena.every_move}
    return least_fixpoint(target, lambda z: arena.pre(z, 0, "all", every), progress)[0]


def extract(arena: SymbolicArena, layers: Layers, reveal: RevealMode = "all", moves=None):
    """A positional strategy S(x, q, K, x') attaining every layer, determinized.

    A vertex entering layer c at iterate 0 takes a positive-cost move into D_{c-w}; one
    entering at iterate j > 0 a zero-cost move into iterate j - 1. Among the moves left, the
    smallest next-region code wins (the explicit engine uses the same rule).
    """
    check_reveal(reveal)
    enc, bdd = arena.enc, arena.enc.bdd
    moves = arena.moves if moves is None else moves
    positive = [w for w in sorted(moves) if w > 0]
    s = bdd.false
    for i, c in enumerate(layers.values):
        before = layers.sets[i - 1] if i else bdd.false
        entering = layers.ranks[i][0]
        for w in positive:
            j = bisect.bisect_right(layers.values, c - w)
            if j:  # the entering vertices' moves first: smaller than every move into the layer
                s |= arena.into_target(layers.targets[j - 1], w, {w: entering & moves[w]})
        z = before | entering
        for new in layers.ranks[i][1:]:
            s |= new & arena.into(z, 0, reveal, moves)
            z |= new
    s = determinize(enc, bdd.exist(list(enc.layout.qp), s))
    _assert_support(arena, [s], arena.current_vars | set(enc.layout.xp))
    return s


def attaining(arena: SymbolicArena, layers: Layers, initial) -> dict:
    """The moves attaining the value function of ``layers`` (a min-max game over the arena's
    moves) at the vertices they reach from ``initial``: Att_w = U_c (D_c - D_prev) & Move_w &
    every outcome in D_{c-w}, by cost w, over (x, q, K, x', q'). Zero-cost moves that stay
    inside D_c attain too (they may loop). Found forwards, a frontier at a time: a strategy
    that takes them goes nowhere else, and most of the layers are elsewhere."""
    bdd = arena.enc.bdd
    exact = [u & ~layers.sets[i - 1] if i else u for i, u in enumerate(layers.sets)]
    out = {w: bdd.false for w in arena.moves}
    reached = frontier = initial
    while frontier != bdd.false:
        step = bdd.false
        for i, c in enumerate(layers.values):
            here = frontier & exact[i]
            if here == bdd.false:
                continue
            for w, m in arena.moves.items():
                j = bisect.bisect_right(layers.values, c - w)
                if j:
                    att = arena.into_target(layers.targets[j - 1], w, {w: here & m})
                    out[w] |= att
                    step |= att
        frontier = arena.post(frontier, step) & ~reached
        reached |= frontier
    return out


def determinize(enc, s):
    """Keep, for each (x, q, K), only the smallest x' code that ``s`` allows."""
    bdd = enc.bdd
    xp = list(enc.layout.xp)
    for bit in reversed(xp):  # most significant bit first
        zero = s & ~bdd.var(bit)
        has_zero = bdd.exist(xp, zero)
        s = zero | (s & bdd.var(bit) & ~has_zero)
    return s

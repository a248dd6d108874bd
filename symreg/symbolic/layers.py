"""Value-layered fixpoints (DESIGN.md): a value function as sets D_c = {v : Val(v) <= c}.

Costs are integers, so each layer is a least fixpoint over the layers before it:

    D_c = mu Z. D_prev | Term_c | U_{w>0} Pre_w(D_{c-w}) | Pre_0(Z)

Only values where something can change are visited: the terminal values, then c + w for each
layer value c that added vertices and each positive edge cost w. The iterates of each layer's
fixpoint are kept (``ranks``): a vertex that enters at iterate j > 0 has a zero-cost move into
iterate j - 1, so a strategy taken from them cannot loop on zero-cost cycles.
"""

from __future__ import annotations

import bisect
import heapq
from dataclasses import dataclass, field
from typing import Callable, Optional

from .arena import SymbolicArena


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
                 reveal: str = "all", moves=None, stop=None, progress=None,
                 step: Optional[Callable] = None) -> Layers:
    """The min-max (reveal "all"), cooperative ("some") or fixed-world ("none") value layers.

    ``terminal(c)`` is the set of terminal vertices whose payoff is <= c (increasing in c);
    ``terminal_values`` the payoffs that occur. ``step(target, w)`` maps a layer seen from the
    mover (``arena.target``, computed once per layer and shared by every edge cost) to its
    predecessors; the forward search of ``best.py`` passes a successor function instead.
    Stops early once ``stop`` is inside a layer.
    """
    bdd = arena.enc.bdd
    moves = arena.moves if moves is None else moves
    if step is None:
        def step(z, w):
            return arena.pre_of_target(arena.target(z, reveal), w, moves)
        seen = lambda z: arena.target(z, reveal)  # noqa: E731
        step_seen = lambda t, w: arena.pre_of_target(t, w, moves)  # noqa: E731
    else:
        seen = lambda z: z  # noqa: E731
        step_seen = step
    positive = [w for w in sorted(moves) if w > 0]
    layers = Layers(false=bdd.false)
    targets = layers.targets    # each layer seen from the mover, computed once
    heap = sorted(set(terminal_values))
    done = set()
    d = bdd.false
    while heap:
        c = heapq.heappop(heap)
        if c in done:
            continue
        done.add(c)
        z = d | terminal(c)
        for w in positive:
            i = bisect.bisect_right(layers.values, c - w)
            if i:
                z |= step_seen(targets[i - 1], w)
        ranks = [z & ~d]
        if 0 in moves:
            while True:
                z2 = z | step(z, 0)
                if z2 == z:
                    break
                ranks.append(z2 & ~z)
                z = z2
        if z == d:
            continue
        layers.values.append(c)
        layers.sets.append(z)
        layers.ranks.append(ranks)
        targets.append(seen(z))
        d = z
        if progress:
            progress(c)
        if stop is not None and (stop & ~d) == bdd.false:
            break
        for w in positive:
            if c + w not in done:
                heapq.heappush(heap, c + w)
    return layers


def attractor(arena: SymbolicArena, target, reveal: str = "all", progress=None):
    """mu Z. target | Pre(Z) over the moves of every cost at once: the winning region when
    reveal is "all" (costs do not matter here, so one relation and one reveal per round);
    ``progress()`` after each round."""
    every = {0: arena.every_move}
    z = target
    while True:
        z2 = z | arena.pre(z, 0, reveal, every)
        if z2 == z:
            return z
        z = z2
        if progress:
            progress()


def extract(arena: SymbolicArena, layers: Layers, reveal: str = "all", moves=None):
    """A positional strategy S(x, q, K, x') attaining every layer, determinized.

    A vertex entering layer c at iterate 0 takes a positive-cost move into D_{c-w}; one
    entering at iterate j > 0 a zero-cost move into iterate j - 1. Among the moves left, the
    smallest next-region code wins (the explicit engine uses the same rule).
    """
    enc, bdd = arena.enc, arena.enc.bdd
    moves = arena.moves if moves is None else moves
    positive = [w for w in sorted(moves) if w > 0]
    s = bdd.false
    for i, c in enumerate(layers.values):
        before = layers.sets[i - 1] if i else bdd.false
        good = bdd.false
        for w in positive:
            j = bisect.bisect_right(layers.values, c - w)
            if j:
                good |= arena.into_target(layers.targets[j - 1], w, moves)
        z = before | layers.ranks[i][0]
        s |= layers.ranks[i][0] & good
        for new in layers.ranks[i][1:]:
            s |= new & arena.into(z, 0, reveal, moves)
            z |= new
    s = bdd.exist(list(enc.layout.qp), s)
    return determinize(enc, s)


def determinize(enc, s):
    """Keep, for each (x, q, K), only the smallest x' code that ``s`` allows."""
    bdd = enc.bdd
    xp = list(enc.layout.xp)
    for bit in reversed(xp):  # most significant bit first
        zero = s & ~bdd.var(bit)
        has_zero = bdd.exist(xp, zero)
        s = zero | (s & bdd.var(bit) & ~has_zero)
    return s

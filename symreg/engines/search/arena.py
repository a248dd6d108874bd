"""The search's arena: knowledge vertices as keys, and what bounds their values, built once.

A vertex (x, q, K) of the regret game is the key (s, known, opened): a product state
(``product.py``) and K's two masks over the atoms (``atoms.py``). The game, the tie-break and
the evaluations all walk these keys and ask the same distances (``rows.py``) and B(K)
(``bounds.py``); ``build`` makes each part from the ones it needs, in that order.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from typing import Optional

from symreg.automaton import TaskAutomaton
from symreg.explore import Explore
from symreg.model import World
from symreg.engines.search.atoms import Atoms
from symreg.engines.search.bounds import BestResponse, binds
from symreg.engines.search.product import Product, reversible
from symreg.engines.search.rows import Distances
from symreg.engines.search.winning import WinningRegion

Key = tuple[int, int, int]
LEAP_STATES = 64
"""States a vertex's leaps may pass through; beyond, its moves are single steps (a Dijkstra to
every event over a large known map costs more than the walks it saves: docs/bench/decisions.md,
"Leaps to the next thing learnt")."""


@dataclass(frozen=True)
class Arena:
    world: World
    atoms: Atoms
    graph: Product
    dist: Distances
    best: BestResponse
    rule: Optional[Explore]
    """Where the task is owed only where possible (in a reversible door world): what the
    strategy does where no proven move is remembered, and the bound of a vertex with no sure
    path (``symreg.explore``)."""

    def roots(self) -> list[Key]:
        """The start's vertices, after what standing there reveals."""
        g = self.graph
        return self.atoms.outcomes(self.atoms.seen[g.x0], 0, 0, g.start)

    def after(self, key: Key, t: int) -> list[Key]:
        """The vertices after the move from ``key`` to region t: each answer of the facts
        seen there that K does not know."""
        g = self.graph
        return self.outcomes(key, t * g.nq + g.step[key[0] % g.nq][t],
                             self.atoms.seen[t] & ~key[1])

    def leaps(self, key: Key) -> list[tuple[int, list[int], int]]:
        """(cost, path, atoms newly seen) for each product state nearest to ``key`` where the
        robot learns something or the task is done, by a shortest path through passages K
        opens and states where neither happens (``path``: its states after key's; ``outcomes``
        gives the vertices at its end). Between two such events K does not change, so a
        strategy may as well go by a shortest path to the next one: the game over leaps has
        the single-step game's values, and K grows at every leap that does not end the play
        (docs/design.md, "Search engine"). Where more than ``LEAP_STATES`` states lie between
        key and its events (a large map mostly known), single moves instead, each a leap of
        one step that may learn nothing: the game is exact with either at any vertex."""
        s0, known, opened = key
        g, seen, nq = self.graph, self.atoms.seen, self.graph.nq
        out, step, accepting = g.out, g.step, g.accepting
        dist, parent, heap, leaps, settled = {s0: 0}, {}, [(0, s0)], [], 0
        while heap:
            d, s = heapq.heappop(heap)
            if d > dist[s]:
                continue
            x, q = divmod(s, nq)
            if s != s0 and (seen[x] & ~known or q in accepting):
                path = [s]
                while parent[path[-1]] != s0:
                    path.append(parent[path[-1]])
                path.reverse()
                leaps.append((d, path, seen[x] & ~known))
                continue
            settled += 1
            if settled > LEAP_STATES:
                return self.moves(key)
            for t, w, gate in out[x]:
                if gate and not opened & gate:
                    continue
                u, du = t * nq + step[q][t], d + w
                if du < dist.get(u, du + 1):
                    dist[u], parent[u] = du, s
                    heapq.heappush(heap, (du, u))
        return leaps

    def moves(self, key: Key) -> list[tuple[int, list[int], int]]:
        """Each move from ``key`` as a leap of one step (cost, path, atoms newly seen), over
        the passages that exist under K."""
        s, known, opened = key
        g, seen = self.graph, self.atoms.seen
        q = s % g.nq
        return [(w, [t * g.nq + g.step[q][t]], seen[t] & ~known)
                for t, w, gate in g.out[s // g.nq] if not gate or opened & gate]

    def outcomes(self, key: Key, end: int, new: int) -> list[Key]:
        """The vertices at product state ``end`` after a leap from ``key`` that sees ``new``."""
        return self.atoms.outcomes(new, key[1], key[2], end)

    def key_of(self, v) -> Key:
        """The key of a vertex (region name, stage, Knowledge)."""
        x, q, k = v
        return (self.world.region_index[x] * self.graph.nq + q, *self.atoms.masks(k))


def build(world: World, dfa: TaskAutomaton, backend: str = "cudd",
          max_memory: Optional[int] = None) -> Arena:
    """The arena of a world and its task; ``backend`` and ``max_memory`` for W's BDDs, which
    only worlds with successor patterns that may bind need."""
    atoms, graph, dist = _distances(world, dfa)
    binding = binds(world, dfa, dist)
    region = (WinningRegion(world, dfa, atoms.knowledge, backend, max_memory)
              if binding and not atoms.monotone else None)
    best = BestResponse(graph, atoms, dist, world.where_possible, binding, region)
    rule = (Explore(graph.out, atoms.seen, graph.step, graph.accepting)
            if world.where_possible and reversible(world, dfa) else None)
    return Arena(world, atoms, graph, dist, best, rule)


def binding(world: World, dfa: TaskAutomaton) -> bool:
    """Whether the winning-move restriction may bind (``bounds.binds``), without the rest of
    the arena."""
    return binds(world, dfa, _distances(world, dfa)[2])


def _distances(world: World, dfa: TaskAutomaton) -> tuple[Atoms, Product, Distances]:
    atoms = Atoms(world)
    graph = Product(world, dfa, atoms)
    return atoms, graph, Distances(graph, atoms.all)

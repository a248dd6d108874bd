"""Fixed-world distances per knowledge, and the bounds on the regret-to-go they give.

Door worlds only (``docs/design.md``, "Search engine"). Knowledge is two bitmasks over the doors,
``known`` and ``opened`` (a subset of ``known``); a product state ``s = x * |Q| + q`` pairs a region
with a task stage. For each knowledge, backward Dijkstras over the product give

- ``optimistic(closed)``: distance to acceptance in T_opt(K), where every door K does not know
  is open (it depends only on the doors known closed);
- ``pessimistic(opened)``: distance over the edges that exist in every completion of K (plain
  edges and doors known open); finite exactly on the winning region (monotone winning);
- ``best(closed)``: B(K), the best response in hindsight, = opt_W(T_opt(K)) by Fact 3: the
  optimistic distance from the start when the winning-move restriction cannot bind (checked once
  for the world), else a cooperative search in T_opt(K) through winning moves.

With them, for a vertex v = (x, q, K) of the regret game, d_opt - B(K) <= V(v) <= d_pess - B(K).
"""

from __future__ import annotations

import heapq
from functools import lru_cache

from ..automaton import TaskAutomaton
from ..model import World

INF = float("inf")


class Distances:
    def __init__(self, world: World, dfa: TaskAutomaton):
        self.world, self.dfa = world, dfa
        self.nq = nq = dfa.num_states
        names = world.region_names
        self.x0 = world.region_index[world.start]
        self.q0 = dfa.step(dfa.initial, world.labels(world.start))
        self.accepting = frozenset(dfa.accepting)
        self.step = [[dfa.step(q, world.labels(x)) for x in names] for q in range(nq)]
        self.seen = [sum(1 << f for f in world.revealed_at[x]) for x in names]
        door = world.fact_index
        # out[x]: (target, cost, door bit or -1), the first edge to each target (as ``play``)
        self.out: list[list[tuple[int, int, int]]] = []
        for x in names:
            first: dict[int, tuple[int, int, int]] = {}
            for e in world.out_edges[x]:
                t = world.region_index[e.target]
                first.setdefault(t, (t, e.cost, -1 if e.door is None else door[e.door]))
            self.out.append(list(first.values()))
        # back[s]: (predecessor product state, cost, door bit) over non-accepting predecessors
        self.back: list[list[tuple[int, int, int]]] = [[] for _ in range(len(names) * nq)]
        for x, edges in enumerate(self.out):
            for q in range(nq):
                if q in self.accepting:
                    continue
                for t, w, d in edges:
                    self.back[t * nq + self.step[q][t]].append((x * nq + q, w, d))
        self.dijkstras = 0
        self.optimistic = lru_cache(maxsize=None)(self._optimistic)
        self.pessimistic = lru_cache(maxsize=None)(self._pessimistic)
        self.best = lru_cache(maxsize=None)(self._best)
        plain = self.pessimistic(0)[0]
        self.binding = any(d < INF and plain[s] == INF
                           for s, d in enumerate(self.optimistic(0)[0]))

    @property
    def start(self) -> int:
        return self.x0 * self.nq + self.q0

    def _optimistic(self, closed: int):
        return self._backward(lambda d: d < 0 or not (closed >> d) & 1)

    def _pessimistic(self, opened: int):
        return self._backward(lambda d: d < 0 or (opened >> d) & 1)

    def _backward(self, usable):
        """(distance to acceptance, next region on a shortest path) per product state."""
        self.dijkstras += 1
        n = len(self.back)
        dist, nxt = [INF] * n, [-1] * n
        heap = []
        for s in range(n):
            if s % self.nq in self.accepting:
                dist[s] = 0
                heap.append((0, s))
        heapq.heapify(heap)
        done = [False] * n
        while heap:
            d, s = heapq.heappop(heap)
            if done[s]:
                continue
            done[s] = True
            for p, w, door in self.back[s]:
                if d + w < dist[p] and usable(door):
                    dist[p], nxt[p] = d + w, s // self.nq
                    heapq.heappush(heap, (d + w, p))
        return dist, nxt

    def _best(self, closed: int) -> float:
        """B(K) for every K whose doors known closed are ``closed`` (Fact 3)."""
        if not self.binding:
            return self.optimistic(closed)[0][self.start]
        return self._cooperative(closed)

    def _cooperative(self, closed: int) -> float:
        """The cheapest play in T_opt(K) from the start that only takes winning moves: a move
        wins iff the target's sure-edge distance is finite when every newly seen door is
        closed (the environment's worst answer)."""
        nq, seen = self.nq, self.seen
        known0 = seen[self.x0]
        if self.pessimistic(known0 & ~closed)[0][self.start] == INF:
            return INF
        heap = [(0, self.start, known0)]
        settled = set()
        while heap:
            d, s, known = heapq.heappop(heap)
            if (s, known) in settled:
                continue
            settled.add((s, known))
            x, q = divmod(s, nq)
            if q in self.accepting:
                return d
            opened = known & ~closed
            sure = self.pessimistic(opened)[0]
            for t, w, door in self.out[x]:
                if door >= 0 and not (opened >> door) & 1:
                    continue
                u = t * nq + self.step[q][t]
                if sure[u] < INF:
                    heapq.heappush(heap, (d + w, u, known | seen[t]))
        return INF

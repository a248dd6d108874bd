"""Fixed-world distances per knowledge, and the bounds on the regret-to-go they give.

Door worlds only (``docs/design.md``, "Search engine"). Knowledge is two bitmasks over the doors,
``known`` and ``opened`` (a subset of ``known``); a product state ``s = x * |Q| + q`` pairs a region
with a task stage. Every distance is one to acceptance over the plain edges and a set of usable
doors, memoised per such set (whole product graph at once when small, else an A* per state):

- ``optimistic(closed, s)``: in T_opt(K), where every door K does not know is open (it depends
  only on the doors known closed);
- ``pessimistic(opened, s)``: over the edges that exist in every completion of K (plain edges
  and doors known open); finite exactly on the winning region (monotone winning); ``plan``
  gives its next region;
- ``best(closed)``: B(K), the best response in hindsight, = opt_W(T_opt(K)) by Fact 3: the
  optimistic distance from the start when the winning-move restriction cannot bind (checked once
  for the world), else a cooperative search in T_opt(K) through winning moves.

With them, for a vertex v = (x, q, K) of the regret game, d_opt - B(K) <= V(v) <= d_pess - B(K).
"""

from __future__ import annotations

import heapq
from array import array
from functools import lru_cache

from ..automaton import TaskAutomaton
from ..model import World

INF = float("inf")
WHOLE_GRAPH = 1024
"""Product graphs up to this many states get every state's distance per usable-door set at
once, by inserting doors into a known set; larger ones an A* per queried state. Measured side by
side (CPU s, search engine, exact): 6x6 city with 22 doors 0.17 against 0.56 by A*, 8x8 with 49
28.5 both, corridor rooms 16/24 6.7 against 4.5; a 32x32 city (3072 states) by A* 0.05 s."""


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
        self.searches = 0
        self.best = lru_cache(maxsize=None)(self._best)
        self.all_doors = (1 << len(world.facts)) - 1
        self.targets = [s for s in range(len(self.back)) if s % nq in self.accepting]
        self.door_back: list[list[tuple[int, int, int]]] = [[] for _ in world.facts]
        for s, preds in enumerate(self.back):
            for p, w, d in preds:
                if d >= 0:
                    self.door_back[d].append((s, p, w))
        self._graphs: dict[int, object] = {}   # usable doors -> distances (rows, or A*'s memo)
        far = sum(w for edges in self.out for _, w, _ in edges) * nq + 1
        self.far = far if far < 2**31 else None  # no distance reaches it: a row's INF
        everything, _ = self._backward(self.all_doors)    # A*'s heuristic
        plain, _ = self._backward(0)
        self.heuristic, self.plain = everything, plain
        self.binding = any(d < INF and plain[s] == INF for s, d in enumerate(everything))

    @property
    def start(self) -> int:
        return self.x0 * self.nq + self.q0

    def optimistic(self, closed: int, s: int) -> float:
        """d_opt(K) at s, for the K whose doors known closed are ``closed``."""
        return self._at(self.all_doors & ~closed, s)[0]

    def pessimistic(self, opened: int, s: int) -> float:
        """d_pess(K) at s, for the K whose doors known open are ``opened``."""
        return self._at(opened, s)[0]

    def plan(self, opened: int, s: int) -> int:
        """The next region of the sure-edge plan at s (-1: none)."""
        return self._at(opened, s)[1]

    def path_doors(self, usable: int, s: int) -> int:
        """The doors on the shortest path from s over the doors ``usable``."""
        doors, nq = 0, self.nq
        while s % nq not in self.accepting:
            t = self._at(usable, s)[1]
            if t < 0:
                break
            x, q = divmod(s, nq)
            door = next(door for u, _, door in self.out[x] if u == t)
            if door >= 0:
                doors |= 1 << door
            s = t * nq + self.step[q][t]
        return doors

    def _at(self, usable: int, s: int) -> tuple[float, int]:
        """(distance to acceptance, next region) at s over the plain edges and the doors in
        ``usable``: small product graphs get every state at once, large ones an A* per state."""
        entry = self._graphs.get(usable)
        if len(self.back) <= WHOLE_GRAPH:
            if entry is None:
                entry = self._whole(usable)
            d = entry[0][s]
            return INF if d == self.far else d, entry[1][s]
        if entry is None:
            entry = self._graphs[usable] = {}
        return self._astar(entry, s, usable)

    def _whole(self, usable: int) -> tuple[list, list]:
        """Every state's distance with the doors ``usable``: from the nearest mask already
        known that has a subset of them (dropping lowest doors first), by inserting the missing
        doors one at a time (distances only fall: a Dijkstra from the improved states)."""
        chain = [usable]
        while chain[-1] and chain[-1] not in self._graphs:
            chain.append(chain[-1] & (chain[-1] - 1))
        if chain[-1] not in self._graphs:
            self._graphs[0] = self._rows(*self._backward(0))
        dist, nxt = self._graphs[chain.pop()]
        nq, back = self.nq, self.back
        while chain:
            mask = chain.pop()
            door = (mask & -mask).bit_length() - 1
            heap = [(dist[s] + w, p, s) for s, p, w in self.door_back[door]
                    if dist[s] + w < dist[p]]
            if heap:                        # else the door shortens nothing: share the lists
                dist, nxt = dist[:], nxt[:]
                for d, p, s in heap:
                    if d < dist[p]:
                        dist[p], nxt[p] = d, s // nq
                heap = [(d, p) for d, p, _ in heap]
                heapq.heapify(heap)
            while heap:
                d, u = heapq.heappop(heap)
                if d > dist[u]:
                    continue
                for p, w, gate in back[u]:
                    if d + w < dist[p] and (gate < 0 or (mask >> gate) & 1):
                        dist[p], nxt[p] = d + w, u // nq
                        heapq.heappush(heap, (d + w, p))
            self.searches += 1
            self._graphs[mask] = (dist, nxt)
        return dist, nxt

    def _rows(self, dist: list, nxt: list):
        """A distance row and a next-region row as machine integers where every distance fits
        (the rows per usable-door set are most of the search's memory: half of it so)."""
        if self.far is None:
            return dist, nxt
        return (array("i", [self.far if d == INF else d for d in dist]),
                array("h" if len(self.out) < 2**15 else "i", nxt))

    def _astar(self, memo: dict, s: int, usable: int) -> tuple[float, int]:
        """A* from s to acceptance with the every-door-open distance as its (consistent)
        heuristic; every state on the path found is memoised with its distance and next
        region, and a state already memoised ends the search there."""
        if s in memo:
            return memo[s]
        h, nq = self.heuristic, self.nq
        if h[s] == INF:
            memo[s] = (INF, -1)
            return memo[s]
        self.searches += 1
        g, parent = {s: 0}, {}
        heap = [(h[s], 0, s, False)]
        while heap:
            _, d, u, exact = heapq.heappop(heap)
            if exact or u % nq in self.accepting:       # the first to pop is optimal
                path = [u]
                while path[-1] != s:
                    path.append(parent[path[-1]])
                total = d + (memo[u][0] if exact else 0)
                if not exact:
                    memo[u] = (0, -1)
                for a, b in zip(path[1:], path):
                    memo[a] = (total - g[a], b // nq)
                return memo[s]
            if d > g[u]:
                continue
            if u in memo:
                if memo[u][0] < INF:
                    heapq.heappush(heap, (d + memo[u][0], d, u, True))
                continue
            x, q = divmod(u, nq)
            for t, w, door in self.out[x]:
                if door >= 0 and not (usable >> door) & 1:
                    continue
                v, e = t * nq + self.step[q][t], d + w
                if e < g.get(v, INF) and h[v] < INF:
                    g[v], parent[v] = e, u
                    heapq.heappush(heap, (e + h[v], e, v, False))
        memo[s] = (INF, -1)
        return memo[s]

    def _backward(self, usable: int) -> tuple[list, list]:
        """(distance to acceptance, next region on a shortest path) for every product state,
        over the plain edges and the doors in ``usable``."""
        n, nq = len(self.back), self.nq
        dist, nxt = [INF] * n, [-1] * n
        heap = [(0, s) for s in self.targets]
        for s in self.targets:
            dist[s] = 0
        done = [False] * n
        while heap:
            d, s = heapq.heappop(heap)
            if done[s]:
                continue
            done[s] = True
            for p, w, door in self.back[s]:
                if d + w < dist[p] and (door < 0 or (usable >> door) & 1):
                    dist[p], nxt[p] = d + w, s // nq
                    heapq.heappush(heap, (d + w, p))
        return dist, nxt

    def _best(self, closed: int) -> float:
        """B(K) for every K whose doors known closed are ``closed`` (Fact 3)."""
        if not self.binding:
            return self.optimistic(closed, self.start)
        return self._cooperative(closed)

    def _cooperative(self, closed: int) -> float:
        """The cheapest play in T_opt(K) from the start that only takes winning moves: a move
        wins iff the target's sure-edge distance is finite when every newly seen door is
        closed (the environment's worst answer). Only the doors seen open matter (for moves
        and for winning), so they are the state's knowledge; an A* with d_opt(K), the same
        play without the restriction, as its consistent heuristic."""
        nq, seen = self.nq, self.seen
        opened0 = seen[self.x0] & ~closed
        if self.pessimistic(opened0, self.start) == INF:
            return INF
        heap = [(self.optimistic(closed, self.start), 0, self.start, opened0)]
        settled = set()
        while heap:
            _, d, s, opened = heapq.heappop(heap)
            if (s, opened) in settled:
                continue
            settled.add((s, opened))
            x, q = divmod(s, nq)
            if q in self.accepting:
                return d
            for t, w, door in self.out[x]:
                if door >= 0 and not (opened >> door) & 1:
                    continue
                u = t * nq + self.step[q][t]
                if self.plain[u] < INF or self.pessimistic(opened, u) < INF:
                    heapq.heappush(heap, (d + w + self.optimistic(closed, u), d + w, u,
                                          opened | (seen[t] & ~closed)))
        return INF

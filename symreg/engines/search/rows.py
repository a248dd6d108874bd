"""Fixed-world distances to acceptance over the passages whose gate meets a set of usable atoms.

Every bound of the search is such a distance (``docs/design.md``, "Search engine"), asked for
many knowledges that differ in a few atoms, so they are memoised per usable-atom set: as rows of
every state at once, each built from the nearest memoised subset by inserting the missing atoms
(an inserted passage only lowers distances), or, for d_pess on large graphs, as an A* per
queried state.

- ``optimistic(closed, s)``: d_opt(K), over every passage some completion of K has (for doors,
  T_opt(K), where every door K does not know is open); it depends only on the atoms known false;
- ``pessimistic(opened, s)``: d_pess(K), over the passages every completion of K has;
  ``plan`` gives the sure-edge plan's next region.
"""

from __future__ import annotations

import heapq
from array import array
from collections import deque
from functools import lru_cache

from symreg.engines.search.product import Product

INF = float("inf")
WHOLE_GRAPH = 1024
"""Product graphs up to this many states get d_pess too as rows (every state at once, by
inserting atoms into a known set), larger ones an A* per queried state: an atom inserted into a
set of few atoms shortens paths from far around (docs/bench/decisions.md, "d_opt as distance
rows on every graph"). d_opt is rows on every graph (``Distances.optimistic``)."""

ROWS = 1 << 20
"""Rows kept at most, the oldest dropped first: they are most of the search's memory
(docs/bench/decisions.md, "At most 2^20 distance rows")."""

ROW_ENTRIES = 1 << 29
"""And at most this many states in all the rows kept (6 bytes each): the bound for large
product graphs."""


class Distances:
    def __init__(self, graph: Product, atoms: int):
        """``atoms``: the mask of every atom (d_opt with nothing known false)."""
        self.graph, self.all_atoms = graph, atoms
        self.searches = 0
        self._rows: dict[int, tuple] = {}      # usable atoms -> (distance row, next-region row)
        self._kept: deque[int] = deque()        # the rows' masks, oldest first
        self._most = max(1, min(ROWS, ROW_ENTRIES // graph.states))
        self._memos: dict[int, dict] = {}      # usable atoms -> A*'s memo (large graphs, d_pess)
        far = sum(w for edges in graph.out for _, w, _ in edges) * graph.nq + 1
        self.far = far if far < 2**31 else None  # no distance reaches it: a row's INF
        self.unreached = self.far or INF
        self.heuristic, _ = self._backward(atoms)    # A*'s heuristic
        self.plain, _ = self._backward(0)
        self.critical = lru_cache(maxsize=1 << 18)(self._critical)
        self.reach = lru_cache(maxsize=1 << 16)(self._reach)

    def _critical(self, opened: int, atom: int) -> bool:
        """Whether opening the door of ``atom`` alone (with the doors of ``opened``, every
        other door closed) allows the task, in a door world (``critical``, memoised)."""
        return self.pessimistic(opened | atom, self.graph.start) < INF

    def _reach(self, x: int, opened: int) -> list[tuple[int, int]]:
        """(region, distance) for every region reachable from x through the passages that
        exist under ``opened`` alone, nearest first (``reach``, memoised)."""
        dist, heap, order = {x: 0}, [(0, x)], []
        while heap:
            dx, u = heapq.heappop(heap)
            if dx > dist[u]:
                continue
            order.append((u, dx))
            for t, w, gate in self.graph.out[u]:
                if (not gate or opened & gate) and dx + w < dist.get(t, INF):
                    dist[t] = dx + w
                    heapq.heappush(heap, (dx + w, t))
        return order

    def optimistic(self, closed: int, s: int) -> float:
        """d_opt(K) at s, for the K whose atoms known false are ``closed``: from rows in every
        graph. Its masks miss few atoms, and inserting one atom into a near-full set mostly
        shortens nothing, so most rows share their lists."""
        d = self.table(self.all_atoms & ~closed)[0][s]
        return INF if d == self.far else d

    def pessimistic(self, opened: int, s: int) -> float:
        """d_pess(K) at s, for the K whose atoms known true are ``opened`` (a pattern K does
        not know allows only the passages all its values have: plain ones)."""
        return self._at(opened, s)[0]

    def plan(self, opened: int, s: int) -> int:
        """The next region of the sure-edge plan at s (-1: none): the lowest-numbered one over
        a passage of positive cost on a shortest sure path, so that the move follows from the
        distances alone (``bounded.py`` relies on it); on a zero-cost plateau, the next region
        of the shortest-path tree."""
        d, t = self._at(opened, s)
        lowest = self.lowest(opened, s, d)
        return t if lowest is None else lowest

    def lowest(self, opened: int, s: int, d: float):
        """The lowest-numbered region over a passage of positive cost that starts a sure path
        of length d from s (None: there is none, or d is infinite: no sure path at all)."""
        if d == INF:
            return None
        g = self.graph
        x, q = divmod(s, g.nq)
        h, nq, step = self.heuristic, g.nq, g.step[q]
        return min((t for t, w, gate in g.out[x] if w and (not gate or opened & gate)
                    and w + h[t * nq + step[t]] <= d    # (no distance asked where it cannot)
                    and w + self._at(opened, t * nq + step[t])[0] == d), default=None)

    def sure_next(self, opened: int):
        """The sure-edge plan's next region at every state, indexable by state: one row where
        the graph is small, else the A* per state."""
        if self.graph.states <= WHOLE_GRAPH:
            return self.table(opened)[1]
        return _Next(self, opened)

    def table(self, usable: int) -> tuple:
        """(distance, next region) rows over the passages whose gate meets ``usable``; a
        distance below ``self.unreached`` is finite. Callers that follow a path fetch its row
        once rather than per state (docs/bench/decisions.md, "Each optimistic path's row
        fetched once")."""
        return self._rows.get(usable) or self._whole(usable)

    def memoised(self, closed: int, s: int) -> float | None:
        """d_opt(K) at s where its row is memoised, else None (nothing is computed)."""
        row = self._rows.get(self.all_atoms & ~closed)
        if row is None:
            return None
        d = row[0][s]
        return INF if d == self.far else d

    def way(self, closed: int) -> tuple[float, int]:
        """d_opt(K) at the start and the gates of a shortest path there (0 where there is
        none): from rows where the search made one or the graph is large, else by an A* that
        keeps nothing. B(K) is asked at every end of a strategy's plays, mostly for knowledges
        whose rows nothing else needs (docs/bench/decisions.md, "B(K) at the ends of plays
        without new rows")."""
        g, usable = self.graph, self.all_atoms & ~closed
        nq, s = g.nq, g.start
        if g.states > WHOLE_GRAPH or usable in self._rows:
            d, following = self.optimistic(closed, s), self.table(usable)[1]
        else:
            memo: dict[int, tuple] = {}
            d = self._astar(memo, s, usable)[0]
            following = {u: t for u, (_, t) in memo.items()}
        gates = 0
        if d < INF:
            while s % nq not in g.accepting:
                t = following[s]
                gates |= g.gate(s, t)
                s = t * nq + g.step[s % nq][t]
        return d, gates

    def _at(self, opened: int, s: int) -> tuple[float, int]:
        """(d_pess, the plan's next region) at s for the atoms known true ``opened``: small
        product graphs get every state at once, large ones an A* per state (there its masks
        have few atoms, and an atom inserted into them shortens paths from far around)."""
        if self.graph.states <= WHOLE_GRAPH:
            dist, nxt = self.table(opened)
            d = dist[s]
            return INF if d == self.far else d, nxt[s]
        memo = self._memos.get(opened)
        if memo is None:
            memo = self._memos[opened] = {}
        return self._astar(memo, s, opened)

    def _whole(self, usable: int) -> tuple[list, list]:
        """Every state's distance with the atoms ``usable``: from the nearest mask already
        known that has a subset of them (dropping lowest atoms first), by inserting the missing
        atoms one at a time (distances only fall: a Dijkstra from the improved states)."""
        chain = [usable]
        while chain[-1] and chain[-1] not in self._rows:
            chain.append(chain[-1] & (chain[-1] - 1))
        if chain[-1] not in self._rows:
            self._keep(0, self._compact(*self._backward(0)))
        dist, nxt = self._rows[chain.pop()]
        g = self.graph
        nq, back, atom_back, pop, push = g.nq, g.back, g.atom_back, heapq.heappop, heapq.heappush
        while chain:
            mask = chain.pop()
            atom = (mask & -mask).bit_length() - 1
            heap = [(dist[s] + w, p, s) for s, p, w in atom_back[atom]
                    if dist[s] + w < dist[p]]
            if heap:                        # else the atom shortens nothing: share the lists
                dist, nxt = dist[:], nxt[:]
                for d, p, s in heap:
                    if d < dist[p]:
                        dist[p], nxt[p] = d, s // nq
                heap = [(d, p) for d, p, _ in heap]
                heapq.heapify(heap)
            while heap:
                d, u = pop(heap)
                if d > dist[u]:
                    continue
                region = u // nq
                for p, w, gate in back[u]:
                    if d + w < dist[p] and (not gate or mask & gate):
                        dist[p], nxt[p] = d + w, region
                        push(heap, (d + w, p))
            self.searches += 1
            self._keep(mask, (dist, nxt))
        return dist, nxt

    def _keep(self, mask: int, rows: tuple) -> None:
        self._rows[mask] = rows
        self._kept.append(mask)
        if len(self._kept) > self._most:
            self._rows.pop(self._kept.popleft(), None)

    def _compact(self, dist: list, nxt: list):
        """A distance row and a next-region row as machine integers where every distance fits
        (the rows per usable-atom set are most of the search's memory: half of it so)."""
        if self.far is None:
            return dist, nxt
        return (array("i", [self.far if d == INF else d for d in dist]),
                array("h" if len(self.graph.out) < 2**15 else "i", nxt))

    def _astar(self, memo: dict, s: int, usable: int) -> tuple[float, int]:
        """A* from s to acceptance with the every-atom distance as its (consistent)
        heuristic; every state on the path found is memoised with its distance and next
        region, and a state already memoised ends the search there."""
        if s in memo:
            return memo[s]
        g = self.graph
        h, nq, out, step, accepting = self.heuristic, g.nq, g.out, g.step, g.accepting
        if h[s] == INF:
            memo[s] = (INF, -1)
            return memo[s]
        self.searches += 1
        cost, parent = {s: 0}, {}
        heap = [(h[s], 0, s, False)]
        while heap:
            _, d, u, exact = heapq.heappop(heap)
            if exact or u % nq in accepting:       # the first to pop is optimal
                path = [u]
                while path[-1] != s:
                    path.append(parent[path[-1]])
                total = d + (memo[u][0] if exact else 0)
                if not exact:
                    memo[u] = (0, -1)
                for a, b in zip(path[1:], path):
                    memo[a] = (total - cost[a], b // nq)
                return memo[s]
            if d > cost[u]:
                continue
            if u in memo:
                if memo[u][0] < INF:
                    heapq.heappush(heap, (d + memo[u][0], d, u, True))
                continue
            x, q = divmod(u, nq)
            for t, w, gate in out[x]:
                if gate and not usable & gate:
                    continue
                v, e = t * nq + step[q][t], d + w
                if e < cost.get(v, INF) and h[v] < INF:
                    cost[v], parent[v] = e, u
                    heapq.heappush(heap, (e + h[v], e, v, False))
        memo[s] = (INF, -1)
        return memo[s]

    def _backward(self, usable: int) -> tuple[list, list]:
        """(distance to acceptance, next region on a shortest path) for every product state,
        over the passages whose gate meets ``usable``."""
        g = self.graph
        n, nq, back = g.states, g.nq, g.back
        dist, nxt = [INF] * n, [-1] * n
        heap = [(0, s) for s in g.targets]
        for s in g.targets:
            dist[s] = 0
        done = [False] * n
        while heap:
            d, s = heapq.heappop(heap)
            if done[s]:
                continue
            done[s] = True
            for p, w, gate in back[s]:
                if d + w < dist[p] and (not gate or usable & gate):
                    dist[p], nxt[p] = d + w, s // nq
                    heapq.heappush(heap, (d + w, p))
        return dist, nxt


class _Next:
    """The sure-edge plan's next region per state by the A*, on a large graph."""

    def __init__(self, dist: Distances, opened: int):
        self.dist, self.opened = dist, opened

    def __getitem__(self, s: int):
        return self.dist._at(self.opened, s)[1]

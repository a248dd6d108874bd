"""The exploration rule: a strategy no table holds, computed online, with a proven bound.

Where a task is owed only where possible in a reversible door world (every move can be undone
and every door is seen from the passages it gates), a robot can always go on by this rule:

- the task done: stop;
- a sure path to the task's end (passages known open): its next step, the lowest-numbered
  region over the cheapest such path;
- else, where K is not hopeless, the next step towards the nearest region that sees a door
  not yet known (through passages known open);
- else stop: K is hopeless (no completion of K allows the task), or, the same thing with every
  door seen from the passages it gates, no region is left to look from.

It is positional (a function of x, q and K), so a strategy file names it and a controller runs
it. Its cost from any vertex is at most ``bound`` (docs/design.md, "The exploration rule"), a
bound inductive along its plays: the search may take it as the upper bound of a vertex with no
sure path, and a table of proven moves near the start may leave the rest to the rule. The rule
played from the start to the end has the tighter ``bound_alone``.
Knowledge is the search's two bitmasks: bit i for door i (``known``, ``opened``).
"""

from __future__ import annotations

import heapq

INF = float("inf")
NAME = "explore"


class Explore:
    def __init__(self, out: list[list[tuple[int, int, int]]], seen: list[int],
                 step: list[list[int]], accepting: frozenset[int]):
        """``out[x]``: (target, cost, gate) per passage, gate the door's bit (0: plain);
        ``seen[x]``: the doors seen at x; ``step[q][x]``: the task stage after entering x."""
        self.out, self.seen, self.step, self.accepting = out, seen, step, accepting

    def to_json(self) -> dict:
        return {"name": NAME, "out": [[list(p) for p in ps] for ps in self.out]}

    @classmethod
    def from_json(cls, rule: dict, seen: list[int], step: list[list[int]],
                  accepting) -> "Explore":
        return cls([[tuple(p) for p in ps] for ps in rule["out"]], seen, step,
                   frozenset(accepting))

    # ----- the rule ------------------------------------------------------------------------
    def choose(self, x: int, q: int, known: int, opened: int) -> int:
        """The next region (-1: stop)."""
        if q in self.accepting:
            return -1
        goal, frontier = self._nearest(x, q, known, opened)
        if goal is None and (frontier is None or self._hopeless(x, q, known, opened)):
            return -1
        return (goal or frontier)[1]

    def _hopeless(self, x: int, q: int, known: int, opened: int) -> bool:
        """No completion of K allows the task: no accepting stage is reachable through the
        passages not known closed (from here, as from the start: every move can be undone)."""
        return not any(r in self.accepting for _, r in self._possible(x, q, known, opened)[0])

    def _nearest(self, x: int, q: int, known: int, opened: int):
        """(d, first region) of the nearest accepting stage and of the nearest region seeing
        a door K does not know, through passages known open (None where there is none); ties
        to the fewer steps, then the lowest-numbered first region."""
        heap = [(0, 0, -1, x, q)]
        done: set[tuple[int, int]] = set()
        frontier = None
        while heap:
            d, hops, first, y, r = heapq.heappop(heap)
            if (y, r) in done:
                continue
            done.add((y, r))
            if r in self.accepting:
                return (d, first), frontier
            if first >= 0 and frontier is None and self.seen[y] & ~known:
                frontier = (d, first)   # (the first popped: no state before it sees one)
            for t, w, gate in self.out[y]:
                if gate and not opened & gate:
                    continue
                u = self.step[r][t]
                if (t, u) not in done:
                    heapq.heappush(heap, (d + w, hops + 1, t if first < 0 else first, t, u))
        return None, frontier

    # ----- its bounds ----------------------------------------------------------------------
    def bound(self, x: int, q: int, known: int, opened: int) -> float:
        """An upper bound on what the rule costs from (x, q, K) in any completion of K,
        inductive along its plays (each step's cost plus the bound after it is at most this),
        so that a table of proven moves may hand over to the rule anywhere: the sure path's
        cost where there is one; else d_F + M * W, with d_F the way to the nearest region
        seeing an unknown door, M the regions seeing one among the states reachable through
        passages not known closed, and W the dearest spanning forest of those passages. A look
        leaves its region seeing no unknown door; each later way to a look, and the way to the
        end after the last one, is a shortest path through passages known open, so at most the
        path in a spanning tree of them."""
        return self._bound(x, q, known, opened, lambda looks: looks)

    def bound_alone(self, x: int, q: int, known: int, opened: int) -> float:
        """An upper bound on what the rule alone costs from (x, q, K), not inductive (so only
        for a strategy that is the rule from here on): d_F + (ceil(log2 M) + 2) * W. The looks
        are a nearest-neighbour walk (Rosenkrantz, Stearns and Lewis 1977): its ways between
        looks sum to at most (ceil(log2 M) + 1) / 2 times a tour of the looks, which is at most
        2 W; the way to the end is at most W (docs/design.md, "The exploration rule")."""
        return self._bound(x, q, known, opened, lambda looks: (looks - 1).bit_length() + 2)

    def _bound(self, x: int, q: int, known: int, opened: int, forests) -> float:
        """0 where the rule stops, the sure path's cost where there is one, else d_F plus
        ``forests(M)`` times W."""
        if q in self.accepting:
            return 0
        goal, frontier = self._nearest(x, q, known, opened)
        if goal is not None:
            return goal[0]
        states, costs = self._possible(x, q, known, opened)
        if frontier is None or not any(r in self.accepting for _, r in states):
            return 0            # the rule stops here
        looks = len({y for y, _ in states if self.seen[y] & ~known})
        return frontier[0] + forests(looks) * _dearest_forest(costs)

    def _possible(self, x: int, q: int, known: int, opened: int):
        """The states reachable through passages not known closed (accepting ones end a
        way), and each passage between two of them at its dearer direction."""
        closed = known & ~opened
        states, todo = {(x, q)}, [(x, q)]
        costs: dict[frozenset, int] = {}
        while todo:
            y, r = todo.pop()
            if r in self.accepting:
                continue
            for t, w, gate in self.out[y]:
                if gate & closed:
                    continue
                u = (t, self.step[r][t])
                pair = frozenset(((y, r), u))
                costs[pair] = max(costs.get(pair, 0), w)
                if u not in states:
                    states.add(u)
                    todo.append(u)
        return states, costs


def _dearest_forest(costs: dict[frozenset, int]) -> int:
    """The weight of a maximum spanning forest of the passages (Kruskal, dearest first): every
    simple path, and every spanning tree, among them weighs at most this. (scipy's
    ``minimum_spanning_tree`` on negated weights gives the same, measured at the root of
    ``generate delaunay`` graphs: 290 us against 37 us at 12 nodes, 470 against 453 at 100;
    building its matrix is most of it, and the search asks this at every vertex.)"""
    parent: dict = {}

    def root(a):
        while parent.get(a, a) != a:
            parent[a] = parent.get(parent[a], parent[a])
            a = parent[a]
        return a
    total = 0
    for pair, w in sorted(costs.items(), key=lambda item: -item[1]):
        a, b = (root(s) for s in pair)
        if a != b:
            parent[a] = b
            total += w
    return total

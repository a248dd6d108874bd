"""The proven interval lo <= V <= hi of each knowledge vertex of the regret (or cost) game:
first [d_opt - B, d_pess - B] (docs/design.md, "Search engine"), tightened where
possible by the proof a robot owes and by refinements that shut the gates of the optimistic
path. ``Game`` (``game.py``) narrows them by its tests; the tie-break reads them."""

from __future__ import annotations

from symreg.engines.search.arena import Arena, Key
from symreg.engines.search.rows import INF


class Interval:
    def __init__(self, arena: Arena, cost_game: bool):
        self.arena, self.dist, self.best = arena, arena.dist, arena.best
        self.cost_game = cost_game
        self.payoff = arena.best.cost
        self.lo: dict[Key, float] = {}
        self.hi: dict[Key, float] = {}
        self.probed: dict[Key, int] = {}   # the gates shut so far (-1: every one)
        self.probe = not cost_game and not arena.best.binding
        self.explore = None
        """The exploration rule whose bound a vertex with no sure path gets (an anytime search
        sets it: in an exact one the loose bound answers tests a proof would answer tighter,
        and the search makes more of them)."""

    def bounds(self, key: Key) -> tuple[float, float]:
        """The proven interval, first [L, U]."""
        return self.lower(key), self.upper(key)

    def lower(self, key: Key) -> float:
        """The proven lower bound, first L = d_opt - B(K): in a completion of K attaining B(K)
        (for doors T_opt(K)) no play costs less than d_opt, and it ends with B(K_end) = B(K).
        Refinements of K tighten it for the vertices a test expands (``_closing``); for every
        vertex ranked they cost more distances than they save (docs/bench/decisions.md, "A lazy
        closing refinement"). In the cost game of a door world L = U: the world that closes
        every unknown door costs d_pess; with patterns its L is d_opt."""
        lo = self.lo.get(key)
        if lo is None:
            s, known, opened = key
            closed = known & ~opened
            if self.best.where_possible:
                lo = self._lower_where_possible(key)
            elif self.cost_game and self.arena.atoms.monotone:
                lo = self.upper(key)
            elif self.cost_game:
                lo = self.dist.optimistic(closed, s)
            else:
                lo = self.dist.optimistic(closed, s) - self.payoff(closed)
            self.lo[key] = lo
        return lo

    def _lower_where_possible(self, key: Key) -> float:
        """L for a task where possible (docs/design.md, "Tasks where possible"): 0 at a
        hopeless vertex, which ends the play; elsewhere the environment may play T_opt(K),
        where the task must be done (d_opt - B, or d_opt in the cost game), or, where some
        completion of K is impossible, the one closing every unknown door, where the robot
        stops only after the proof of ``_proof``. In the cost game a finite d_pess is exact:
        the world closing every unknown door allows the task and costs that."""
        d, (s, known, opened) = self.dist, key
        closed = known & ~opened
        lo = d.optimistic(closed, s)    # (first: B then finds the row this makes)
        if self.best.hopeless(closed):
            return 0
        lo -= 0 if self.cost_game else self.payoff(closed)
        if d.pessimistic(opened, self.arena.graph.start) == INF:
            lo = max(lo, self._proof(s // self.arena.graph.nq, known, opened))
        elif self.cost_game:
            lo = self.upper(key)
        return lo

    def _proof(self, x: int, known: int, opened: int) -> float:
        """What a robot at region x pays, at least, to learn that the task is impossible in
        the completion of K that closes every door it does not know (there the task is
        impossible, and the robot stops only once K is hopeless): it must see every door
        whose opening alone would allow the task, from regions it reaches through open
        passages. The regions that alone see such a door must all be visited: a walk through
        them costs at least their spanning tree's (docs/design.md, "Tasks where possible")."""
        d, seen = self.dist, self.arena.atoms.seen
        if not self.arena.atoms.monotone:
            return 0
        seers: dict[int, list[int]] = {}        # a critical atom -> the regions that see it
        nearest = 0
        for t, dt in d.reach(x, opened):        # nearest first
            new = seen[t] & ~known
            while new:
                a = new & -new
                new ^= a
                if a in seers:
                    seers[a].append(t)
                elif d.critical(opened, a):
                    seers[a], nearest = [t], dt
        must = {ts[0] for ts in seers.values() if len(ts) == 1}
        return max(nearest, self._tree(x, must, opened))

    def _tree(self, x: int, regions: set[int], opened: int) -> float:
        """The weight of a minimum spanning tree of x and ``regions`` (Prim's), over the
        distances through the passages ``opened`` leaves."""
        todo, weight, u = set(regions) - {x}, 0, x
        best = {t: INF for t in todo}
        while todo:
            for t, dt in self.dist.reach(u, opened):
                if t in todo and dt < best[t]:
                    best[t] = dt
            u = min(todo, key=best.__getitem__)
            weight += best.pop(u)
            todo.discard(u)
        return weight

    def refined(self, closed: int, s: int) -> float:
        """The lower bound any refinement K' of K (its atoms known false ``closed``) gives at
        s: the environment may play a completion of K' attaining B(K'), or, where K' is
        hopeless, one in which the robot stops."""
        lo = self.dist.optimistic(closed, s)
        if self.best.hopeless(closed):
            return 0
        return lo - self.payoff(closed)

    def upper(self, key: Key) -> float:
        """The proven upper bound, first U = d_pess - B(K): the sure-edge plan costs d_pess,
        and B only grows along a play; with no sure path, where possible, what the exploration
        rule costs at most. Computed only for vertices a test reaches (most vertices are only
        ranked by L)."""
        hi = self.hi.get(key)
        if hi is None:
            s, known, opened = key
            sure, region = self.dist.pessimistic(opened, s), self.best.region
            won = sure < INF if region is None else key in region
            if self.best.where_possible:    # every vertex wins; a hopeless one ends the play
                won = True
                if self.best.hopeless(known & ~opened):
                    self.hi[key] = 0
                    return 0
            if not won:                 # outside W
                hi = self.lo[key] = INF
            elif sure == INF:           # W, where the robot must look first: the rule's bound
                rule = self.explore     # (the play may stop: B >= 0 is not subtracted)
                x, q = divmod(s, self.arena.graph.nq)
                hi = INF if rule is None else rule.bound(x, q, known, opened)
            else:
                hi = sure - (0 if self.cost_game else self.payoff(known & ~opened))
            self.hi[key] = hi
        return hi

    def _closing(self, key: Key, b: float) -> float:
        """L again, before a vertex is expanded, in refinements K' of K that shut the unknown
        gates of the optimistic path (``_blocking``), then those of the optimistic path of K',
        until it has none, and gives the best bound: any K' gives d_opt(K') - B(K'), as the
        environment may play a completion of K' attaining B(K'). Shutting until none is left
        keeps the refutations few where the regret is high, and lazily: it stops once the bound
        refutes ``b`` and goes on from the gates shut so far when a later test needs more. Not
        where B needs the winning-move restriction: there each B is a search of its own
        (docs/bench/decisions.md, "A lazy closing refinement")."""
        s, known, opened = key
        closed = known & ~opened
        best, shut = self.lo[key], self.probed.get(key, 0)
        while best <= b:
            more = self._blocking(known | shut, closed | shut, s)
            if not more:
                self.probed[key] = -1
                return best
            shut |= more
            best = max(best, self.refined(closed | shut, s))
        self.probed[key] = shut
        return best

    def _blocking(self, known: int, closed: int, s: int) -> int:
        """The atoms known false in a refinement of K that shuts each gated passage of the
        optimistic path from s whose fact K does not know: the door closed, the pattern at its
        lowest value without the passage."""
        g, owner = self.arena.graph, self.arena.atoms.owner
        extra, nq, gates, step, accepting = 0, g.nq, g.gates, g.step, g.accepting
        following = self.dist.table(self.arena.atoms.all & ~closed)[1]
        x, q = divmod(s, nq)
        while q not in accepting:
            t = following[x * nq + q]
            if t < 0:
                break
            gate = gates[x][t]
            if gate:
                atoms = owner[gate.bit_length() - 1]
                if not (known | extra) & atoms:
                    keep = atoms & ~gate
                    extra |= atoms & ~(keep & -keep)
            x, q = t, step[q][t]
        return extra

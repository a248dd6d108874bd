"""B(K), the best response in hindsight, for the knowledges the search meets.

With it and the distances of ``rows.py``, a vertex v = (x, q, K) of the regret game has
d_opt - B(K) <= V(v) <= d_pess - B(K) (``docs/design.md``, "Search engine"). B(K) is the least
distance from the start in a completion of K where the winning-move restriction cannot bind
(``binds``: checked once for the world; for doors this is T_opt(K), Fact 3), else a cooperative
search through winning moves (in door worlds in T_opt(K); with patterns W is asked of the
symbolic attractor, ``winning.py``). Where the task is owed only where possible, a knowledge no
completion of which allows the task is ``hopeless``: the play ends there with payoff 0.
"""

from __future__ import annotations

import heapq
import itertools
from collections import deque
from functools import lru_cache
from typing import Container, Optional

from symreg.automaton import TaskAutomaton
from symreg.model import World
from symreg.engines.search.atoms import Atoms
from symreg.engines.search.product import Product, reversible
from symreg.engines.search.rows import INF, Distances

WAYS = 16
"""Ways from the start kept to answer d_opt(K) there without a new distance (``_shortest``)."""


def binds(world: World, dfa: TaskAutomaton, dist: Distances) -> bool:
    """Whether the winning-move restriction may bind: some product state reaches acceptance
    over every passage some world has but not over plain passages. Not where a task owed only
    where possible meets a reversible door world: every vertex wins there (the robot can always
    go back and try the next way)."""
    if world.where_possible and reversible(world, dfa):
        return False
    return any(d < INF and dist.plain[s] == INF for s, d in enumerate(dist.heuristic))


class BestResponse:
    def __init__(self, graph: Product, atoms: Atoms, dist: Distances, where_possible: bool,
                 binding: bool, region: Optional[Container]):
        """``binding``: ``binds``; ``region``: W (``winning.py``) where patterns may bind, else
        None."""
        self.graph, self.atoms, self.dist = graph, atoms, dist
        self.where_possible, self.binding, self.region = where_possible, binding, region
        self.cost = lru_cache(maxsize=None)(self._cost)
        self._worlds: dict[int, int] = {}  # closed -> the atoms B's play left possible
        self._plays: dict[tuple[int, float], list] = {}  # (doors relied on, B) -> closed
        self._ways: deque[tuple] = deque(maxlen=WAYS)   # (gates, closed, d_opt), latest first

    def hopeless(self, closed: int) -> bool:
        """A task where possible, and no completion of the K whose atoms known false are
        ``closed`` allows it: in a door world, T_opt(K) has no path from the start. (The search
        solves such a task only in a reversible door world, where B(K) is that distance.)"""
        return self.where_possible and self.cost(closed) == INF

    def _shortest(self, closed: int) -> float:
        """d_opt(K) at the start. A way found for K serves every K' that refines K (known
        false ``closed`` and more) and closes none of its passages: d_opt only grows as K
        refines, and the way is still there. The last few ways found answer most of the
        questions at the ends of a strategy's plays without a new distance
        (docs/bench/decisions.md, "The ends of plays through ways found"). A memoised row
        answers first: the search has one for most of its knowledges."""
        d = self.dist.memoised(closed, self.graph.start)
        if d is not None:
            return d
        for gates, coarser, d in self._ways:
            if not closed & gates and not coarser & ~closed:
                return d
        d, gates = self.dist.way(closed)
        if d < INF:
            self._ways.appendleft((gates, closed, d))
        return d

    def completion(self, known: int, opened: int) -> tuple:
        """A world compatible with K whose best response is B(K): K's values, every door K
        does not know open (T_opt(K)), every pattern K does not know at the lowest value B's
        play leaves possible."""
        closed = known & ~opened
        self.cost(closed)
        possible = self._worlds.get(closed, self.atoms.all & ~closed)
        return tuple(self.atoms.value(f, opened if known & self.atoms.of_fact[f] else possible)
                     for f in range(len(self.atoms.world.facts)))

    def _cost(self, closed: int) -> float:
        """B(K) for every K whose atoms known false are ``closed``."""
        if self.binding:
            return self._cooperative(closed) if self.atoms.monotone else self._winning_play(closed)
        if self.atoms.monotone:
            return self._shortest(closed)           # T_opt(K), Fact 3
        return self._consistent(closed)

    def _consistent(self, closed: int) -> float:
        """The least distance from the start over the completions T of K, which is B(K) where
        winning cannot bind (every move into a state that reaches acceptance wins, so
        opt(T) = d_T). One A* over (state, atoms still possible): leaving a pattern's region
        keeps of its values those that have the passage, so the path is one in a single
        world; d_opt(K) is its consistent heuristic. The atoms left possible are remembered:
        their lowest value per fact is a world attaining B (``completion``). First the
        optimistic path itself: where it stays in one world (a grid's shortest path rarely
        leaves a region twice), it is B without the A* (docs/bench/decisions.md, "B first
        tries the optimistic path")."""
        g, owner = self.graph, self.atoms.owner
        nq, s = g.nq, g.start
        possible = usable = self.atoms.all & ~closed
        following = self.dist.table(usable)[1]
        while s % nq not in g.accepting:
            t = following[s]
            if t < 0:
                break                   # no path at all: the A* says so
            q, gate = s % nq, g.gate(s, t)
            if gate:
                possible &= ~(owner[gate.bit_length() - 1] & ~gate)
                if not possible & gate:
                    break               # a second value of one pattern: the A* decides
            s = t * nq + g.step[q][t]
        else:
            self._worlds[closed] = possible
            return self.dist.optimistic(closed, g.start)

        def narrow(possible: int, t: int, gate: int, u: int) -> tuple:
            if not gate:
                return possible,
            return (possible & ~(owner[gate.bit_length() - 1] & ~gate),) if possible & gate else ()

        d, play = self._cheapest_play(closed, [(g.start, usable)], narrow, True)
        self._worlds[closed] = play[-1][1] if play else 0
        return d

    def _cooperative(self, closed: int) -> float:
        """The cheapest play in T_opt(K) from the start that only takes winning moves: a move
        wins iff the target's sure-edge distance is finite when every newly seen door is
        closed (the environment's worst answer). Only the doors seen open matter (for moves
        and for winning), so they are the state's knowledge; an A* with d_opt(K), the same
        play without the restriction, as its consistent heuristic.

        A play found for K also answers every K' that closes more doors, none of them one the
        play relies on (passes, or needs for a sure path where it checks a move wins): it is a
        play in T_opt(K') too, and B(K') >= B(K) as K' refines K. So B(K') = B(K) without a
        search. The plays are kept per doors relied on: few routes serve many knowledges
        (docs/bench/decisions.md, "B through winning moves reuses plays")."""
        for (relied, b), coarser in self._plays.items():
            if not closed & relied and any(not c & ~closed for c in coarser):
                return b
        g, dist = self.graph, self.dist
        seen, plain = self.atoms.seen, dist.plain
        opened0 = seen[g.x0] & ~closed
        if dist.pessimistic(opened0, g.start) == INF:
            return INF

        def move(opened: int, t: int, gate: int, u: int) -> tuple:
            if gate and not opened & gate:
                return ()
            if plain[u] < INF or dist.pessimistic(opened, u) < INF:
                return opened | (seen[t] & ~closed),
            return ()

        b, play = self._cheapest_play(closed, [(g.start, opened0)], move, True)
        if play is not None:
            self._plays.setdefault((self._relied(play), b), []).append(closed)
        return b

    def _relied(self, play: list) -> int:
        """The doors a cooperative play passes, or needs on the sure path from a state where
        it checked the move into it wins (a state with a plain path needs none)."""
        g, doors = self.graph, 0
        nq = g.nq
        for (s, opened), (u, _) in zip(play, play[1:]):
            doors |= g.gate(s, u // nq)
            if self.dist.plain[u] == INF:   # the check knew what the robot knew before it
                following = self.dist.sure_next(opened)
                while u % nq not in g.accepting:
                    t = following[u]
                    doors |= g.gate(u, t)
                    u = t * nq + g.step[u % nq][t]
        return doors

    def _winning_play(self, closed: int) -> float:
        """B(K) where patterns may bind: the cheapest play from the start through winning moves
        (every answer at the target in W, asked of ``self.region``) to acceptance, the
        environment answering as a completion of K may (for doors, closed answers may stand
        for open ones: Fact 3's order). Over (state, (known, opened) of the play); the atoms
        the play leaves possible complete the witness."""
        g, atoms = self.graph, self.atoms
        region, allowed = self.region, atoms.all & ~closed

        def move(play: tuple, t: int, gate: int, u: int) -> list:
            known, opened = play
            if gate and not opened & gate:
                return []
            answers = atoms.outcomes(atoms.seen[t] & ~known, known, opened, u)
            if not all(v in region for v in answers):
                return []
            return [(k, o) for _, k, o in answers if not o & ~allowed]

        firsts = [(s, (k, o)) for s, k, o in atoms.outcomes(atoms.seen[g.x0], 0, 0, g.start)
                  if not o & ~allowed and (s, k, o) in region]
        d, play = self._cheapest_play(closed, firsts, move)
        if play is None:
            self._worlds[closed] = 0
        else:
            known, opened = play[-1][1]
            self._worlds[closed] = allowed & ~(known & ~opened)
        return d

    def _cheapest_play(self, closed: int, firsts: list, move,
                       monotone: bool = False) -> tuple[float, object]:
        """(cost, the play as (product state, state of the play) pairs, or None) of the
        cheapest play to acceptance from ``firsts``, an A* with d_opt(K) as its consistent
        heuristic, ties going deeper first; ``move(state, target region, gate, target u)``
        gives the states after a move (none where it may not be taken). ``monotone``: a play
        state that is a mask with more atoms allows every move a subset allows, so a state
        settled at s prunes every later one at s with a subset of its atoms (each later one
        costs at least as much: same heuristic)."""
        g = self.graph
        nq, out, step, accepting = g.nq, g.out, g.step, g.accepting
        h, far = self.dist.table(self.atoms.all & ~closed)[0], self.dist.unreached
        pushed = itertools.count()      # a parent is never compared
        heap = [(h[s], 0, s, first, next(pushed), None) for s, first in firsts if h[s] < far]
        heapq.heapify(heap)
        settled: dict[int, list] = {}
        parent: dict[tuple, object] = {}
        while heap:
            _, d, s, mask, _, before = heapq.heappop(heap)
            d, at = -d, settled.setdefault(s, [])
            if mask in at or monotone and any(m | mask == m for m in at):
                continue
            at.append(mask)
            parent[s, mask] = before
            x, q = divmod(s, nq)
            if q in accepting:
                play = [(s, mask)]
                while parent[play[-1]] is not None:
                    play.append(parent[play[-1]])
                return d, play[::-1]
            for t, w, gate in out[x]:
                u = t * nq + step[q][t]
                if h[u] < far:
                    for after in move(mask, t, gate, u):
                        heapq.heappush(heap, (d + w + h[u], -d - w, u, after, next(pushed),
                                              (s, mask)))
        return INF, None

"""The knowledge-based game arena (paper Def. 3), explicitly: the part reachable from the start.

An agent vertex is (x, q, K): region, task-automaton state, knowledge. A *move* is the agent's
choice of an existing passage out of x (the paper's environment vertex (x, q, K, x^)); its
*outcomes* are the agent vertices the environment may answer with: every way of revealing the
facts seen at x^ that K does not know yet. Accepting vertices are terminal: the robot stops at
the first one (docs/design.md, Fact 2).
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from functools import cached_property
from typing import Callable, Iterable, Optional

from symreg.automaton import TaskAutomaton
from symreg.model import Knowledge, World
from symreg.reason import hopeless

Vertex = tuple[str, int, Knowledge]
INF = float("inf")


@dataclass(frozen=True)
class Move:
    target: str
    cost: int
    outcomes: tuple[Vertex, ...]


class Arena:
    def __init__(self, world: World, automaton: TaskAutomaton):
        self.world, self.automaton = world, automaton
        self._hopeless: dict[Knowledge, bool] = {}
        q0 = automaton.step(automaton.initial, world.labels(world.start))
        self.initial: tuple[Vertex, ...] = tuple(
            (world.start, q0, k) for k in world.reveal(world.no_knowledge, world.start))
        self.moves: dict[Vertex, tuple[Move, ...]] = {}
        todo = list(self.initial)
        while todo:
            v = todo.pop()
            if v in self.moves:
                continue
            self.moves[v] = self._moves(v)
            todo.extend(u for m in self.moves[v] for u in m.outcomes if u not in self.moves)
        # deterministic order for tie-breaking: first discovery in a breadth-first sweep
        self.order: dict[Vertex, int] = {}
        frontier = list(self.initial)
        while frontier:
            nxt = []
            for v in frontier:
                if v not in self.order:
                    self.order[v] = len(self.order)
                    nxt.extend(u for m in self.moves[v] for u in m.outcomes)
            frontier = nxt

    def _moves(self, v: Vertex) -> tuple[Move, ...]:
        x, q, k = v
        if self.terminal(v):
            return ()
        moves = []
        for e in self.world.out_edges[x]:
            if self.world.exists(e, k):
                q2 = self.automaton.step(q, self.world.labels(e.target))
                outcomes = tuple((e.target, q2, k2) for k2 in self.world.reveal(k, e.target))
                moves.append(Move(e.target, e.cost, outcomes))
        return tuple(moves)

    def accepting(self, v: Vertex) -> bool:
        return v[1] in self.automaton.accepting

    def hopeless(self, v: Vertex) -> bool:
        """A task where possible, and no completion of v's knowledge allows it: the robot
        stops here, and the clairvoyant pays 0 in every world it may be in."""
        if not self.world.where_possible or self.accepting(v):
            return False
        k = v[2]
        if k not in self._hopeless:
            self._hopeless[k] = hopeless(self.world, self.automaton, k)
        return self._hopeless[k]

    def terminal(self, v: Vertex) -> bool:
        return self.accepting(v) or self.hopeless(v)

    @property
    def vertices(self) -> Iterable[Vertex]:
        return self.moves.keys()

    # ----- games ------------------------------------------------------------------------------
    def minmax(self, payoff: Callable[[Vertex], float], moves: Optional[dict] = None,
               reveal: str = "all") -> dict[Vertex, float]:
        """Min-max shortest paths to the accepting vertices, with ``payoff`` on arrival, over
        ``moves`` (default: the arena's); with ``reveal`` "some" the environment cooperates
        (min-min: a move is worth its cost plus its best outcome). A hopeless vertex ends
        the play with payoff 0.

        A Dijkstra on the AND-OR graph (costs are non-negative): a move is valued once all its
        outcomes are (one, cooperatively), an agent vertex by its first valued move. Vertices
        outside the winning region keep the value infinity.
        """
        value: dict[Vertex, float] = {}
        waiting: dict[tuple[Vertex, int], int] = {}
        parents: dict[Vertex, list[tuple[Vertex, int]]] = {}
        heap: list = []
        moves = self.moves if moves is None else moves
        for v, options in moves.items():
            if self.terminal(v):
                heapq.heappush(heap, (payoff(v) if self.accepting(v) else 0, self.order[v], v))
            for i, m in enumerate(options):
                waiting[(v, i)] = len(set(m.outcomes)) if reveal == "all" else 1
                for u in set(m.outcomes):
                    parents.setdefault(u, []).append((v, i))
        while heap:
            val, _, v = heapq.heappop(heap)
            if v in value:
                continue
            value[v] = val
            for p, j in parents.get(v, ()):
                waiting[(p, j)] -= 1
                if waiting[(p, j)] == 0 and p not in value:
                    heapq.heappush(heap, (moves[p][j].cost + val, self.order[p], p))
        return {v: value.get(v, INF) for v in self.moves}

    def strategy(self, value: dict[Vertex, float], tie_break: str = "none") -> dict[Vertex, str]:
        """A strategy attaining ``value``, the value function V of a min-max game: with
        ``tie_break`` "none" the canonical one (see ``canonical``); else, among the
        strategies taking a move that attains V at every vertex and winning, the one whose
        worst-case ("worst-case") or best-case ("best-case") cost to go is least at every
        vertex: the min-max (min-min) game over the attaining moves, extracted by the same
        canonical rule (docs/design.md, "Tie-break").

        The best-case strategy wins although it ignores its worse answers: a move either
        reveals a fact, so that every answer knows strictly more, or has a single answer, the
        one it optimises, of smaller (best-case value, rank); knowledge only grows, so no play
        is infinite, and every answer of an attaining move has a finite value, so none stops
        short."""
        if tie_break == "none":
            return self._canonical(value, self.moves, "all")
        attaining = self.attaining(value)
        reveal = "all" if tie_break == "worst-case" else "some"
        return self._canonical(self.minmax(lambda v: 0, attaining, reveal), attaining, reveal)

    def attaining(self, value: dict[Vertex, float]) -> dict[Vertex, tuple[Move, ...]]:
        """The moves attaining ``value``: cost + the largest outcome value = the vertex's own
        (none where the value is infinite; with zero-cost moves some of them loop)."""
        return {v: tuple(m for m in moves if value[v] < INF
                         and m.cost + max(value[u] for u in m.outcomes) == value[v])
                for v, moves in self.moves.items()}

    def _canonical(self, value, moves: dict, reveal: str) -> dict[Vertex, str]:
        return canonical(self.moves.keys(), value, self.terminal,
                         lambda v: [(m.target, m.cost, m.outcomes) for m in moves[v]],
                         self.world.region_index, reveal)

    @cached_property
    def winning(self) -> frozenset[Vertex]:
        """The winning region W: vertices from which the task is reached in every world."""
        values = self.minmax(lambda v: 0)
        return frozenset(v for v, val in values.items() if val < INF)

    def winning_move(self, m: Move) -> bool:
        return all(u in self.winning for u in m.outcomes)

    def cooperative_distances(self, actual: Optional[tuple[int, ...]] = None) -> dict[Vertex, int]:
        """Least cost from the start to each vertex through winning moves only (the best
        response must itself win in every world); restricted to one world when ``actual``."""
        dist: dict[Vertex, int] = {}
        heap = [(0, self.order[v], v) for v in self.initial if self._agrees(v, actual)]
        while heap:
            d, _, v = heapq.heappop(heap)
            if v in dist:
                continue
            dist[v] = d
            for m in self.moves[v]:
                if self.winning_move(m):
                    for u in m.outcomes:
                        if u not in dist and self._agrees(u, actual):
                            heapq.heappush(heap, (d + m.cost, self.order[u], u))
        return dist

    @staticmethod
    def _agrees(v: Vertex, actual: Optional[tuple[int, ...]]) -> bool:
        return actual is None or all(k is None or k == a for k, a in zip(v[2], actual))


def canonical(states, value, terminal, moves, index, reveal: str = "all") -> dict:
    """The strategy the symbolic engine extracts from value layers, here from a value table.

    For each value c, the states of value c are ranked like the iterates of the layer's
    fixpoint: rank 0 are terminal or have a positive-cost move into lower values, rank j > 0
    have a zero-cost move into ranks < j. A rank-0 state takes a positive-cost move attaining
    c, a rank-j state a zero-cost move into ranks < j; the smallest region index breaks ties.
    ``moves(s)`` gives (target, cost, successor states); a move is worth cost + the largest
    successor value, or with ``reveal`` "some" (a cooperative game) the least.
    """
    outcomes = any if reveal == "some" else all
    by_value: dict[float, list] = {}
    for s in states:
        if value[s] < INF:
            by_value.setdefault(value[s], []).append(s)
    table = {}
    done: set = set()   # states whose rank is settled (all lower values, then ranks < j)
    for c in sorted(by_value):
        layer = [s for s in by_value[c] if not terminal(s)]
        choice = {}
        for s in layer:
            good = [(index[t], t) for t, w, succ in moves(s)
                    if w > 0 and outcomes(value[u] <= c - w for u in succ)]
            if good:
                choice[s] = min(good)[1]
        done.update(s for s in by_value[c] if terminal(s) or s in choice)
        table.update(choice)
        pending = [s for s in layer if s not in choice]
        while pending:
            step = {}
            for s in pending:
                good = [(index[t], t) for t, w, succ in moves(s)
                        if w == 0 and outcomes(u in done or value[u] < c for u in succ)]
                if good:
                    step[s] = min(good)[1]
            if not step:
                raise AssertionError("every state of a finite value has a rank")
            done.update(step)
            table.update(step)
            pending = [s for s in pending if s not in step]
    return table

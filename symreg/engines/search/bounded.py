"""Exact evaluation of the search's own strategy by bounded searches over its plays.

For strategies that visit too many vertices to value one by one (every door of a floor seen on
the way multiplies them), this uses what the search proved instead:

- regret: the searched value V. The strategy's regret is at most its root's proven bound hi,
  which is V, and no strategy's is below V;
- witness: a depth-first search for a play whose cost - B(K_end) is V, pruned where the proven
  upper bound hi (the strategy's regret-to-go never exceeds it) is below what is still needed;
- best case: an A* over the strategy's plays, with d_opt(K) as its heuristic, where in a door
  world each door's answer waits until the strategy's move depends on it;
- worst case: the most a play costs, where the strategy is the sure-edge plan in every vertex it
  can still reach (no remembered move refines the knowledge) in a door world: exactly d_pess
  there, the cost of the plan in the world that closes every unknown door. (With patterns no
  world keeps the plan's passages as they are, so every vertex is visited.)

Each search stops at a budget of vertices; then the caller falls back to the symbolic evaluation.
"""

from __future__ import annotations

import heapq
from typing import Optional

from symreg.result import Evaluation
from symreg.engines.search.arena import Arena, Key
from symreg.engines.search.evaluate import witness_of
from symreg.engines.search.game import Game, OverBudget


def bounded_evaluation(game: Game, roots: list[Key], value: float,
                       budget: int) -> Optional[Evaluation]:
    try:
        counter = [budget]
        path = next(p for p in (_attain(game, r, value, set(), counter) for r in roots) if p)
        best = _best_case(game, roots, counter)
        worst = max(_worst_case(game, r, {}, Remembered(game), counter) for r in roots)
    except OverBudget:
        return None
    cost = sum(_step(game, v)[0] for v in path[:-1])
    return Evaluation(True, int(value), int(worst), int(best), witness_of(game.arena, path, cost))


def _step(game: Game, v: Key) -> tuple[int, list[Key]]:
    """The cost of the strategy's move at v and its outcomes."""
    t = game.choose(v)
    w = next(w for u, w, _ in game.arena.graph.out[v[0] // game.arena.graph.nq] if u == t)
    return w, game.arena.after(v, t)


def _spend(counter: list) -> None:
    counter[0] -= 1
    if counter[0] < 0:
        raise OverBudget


def _accepting(game: Game, v: Key) -> bool:
    return v[0] % game.arena.graph.nq in game.arena.graph.accepting


def _attain(game: Game, v: Key, target: float, failed: set, counter) -> Optional[list]:
    """A play from v whose cost - B(K_end) is exactly ``target``, or None."""
    if _accepting(game, v):
        return [v] if -game.arena.best.cost(v[1] & ~v[2]) == target else None
    if game.bounds(v)[1] < target or (v, target) in failed:
        return None
    _spend(counter)
    w, outs = _step(game, v)
    for u in sorted(outs, key=lambda u: -game.bounds(u)[1]):
        play = _attain(game, u, target - w, failed, counter)
        if play:
            return [v] + play
    failed.add((v, target))
    return None


def _best_case(game: Game, roots: list[Key], counter) -> float:
    """An A* over the strategy's plays with d_opt(K) as its heuristic (no play from a vertex
    costs less; consistent, as knowledge only grows). In a door world the environment's
    answers wait until the strategy's move depends on them: a vertex is (s, known, opened,
    pending), standing for every way of opening the pending doors, and one is decided only
    where they would not all give the same move (``_undecided``). Decided at once, doors that
    never matter multiplied the vertices (docs/bench/decisions.md, "The best case keeps doors
    pending")."""
    a, dist = game.arena, game.dist
    g, nq = a.graph, a.graph.nq
    moved = remembered_at(game.move)
    s0, known0, _ = roots[0]
    starts = [(s0, known0, 0, known0)] if a.atoms.monotone else [r + (0,) for r in roots]
    h = lambda v: dist.optimistic(v[1] & ~v[2] & ~v[3], v[0])  # noqa: E731
    heap = [(h(v), 0, v) for v in starts]
    heapq.heapify(heap)
    settled = set()
    while heap:
        _, cost, v = heapq.heappop(heap)
        if v in settled:
            continue
        settled.add(v)
        s = v[0]
        if s % nq in g.accepting:
            return cost
        _spend(counter)
        t, outs = deferred_step(a, v, moved, game.choose)
        w = next((w for u, w, _ in g.out[s // nq] if u == t), 0)   # (0: a door decided)
        for u in outs:
            if u not in settled:
                heapq.heappush(heap, (cost + w + h(u), cost + w, u))
    raise AssertionError("a winning strategy reaches acceptance")


def deferred_step(a: Arena, v: tuple, moved: dict, choose) -> tuple[Optional[int], list]:
    """(the region moved to, the vertices after) from a vertex with pending doors, under a
    strategy that is ``choose`` where there are none and the sure-edge plan wherever
    ``moved`` has no move: (None, both answers) where a door must be decided first. The doors
    a move sees are pending in a door world and answered at once with patterns."""
    s, known, opened, pending = v
    door = _undecided(a, v, moved)
    if door:
        rest = pending & ~door
        return None, [(s, known, opened | door, rest), (s, known, opened, rest)]
    t = choose((s, known, opened)) if not pending else a.dist.plan(opened, s)
    if t < 0:
        return t, []
    if not a.atoms.monotone:
        return t, [o + (0,) for o in a.after((s, known, opened), t)]
    new, u = a.atoms.seen[t] & ~known, t * a.graph.nq + a.graph.step[s % a.graph.nq][t]
    return t, [(u, known | new, opened, pending | new)]


def remembered_at(table: dict) -> dict[tuple[int, int], list[int]]:
    """The opened masks of a table of remembered moves, by (state, known)."""
    moved: dict[tuple[int, int], list[int]] = {}
    for s, known, opened in table:
        moved.setdefault((s, known), []).append(opened)
    return moved


def _undecided(a: Arena, v: tuple, moved: dict) -> int:
    """A pending door whose answer the move at v depends on (0: none). With no remembered move
    at a knowledge v stands for, the move is the plan's (``rows.Distances.plan``), the same for
    every answer when it is with every pending door closed and with every one open: the sure
    distance cannot differ in between, nor can a lower-numbered region start a shortest path.
    Else a door on a shortest path with every pending door open, where it differs."""
    s, known, opened, pending = v
    if not pending:
        return 0
    if any(not opened & ~o and not o & ~(opened | pending) for o in moved.get((s, known), ())):
        return pending & -pending
    d, g, every = a.dist, a.graph, opened | pending
    sure, least = d.pessimistic(opened, s), d.pessimistic(every, s)
    move = d.lowest(opened, s, sure)
    if move is None:                    # a zero-cost plateau: the move is the tree's
        return pending & -pending
    if least == sure:
        other = d.lowest(every, s, sure)
        if other == move:
            return 0
        if g.gate(s, other) & pending:
            return g.gate(s, other) & pending
        s = other * g.nq + g.step[s % g.nq][other]
    while True:                         # the path is shorter than the sure one: a door is on it
        t = d.plan(every, s)
        if g.gate(s, t) & pending:
            return g.gate(s, t) & pending
        s = t * g.nq + g.step[s % g.nq][t]


class Remembered:
    """The knowledges of the remembered moves, as bitsets over them per atom, to ask whether
    one refines a knowledge K in a few big-integer operations per atom K knows rather than a
    scan of them (docs/bench/decisions.md, "Remembered moves as bitsets per atom")."""

    def __init__(self, game: Game):
        pairs = list({(k, o) for _, k, o in game.move})
        self.every = (1 << len(pairs)) - 1
        atoms = game.arena.atoms.all.bit_length()
        # every pair's atoms as a row of digits, then each atom's column read as an integer
        known = "".join(f"{k:0{atoms}b}"[::-1] for k, _ in reversed(pairs))
        opened = "".join(f"{o:0{atoms}b}"[::-1] for _, o in reversed(pairs))
        self.lacking = [self.every & ~int(known[a::atoms] or "0", 2) for a in range(atoms)]
        self.opening = [int(opened[a::atoms] or "0", 2) for a in range(atoms)]

    def refine(self, known: int, opened: int) -> bool:
        """Whether some remembered knowledge knows all K knows, with the same answers."""
        left = self.every
        while known and left:
            a = (known & -known).bit_length() - 1
            known &= known - 1
            left &= ~self.lacking[a] & (self.opening[a] if opened >> a & 1 else ~self.opening[a])
        return bool(left)


def _worst_case(game: Game, v: Key, memo: dict, moved: Remembered, counter) -> float:
    if v in memo:
        return memo[v]
    s, known, opened = v
    if _accepting(game, v):
        return 0
    if game.arena.atoms.monotone and not moved.refine(known, opened):
        memo[v] = game.dist.pessimistic(opened, s)   # the plan from here on
        return memo[v]
    _spend(counter)
    w, outs = _step(game, v)
    memo[v] = w + max(_worst_case(game, u, memo, moved, counter) for u in outs)
    return memo[v]



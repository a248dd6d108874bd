"""Exact evaluation of the search's own strategy by bounded searches over its plays.

For strategies that visit too many vertices to value one by one (every door of a floor seen on
the way multiplies them), this uses what the search proved instead:

- regret: the searched value V. The strategy's regret is at most its root's proven bound hi,
  which is V, and no strategy's is below V;
- witness: a depth-first search for a play whose cost - B(K_end) is V, pruned where the proven
  upper bound hi (the strategy's regret-to-go never exceeds it) is below what is still needed;
- best case: an A* over the strategy's plays, with d_opt(K) as its heuristic (no play from a
  vertex costs less; consistent, as knowledge only grows);
- worst case: the most a play costs, where the strategy is the sure-edge plan in every vertex it
  can still reach (no remembered move refines the knowledge) in a door world: exactly d_pess
  there, the cost of the plan in the world that closes every unknown door. (With patterns no
  world keeps the plan's passages as they are, so every vertex is visited.)

Each search stops at a budget of vertices; then the caller falls back to the symbolic evaluation.
"""

from __future__ import annotations

import heapq
from typing import Optional

from ..result import Evaluation
from .evaluate import witness_of
from .game import Game, Key, OverBudget


def bounded_evaluation(game: Game, roots: list[Key], value: float,
                       budget: int) -> Optional[Evaluation]:
    try:
        counter = [budget]
        path = next(p for p in (_attain(game, r, value, set(), counter) for r in roots) if p)
        best = _best_case(game, roots, counter)
        worst = max(_worst_case(game, r, {}, set(_refined(game)), counter) for r in roots)
    except OverBudget:
        return None
    cost = sum(_step(game, v)[0] for v in path[:-1])
    return Evaluation(True, int(value), int(worst), int(best), witness_of(game.dist, path, cost))


def _step(game: Game, v: Key) -> tuple[int, list[Key]]:
    """The cost of the strategy's move at v and its outcomes."""
    d = game.dist
    s, known, opened = v
    x, q = divmod(s, d.nq)
    t = game.choose(v)
    w = next(w for u, w, _ in d.out[x] if u == t)
    return w, d.outcomes(d.seen[t] & ~known, known, opened, t * d.nq + d.step[q][t])


def _spend(counter: list) -> None:
    counter[0] -= 1
    if counter[0] < 0:
        raise OverBudget


def _accepting(game: Game, v: Key) -> bool:
    return v[0] % game.dist.nq in game.dist.accepting


def _attain(game: Game, v: Key, target: float, failed: set, counter) -> Optional[list]:
    """A play from v whose cost - B(K_end) is exactly ``target``, or None."""
    if _accepting(game, v):
        return [v] if -game.dist.best(v[1] & ~v[2]) == target else None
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
    d = game.dist
    h = lambda u: d.optimistic(u[1] & ~u[2], u[0])  # noqa: E731
    heap = [(h(r), 0, r) for r in roots]
    heapq.heapify(heap)
    settled = set()
    while heap:
        _, g, v = heapq.heappop(heap)
        if v in settled:
            continue
        settled.add(v)
        if _accepting(game, v):
            return g
        _spend(counter)
        w, outs = _step(game, v)
        for u in outs:
            if u not in settled:
                heapq.heappush(heap, (g + w + h(u), g + w, u))
    raise AssertionError("a winning strategy reaches acceptance")


def _refined(game: Game) -> set[tuple[int, int]]:
    """The knowledges (known, opened) of the vertices with a remembered move."""
    return {(k, o) for _, k, o in game.move}


def _worst_case(game: Game, v: Key, memo: dict, moved: set, counter) -> float:
    if v in memo:
        return memo[v]
    s, known, opened = v
    if _accepting(game, v):
        return 0
    if game.dist.monotone and not any(k & known == known and o & known == opened
                                      for k, o in moved):
        memo[v] = game.dist.pessimistic(opened, s)   # the plan from here on
        return memo[v]
    _spend(counter)
    w, outs = _step(game, v)
    memo[v] = w + max(_worst_case(game, u, memo, moved, counter) for u in outs)
    return memo[v]



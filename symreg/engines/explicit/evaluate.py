"""Exact evaluation of a positional strategy on the explicit arena (docs/design.md, Fact 1).

reg(xi) = max over the plays pi of xi of cost(pi) - B(K_end(pi)), where B(K) is the least cost
of a cooperative play from the start, through winning moves, to an accepting vertex, whose
knowledge is compatible with K. A strategy is any callable vertex -> region name or None (stop).
"""

from __future__ import annotations

import sys
from typing import Callable, Optional

from symreg.model import Knowledge, compatible
from symreg.play import run
from symreg.reason import ending
from symreg.result import Evaluation, Run, Witness
from symreg.engines.explicit.arena import INF, Arena, Move, Vertex

Choose = Callable[[Vertex], Optional[str]]


class BestResponse:
    """B(K) and a knowledge attaining it, from the cooperative distances through winning moves."""

    def __init__(self, arena: Arena):
        dist = arena.cooperative_distances()
        self.ends = sorted((d, arena.order[v], v[2]) for v, d in dist.items() if arena.accepting(v))

    def __call__(self, k: Knowledge) -> tuple[float, Optional[Knowledge]]:
        for d, _, ku in self.ends:
            if compatible(ku, k):
                return d, ku
        return INF, None


def move_to(arena: Arena, v: Vertex, target: Optional[str]) -> Optional[Move]:
    return next((m for m in arena.moves[v] if m.target == target), None)


def evaluate(arena: Arena, best: BestResponse, choose: Choose) -> Evaluation:
    """Regret, worst- and best-case cost of ``choose`` over every world, and a witness world."""
    memo: dict[Vertex, tuple] = {}
    on_path: set[Vertex] = set()

    def play(v: Vertex) -> tuple:
        """(regret, worst, best, path, end vertex, B there) from v on, or ("fail", reason)."""
        if v in memo:
            return memo[v]
        if v in on_path:
            return ("fail", ending(arena.world, v[0], v[2], looped=True))
        if arena.terminal(v):
            b = best(v[2])[0] if arena.accepting(v) else 0   # a hopeless stop: B is 0
            memo[v] = (-b, 0, 0, (v[0],), v, b)
            return memo[v]
        target = choose(v)
        m = move_to(arena, v, target)
        if m is None:
            reason = (ending(arena.world, v[0], v[2], looped=False) if target is None
                      else f"the strategy moves from {v[0]} to {target}, which is not passable")
            memo[v] = ("fail", reason)
            return memo[v]
        on_path.add(v)
        results = [play(u) for u in m.outcomes]
        on_path.discard(v)
        failed = next((r for r in results if r[0] == "fail"), None)
        if failed:
            memo[v] = failed
            return failed
        top = max(results, key=lambda r: r[0])
        memo[v] = (m.cost + top[0], m.cost + max(r[1] for r in results),
                   m.cost + min(r[2] for r in results), (v[0],) + top[3], top[4], top[5])
        return memo[v]

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(arena.moves) + 1000))
    try:
        results = [play(v) for v in arena.initial]
    finally:
        sys.setrecursionlimit(limit)
        del play  # the recursive closure is a reference cycle holding ``choose``
    failed = next((r for r in results if r[0] == "fail"), None)
    if failed:
        return Evaluation(False, None, None, None, None, failed[1])
    top = max(results, key=lambda r: r[0])
    b = top[5]
    cost = top[0] + b
    world = arena.world
    end = top[4]
    stopped = arena.hopeless(end)
    env = world.most_open(end[2]) if stopped else complete(world, best, end[2])
    return Evaluation(True, int(top[0]), int(max(r[1] for r in results)),
                      int(min(r[2] for r in results)),
                      Witness.of(world, env, top[3], int(cost), int(b), stopped))


def complete(world, best: BestResponse, k: Knowledge) -> tuple[int, ...]:
    """The witness's whole world, by the symbolic engine's rule: each fact k does not know, in
    order, takes the largest value for which some knowledge fixing the facts so far still has
    B <= B(k) (the least refined one: every later fact unknown). For door worlds: T_opt(k)."""
    b, _ = best(k)
    values = list(k)
    for f, v in enumerate(k):
        if v is None:
            values[f] = next(u for u in reversed(range(len(world.facts[f].domain)))
                             if best(tuple(values[:f]) + (u,) + (None,) * (len(k) - f - 1))[0]
                             <= b)
    return tuple(values)


def simulate(arena: Arena, choose: Choose, actual: tuple[int, ...], name: str = "") -> Run:
    """Run ``choose`` in one actual world (stops on a stop too early or a loop)."""
    return run(arena.world, arena.automaton, choose, actual, name,
               best_response_cost(arena, actual))


def best_response_cost(arena: Arena, actual: tuple[int, ...]) -> Optional[int]:
    """The cost in hindsight: the best winning strategy's cost in this world (None if none)."""
    if not all(v in arena.winning for v in arena.initial):
        return None
    dist = arena.cooperative_distances(actual)
    costs = [d for v, d in dist.items() if arena.accepting(v)]
    if not costs and arena.world.where_possible:
        return 0            # the task is impossible in this world
    return min(costs) if costs else None

"""The expected cost of a strategy where the world gives every door a probability.

Regret needs no probabilities; the Canadian Traveller literature reports the expected cost
over doors closed independently, each with its own probability, so that is what a world with
``closed with probability P`` on every door also gets (docs/ctp.md). The strategy is
positional, so the expected cost-to-go of an agent vertex (x, q, K) depends on the vertex
alone (the doors K does not know are still independent, at their prior probabilities): one
memoised walk over the vertices the strategy visits from the start, each reveal's answers
weighted by the product of the probabilities of what they reveal. A play that stops (the task
done, or, where possible, the strategy giving up) adds nothing more.
"""

from __future__ import annotations

import random
import time
from typing import Optional

from symreg.play import run
from symreg.vocabulary import Strategy
from symreg.model import CLOSED, OPEN, Knowledge, World
from symreg.result import ExpectedCost

FLOOR = 20_000
"""Vertices always walked; beyond them the walk stops once it has taken half of ``SHARE`` of
the solve's time, and the estimate that replaces it takes the other half: the figure should
never cost more than twice the solve."""
SHARE = 2.0
RUNS = 30, 1000
"""The estimate's runs: at least the first, then until its seconds are over, at most the
second."""
Z95 = 1.96
"""The normal quantile of a 95 % interval: a mean of at least 30 runs of costs within a
bounded range is close enough to normal for this."""


def applies(world: World) -> bool:
    """Whether ``solve`` reports an expected cost: some door of the world has a probability
    (where some other door or a pattern has none, the report says so)."""
    return any(d.p_closed is not None for d in world.doors)


def unknown_chance(world: World) -> Optional[str]:
    """Why the expected cost cannot be had (a door or a pattern without probability), or
    None: then fact i is door i, closed with chance ``world.doors[i].p_closed``."""
    missing = [d.name for d in world.doors if d.p_closed is None]
    if missing:
        return f"door {missing[0]} has no probability"
    if world.patterns:
        return f"the successor pattern of {world.patterns[0].region} has no probability"
    return None


def expected_cost(world: World, dfa, strategy: Strategy, seconds: float,
                  floor: int = FLOOR) -> ExpectedCost:
    """The expected cost of ``strategy`` from the start, or None with a reason: a door or a
    pattern without probability, a loop. Past ``floor`` vertices, once the walk has taken half
    of ``seconds``, it is estimated instead, within the other half (``estimate``)."""
    start = time.perf_counter()
    missing = unknown_chance(world)
    if missing:
        return ExpectedCost(None, missing)
    p_closed = [d.p_closed for d in world.doors]

    def answers(knowledge: Knowledge, region: str, q: int) -> list[tuple[float, tuple]]:
        unknown = [i for i in world.revealed_at[region] if knowledge[i] is None]
        out = []
        for k in world.reveal(knowledge, region):
            w = 1.0
            for i in unknown:
                w *= p_closed[i] if k[i] == CLOSED else 1.0 - p_closed[i]
            out.append((w, (region, q, k)))
        return out

    q0 = dfa.step(dfa.initial, world.labels(world.start))
    roots = answers(world.no_knowledge, world.start, q0)
    value: dict[tuple, float] = {}
    moves: dict[tuple, tuple[int, list]] = {}   # expanded vertex -> (cost, weighted answers)
    stack = [v for _, v in roots]
    while stack:
        v = stack[-1]
        if v in value:
            stack.pop()
        elif v in moves:       # its answers are valued: it is done
            cost, outcomes = moves[v]
            value[v] = cost + sum(w * value[u] for w, u in outcomes)
            stack.pop()
        else:
            if len(moves) >= floor and time.perf_counter() - start > seconds / 2:
                return estimate(world, dfa, strategy.choose, seconds, start=start)
            x, q, k = v
            target = None if q in dfa.accepting else strategy.choose(v)
            edge = next((e for e in world.out_edges[x] if e.target == target
                         and world.exists(e, k)), None)
            if edge is None:
                value[v] = 0.0
                stack.pop()
                continue
            outcomes = answers(k, target, dfa.step(q, world.labels(target)))
            moves[v] = (edge.cost, outcomes)
            for _, u in outcomes:
                if u in moves and u not in value:   # expanded, not done: on the current path
                    return ExpectedCost(None, f"the strategy may go round a loop back to "
                                              f"{u[0]}", _since(start))
                if u not in value:
                    stack.append(u)
    return ExpectedCost(sum(w * value[v] for w, v in roots), None, _since(start))


def estimate(world: World, dfa, choose, seconds: float, seed: int = 0,
             runs: tuple[int, int] = RUNS, start: Optional[float] = None) -> ExpectedCost:
    """The expected cost estimated where the walk is too large: the mean cost of the
    strategy's runs in worlds drawn with the doors' probabilities (seeded), with the half-width
    of its 95 % interval; at least ``runs[0]`` runs, then until ``seconds`` (from ``start``)
    are over, at most ``runs[1]``. None with the reason where a door or a pattern has no
    probability, or a run does not end as it must."""
    start = time.perf_counter() if start is None else start
    missing = unknown_chance(world)
    if missing:
        return ExpectedCost(None, missing)
    rng = random.Random(seed)
    p_closed = [d.p_closed for d in world.doors]
    costs: list[int] = []
    while len(costs) < runs[1] and (len(costs) < runs[0] or _since(start) <= seconds):
        actual = tuple(CLOSED if rng.random() < p else OPEN for p in p_closed)
        r = run(world, dfa, choose, actual, "", None)
        if not r.finished:
            return ExpectedCost(None, "the strategy does not guarantee the task",
                                _since(start))
        costs.append(r.cost)
    n = len(costs)
    mean = sum(costs) / n
    spread = (sum((c - mean) ** 2 for c in costs) / (n - 1)) ** 0.5 if n > 1 else 0.0
    return ExpectedCost(mean, None, _since(start), Z95 * spread / n ** 0.5, n, seed)


def _since(start: float) -> float:
    return time.perf_counter() - start

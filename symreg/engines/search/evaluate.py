"""Exact evaluation of a positional strategy over the vertices it visits (Fact 1).

One pass over the strategy's own reachable vertices, each once (not once per play), up to a
budget: regret
R(v) = w + max R(outcomes), terminal -B(K); worst and best cost likewise with max and min. The
witness follows, from the start, an outcome that keeps R, and completes the knowledge it ends
with to a world where B stays (``BestResponse.completion``: for doors T_opt, Fact 3).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Optional

from symreg.reason import ending
from symreg.result import Evaluation, Witness
from symreg.engines.search.arena import Arena, Key

CHECK_EVERY = 1 << 10   # vertices between looks at a deadline
EVALUATION_BUDGET = 50_000_000
"""Vertices times product states the one-by-one evaluation may visit before the symbolic one
takes over (each new knowledge there may cost a distance over the product graph)."""


@dataclass
class Plays:
    """The vertices a strategy visits, found and not yet valued: each key's (cost, outcomes),
    None where accepting, and every key after its outcomes."""

    arena: Arena
    roots: list[Key]
    step: dict[Key, Optional[tuple]]
    order: list[Key]

    def costs(self) -> tuple[float, float]:
        """The strategy's worst-case and best-case costs: without B, so without its cost."""
        step, value = self.step, {}
        for v in self.order:
            if step[v] is None:
                value[v] = (0, 0)
                continue
            w, outs = step[v]
            value[v] = (w + max(value[u][0] for u in outs), w + min(value[u][1] for u in outs))
        return (max(value[u][0] for u in self.roots), min(value[u][1] for u in self.roots))

    def expected(self, p_closed: list[float]) -> float:
        """The expected cost over doors closed independently, door i with chance
        ``p_closed[i]`` (``expected.py``; in a door world atom i is door i): each outcome
        weighted by the chances of the doors it reveals, as the walk over named vertices does,
        on the vertices found."""
        chance: dict[tuple[int, int], float] = {}

        def weight(known: int, u: Key) -> float:
            new = u[1] & ~known
            got = new, u[2] & new
            w = chance.get(got)
            if w is None:
                w, rest = 1.0, new
                while rest:
                    a = rest & -rest
                    rest ^= a
                    p = p_closed[a.bit_length() - 1]
                    w *= 1.0 - p if u[2] & a else p
                chance[got] = w
            return w

        step, value = self.step, {}
        for v in self.order:
            if step[v] is None:
                value[v] = 0.0
                continue
            w, outs = step[v]
            value[v] = w + sum(weight(v[1], u) * value[u] for u in outs)
        return sum(weight(0, u) * value[u] for u in self.roots)

    def evaluation(self, deadline: Optional[float] = None) -> Optional[Evaluation]:
        """The strategy's exact evaluation; None once ``deadline`` (``time.perf_counter``)
        has passed, as an anytime solve may need (each vertex's B is most of the time)."""
        best, step, roots = self.arena.best, self.step, self.roots
        value: dict[Key, tuple] = {}      # key -> (regret, worst, best, next key or None, cost)
        for i, v in enumerate(self.order):
            if deadline is not None and i % CHECK_EVERY == 0 and time.perf_counter() > deadline:
                return None
            if step[v] is None:         # accepting, or a hopeless stop (B is 0 there)
                closed = v[1] & ~v[2]
                value[v] = (0 if best.hopeless(closed) else -best.cost(closed), 0, 0, None, 0)
                continue
            w, outs = step[v]
            top = max(outs, key=lambda u: value[u][0])     # the first that attains the max
            value[v] = (w + value[top][0], w + max(value[u][1] for u in outs),
                        w + min(value[u][2] for u in outs), top, w)
        start = max(roots, key=lambda u: value[u][0])
        return Evaluation(True, value[start][0], max(value[u][1] for u in roots),
                          min(value[u][2] for u in roots), _witness(self.arena, value, start))


def evaluate(arena: Arena, choose: Callable[[Key], int], roots: list[Key],
             budget: int) -> Optional[Evaluation]:
    """None when the strategy visits more than ``budget`` vertices (facts that do not matter
    multiply them; the symbolic evaluation does not mind them)."""
    plays = visit(arena, choose, roots, budget)
    return plays.evaluation() if isinstance(plays, Plays) else plays


def visit(arena: Arena, choose: Callable[[Key], int], roots: list[Key],
          budget: int, deadline: Optional[float] = None) -> Plays | Evaluation | None:
    """The strategy's vertices, or the Evaluation of where it fails, or None past ``budget``
    vertices or ``deadline``. They are found before they are valued, so that a strategy past
    the budget, or one that is never valued, costs no B(K), which is most of the time of
    valuing them."""
    world, g, hopeless = arena.world, arena.graph, arena.best.hopeless
    nq = g.nq
    step: dict[Key, Optional[tuple]] = {}
    order: list[Key] = []
    finished: set[Key] = set()
    for root in roots:
        stack = [root]
        while stack:
            v = stack[-1]
            if v in finished:
                stack.pop()
            elif v in step:                 # its outcomes are finished
                finished.add(v)
                order.append(v)
                stack.pop()
            elif v[0] % nq in g.accepting or hopeless(v[1] & ~v[2]):
                step[v] = None
            else:
                s, known, opened = v
                t = choose(v)
                cost = next((w for u, w, gate in g.out[s // nq] if u == t
                             and (not gate or opened & gate)), None)
                if cost is None:
                    if t < 0:
                        return _failure(arena, v, looped=False)
                    return _failure(arena, v, passing=world.region_names[t])
                outs = arena.after(v, t)
                for u in outs:
                    if u in step and u not in finished:     # on the way here
                        return _failure(arena, u, looped=True)
                step[v] = (cost, outs)
                if len(step) > budget or deadline is not None and len(step) % CHECK_EVERY == 0 \
                        and time.perf_counter() > deadline:
                    return None
                stack.extend(u for u in outs if u not in finished)
    return Plays(arena, roots, step, order)


def _witness(arena: Arena, value: dict, v: Key) -> Witness:
    keys, cost = [v], 0
    while value[v][3] is not None:
        cost += value[v][4]
        v = value[v][3]
        keys.append(v)
    return witness_of(arena, keys, cost)


def witness_of(arena: Arena, keys: list[Key], cost: int) -> Witness:
    """The witness of a play (its vertices and cost) in a world compatible with the knowledge
    it ends with where B stays."""
    world, best = arena.world, arena.best
    _, known, opened = keys[-1]
    path = tuple(world.region_names[v[0] // arena.graph.nq] for v in keys)
    if best.hopeless(known & ~opened):      # it stopped: every completion is alike
        return Witness.of(world, world.most_open(arena.atoms.knowledge(known, opened)), path,
                          cost, 0, stopped=True)
    env = best.completion(known, opened)
    return Witness.of(world, env, path, cost, int(best.cost(known & ~opened)))


def _failure(arena: Arena, v: Key, looped: bool = False,
             passing: Optional[str] = None) -> Evaluation:
    """Where the strategy leaves the robot (``reason.ending``), or the passage it names that
    is not there."""
    world = arena.world
    region = world.region_names[v[0] // arena.graph.nq]
    k = arena.atoms.knowledge(v[1], v[2])
    text = ending(world, region, k, looped) if passing is None else (
        f"the strategy moves from {region} to {passing}, which is not passable")
    return Evaluation(False, None, None, None, None, text)

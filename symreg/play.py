"""Playing a positional strategy in one actual world: the path, whether the task got done,
the cost. Both engines run their strategies through this one loop."""

from __future__ import annotations

from typing import Callable, Optional

from .automaton import TaskAutomaton
from .model import World


def play(world: World, dfa: TaskAutomaton, choose: Callable[[tuple], Optional[str]],
         actual: tuple[int, ...]) -> tuple[tuple[str, ...], bool, int]:
    """Follow ``choose`` (vertex (x, q, K) -> next region or None) in the world ``actual``
    until the task is done, the strategy stops or names no passage, or a vertex repeats."""
    k = next(world.reveal_in(world.no_knowledge, world.start, actual))
    v = (world.start, dfa.step(dfa.initial, world.labels(world.start)), k)
    path, cost, seen = [world.start], 0, {v}
    while v[1] not in dfa.accepting:
        target = choose(v)
        edge = next((e for e in world.out_edges[v[0]]
                     if e.target == target and world.exists(e, v[2])), None)
        if edge is None:
            break
        v = (target, dfa.step(v[1], world.labels(target)),
             next(world.reveal_in(v[2], target, actual)))
        path.append(target)
        cost += edge.cost
        if v in seen:
            break
        seen.add(v)
    return tuple(path), v[1] in dfa.accepting, cost

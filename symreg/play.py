"""One play of a positional strategy through the world, with the environment's answer at each
reveal pluggable (``outcome``): the actual world (``play``), the outcome that keeps the regret (a
witness), one that keeps the strategy outside where it surely succeeds (how it fails). The
engines' runs and witnesses walk here. Other walks differ in what they follow: a saved strategy
file is walked by its controller (``strategy.execute``, no engine needed), and a table strategy's
BDD follows every reveal at once (``engines.base.relation_by_play``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Literal, Optional

from symreg.automaton import TaskAutomaton
from symreg.model import Knowledge, World
from symreg.reason import hopeless, stop_ending
from symreg.result import Run

Outcome = Callable[[Knowledge, str, int], Knowledge]
"""(knowledge, region entered, task stage there) -> the knowledge after what is seen there."""


@dataclass(frozen=True)
class Walk:
    path: tuple[str, ...]
    end: tuple                  # the last vertex (x, q, K)
    cost: int
    ending: Literal["done", "stopped", "looped"]   # stopped: no move, or no such passage


def walk(world: World, dfa: TaskAutomaton, choose: Callable[[tuple], Optional[str]],
         outcome: Outcome) -> Walk:
    """Follow ``choose`` (vertex (x, q, K) -> next region or None) from the start until the task
    is done, the strategy stops or names no passage, or a vertex repeats."""
    q = dfa.step(dfa.initial, world.labels(world.start))
    v = (world.start, q, outcome(world.no_knowledge, world.start, q))
    path, cost, seen = [world.start], 0, {v}
    while v[1] not in dfa.accepting:
        target = choose(v)
        edge = next((e for e in world.out_edges[v[0]]
                     if e.target == target and world.exists(e, v[2])), None)
        if edge is None:
            return Walk(tuple(path), v, cost, "stopped")
        q = dfa.step(v[1], world.labels(target))
        v = (target, q, outcome(v[2], target, q))
        path.append(target)
        cost += edge.cost
        if v in seen:
            return Walk(tuple(path), v, cost, "looped")
        seen.add(v)
    return Walk(tuple(path), v, cost, "done")


def run(world: World, dfa: TaskAutomaton, choose: Callable[[tuple], Optional[str]],
        actual: tuple[int, ...], name: str, best: Optional[int]) -> Run:
    """The run of ``choose`` in ``actual``, every engine's ``run``: ``best`` is the best
    response's cost there; a stop where the task is owed only where possible and the robot
    knows it impossible is how such a run must end."""
    w = walk(world, dfa, choose, lambda k, x, q: next(world.reveal_in(k, x, actual)))
    if (w.ending == "stopped" and world.where_possible
            and hopeless(world, dfa, w.end[2])):
        return Run(name, w.path, False, w.cost, best, stop_ending(world, w.end[0], w.end[2]),
                   stopped=True)
    return Run(name, w.path, w.ending == "done", w.cost, best)


def every_play(world: World, dfa: TaskAutomaton, choose: Callable[[tuple], Optional[str]],
               budget: int) -> Optional[list[tuple[Run, int]]]:
    """Every play of ``choose``, over all environments at once: each as a Run without a best
    response, with how many environments it stands for (those that agree with what it
    revealed: the facts it never saw take any value); None past ``budget`` vertices. Where
    plays are few this gives a strategy's mean cost over every environment exactly, however
    many environments there are, with the same endings as ``run``."""
    sizes = [len(f.domain) for f in world.facts]

    def environments(k: Knowledge) -> int:
        n = 1
        for v, size in zip(k, sizes):
            n *= size if v is None else 1
        return n

    def ended(path, v, cost, ending: str) -> tuple[Run, int]:
        if ending == "stopped" and world.where_possible and hopeless(world, dfa, v[2]):
            return (Run("", path, False, cost, None, stop_ending(world, v[0], v[2]),
                        stopped=True), environments(v[2]))
        return Run("", path, ending == "done", cost, None), environments(v[2])

    q = dfa.step(dfa.initial, world.labels(world.start))
    todo = [((world.start, q, k), (world.start,), 0, frozenset({(world.start, q, k)}))
            for k in world.reveal(world.no_knowledge, world.start)]
    plays, visited = [], 0
    while todo:
        v, path, cost, seen = todo.pop()
        visited += 1
        if visited > budget:
            return None
        if v[1] in dfa.accepting:
            plays.append(ended(path, v, cost, "done"))
            continue
        target = choose(v)
        edge = next((e for e in world.out_edges[v[0]]
                     if e.target == target and world.exists(e, v[2])), None)
        if edge is None:
            plays.append(ended(path, v, cost, "stopped"))
            continue
        q = dfa.step(v[1], world.labels(target))
        for k in world.reveal(v[2], target):
            u = (target, q, k)
            if u in seen:       # a loop: that play never ends
                plays.append(ended(path + (target,), u, cost + edge.cost, "looped"))
            else:
                todo.append((u, path + (target,), cost + edge.cost, seen | {u}))
    return plays

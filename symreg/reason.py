"""Why no strategy guarantees the task: one sentence, from the world and the task alone.

Every engine gives this same reason, so it depends on nothing an engine computes. It rests on
feasibility in a fixed environment: with every hidden fact known, the robot only needs *some*
path, a reachability question over (region, task stage) pairs. Feasibility is monotone in the
passages that exist, so the search below is exact without listing the environments:

- every door is set to the value that suits the question (closed to look for an environment
  where the task is impossible, open to look for one where it is possible);
- a pattern not yet fixed allows the union of its options, which over-approximates every way
  of fixing it: if even that is infeasible, so is every completion; if a path is found that
  crosses no unfixed pattern, every completion keeps it. Otherwise the search branches on the
  first unfixed pattern the path crosses, over its inclusion-minimal options (looking for
  impossibility) or all of them (looking for a possible one).

When the task is possible in every environment and still no strategy guarantees it, the
environment wins through what it shows on the way: only successor patterns can do that
(a door-only world in which the all-closed world is feasible is won by that world's path).
"""

from __future__ import annotations

from collections import deque
from typing import Optional

from symreg.automaton import TaskAutomaton
from symreg.model import CLOSED, OPEN, Knowledge, World

Assignment = dict[int, int]
"""Fact index -> value index, for the facts that are fixed; the others are left open."""


def unwinnable_reason(world: World, dfa: TaskAutomaton) -> str:
    """The reason no strategy guarantees the task (call it only when none does)."""
    if world.where_possible:
        return ("no strategy does the task in every environment that allows it, even "
                "stopping where it is impossible: the robot must commit to a way (a one-way "
                "passage, or a successor pattern seen too late) before it can know whether "
                "that way works")
    facts = impossibility(world, dfa)
    if facts == {}:
        return (f"the task cannot be done in any environment: no path from {world.start} "
                "does it, whatever is hidden")
    if facts is not None:
        return f"the task cannot be done at all in any environment where {_describe(world, facts)}"
    return ("the task can be done in every environment, but no strategy does it in all of "
            "them: the successor patterns the robot sees on the way show it too late which "
            "way works")


def lost_at_once(world: World, dfa: TaskAutomaton) -> bool:
    """One graph search shows that no strategy guarantees a task owed everywhere: even with
    every door closed and every pattern allowing all its options' passages the task cannot
    be done, so the world that closes every door defeats every strategy. Engines ask it
    before a winning region over every knowledge, which is long to find on large maps."""
    closed = {f: CLOSED for f, fact in enumerate(world.facts) if fact.kind == "door"}
    return not world.where_possible and _path(world, dfa, closed) is None


def impossibility(world: World, dfa: TaskAutomaton) -> Optional[Assignment]:
    """Facts whose values make the task impossible whatever the other facts are: {} when it
    is impossible in every environment, None when it is possible in every one. Each fact
    given is needed: without it (a door open, a pattern free) some path does the task."""
    if _search(world, dfa, possible=True) is None:
        return {}
    impossible = _search(world, dfa, possible=False)
    return None if impossible is None else _minimal(world, dfa, impossible)


def hopeless(world: World, dfa: TaskAutomaton, knowledge: Knowledge) -> bool:
    """No completion of ``knowledge`` allows the task: where the task is owed only where
    possible, the robot stops here."""
    given = {f: v for f, v in enumerate(knowledge) if v is not None}
    return _search(world, dfa, possible=True, given=given) is None


def _search(world: World, dfa: TaskAutomaton, possible: bool,
            given: Optional[Assignment] = None) -> Optional[Assignment]:
    """A partial assignment extending ``given`` every completion of which makes the task
    possible (``possible``) or impossible; None when there is none."""
    doors = {f: OPEN if possible else CLOSED
             for f, fact in enumerate(world.facts) if fact.kind == "door"}
    todo = [{**doors, **(given or {})}]
    while todo:
        fixed = todo.pop()
        path = _path(world, dfa, fixed)
        if path is None:
            if possible:
                continue
            return fixed
        crossed = next((f for f in _patterns_crossed(world, path) if f not in fixed), None)
        if crossed is None:
            if possible:
                return fixed
            continue
        options = _options(world, crossed)
        values = [i for i, o in enumerate(options)
                  if possible or not any(other < o for other in options)]
        todo.extend({**fixed, crossed: i} for i in reversed(values))
    return None


def _minimal(world: World, dfa: TaskAutomaton, fixed: Assignment) -> Assignment:
    """Drop every fixed fact whose value the impossibility does not need (a dropped door is
    open, a dropped pattern allows all its options), in fact order."""
    fixed = dict(fixed)
    for f in sorted(fixed):
        rest = {g: v for g, v in fixed.items() if g != f}
        if _path(world, dfa, rest) is None:
            fixed = rest
    return fixed


def _path(world: World, dfa: TaskAutomaton, fixed: Assignment) -> Optional[list[str]]:
    """The regions of a shortest-hop path that does the task when the facts in ``fixed`` have
    their values and the others allow every passage they may allow; None when there is none."""
    q0 = dfa.step(dfa.initial, world.labels(world.start))
    start = (world.start, q0)
    parent: dict = {start: None}
    queue = deque([start])
    while queue:
        x, q = queue.popleft()
        if q in dfa.accepting:
            path, node = [], (x, q)
            while node is not None:
                path.append(node[0])
                node = parent[node]
            return path[::-1]
        for e in world.out_edges[x]:
            gate = world.gates.get(e)
            if gate is not None and gate[0] in fixed and fixed[gate[0]] not in gate[1]:
                continue
            if gate is not None and not gate[1]:
                continue
            node = (e.target, dfa.step(q, world.labels(e.target)))
            if node not in parent:
                parent[node] = (x, q)
                queue.append(node)
    return None


def _patterns_crossed(world: World, path: list[str]) -> list[int]:
    """The pattern facts gating the path's steps, in the order the path crosses them."""
    crossed = []
    for a, b in zip(path, path[1:]):
        f = world.fact_index.get(a)
        if f is not None and world.facts[f].kind == "pattern" and f not in crossed:
            crossed.append(f)
    return crossed


def _options(world: World, f: int) -> tuple[frozenset[str], ...]:
    """The successor sets of pattern fact ``f``, in value order."""
    return next(p.options for p in world.patterns if p.region == world.facts[f].name)


def _describe(world: World, fixed: Assignment) -> str:
    parts = [f"{world.facts[f].name} is {world.facts[f].domain[v]}" for f, v in sorted(fixed.items())]
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def run_ending(world: World, dfa: TaskAutomaton, path: tuple[str, ...],
               actual: tuple[int, ...], stopped: bool = False) -> str:
    """How a run that did not do the task ended, from its path in the world ``actual``:
    ``stopped`` knowing the task impossible, stuck (the strategy has no move) or back at a
    vertex it was at, and what it knew."""
    q = dfa.step(dfa.initial, world.labels(world.start))
    k = next(world.reveal_in(world.no_knowledge, world.start, actual))
    vertices = [(world.start, q, k)]
    for region in path[1:]:
        q = dfa.step(q, world.labels(region))
        k = next(world.reveal_in(k, region, actual))
        vertices.append((region, q, k))
    if stopped:
        return stop_ending(world, path[-1], k)
    return f"{ending(world, path[-1], k, vertices[-1] in vertices[:-1])}: the task is not done"


def stop_ending(world: World, region: str, knowledge: Knowledge) -> str:
    """Where a run of a task where possible stopped, knowing it impossible."""
    return (f"stopped in {region} {_knowing(world, knowledge)}: the task cannot be done in "
            "any environment that agrees with what the robot has seen")


def _knowing(world: World, knowledge: Knowledge) -> str:
    known = ", ".join(f"{a} {b}" for a, b in world.describe(knowledge).items())
    return f"knowing {known}" if known else "knowing nothing hidden"


def ending(world: World, region: str, knowledge: Knowledge, looped: bool) -> str:
    """Where a strategy that does not do the task leaves the robot, and what it knows there."""
    knowing = _knowing(world, knowledge)
    if looped:
        return f"the strategy goes round a loop back to {region} {knowing}"
    return f"the strategy is stuck in {region} {knowing}"

"""The explicit reference engine: every method on the reachable arena, in plain Python.

It is the ground truth the symbolic engine is tested against and works end to end on small
worlds; its cost grows with the number of knowledge sets, so it is not meant to scale.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Optional

from symreg.engines.base import Capabilities, Limits, relation_by_play
from symreg.vocabulary import DEFAULT_TIE_BREAK, Method, TieBreak
from symreg.model import Spec
from symreg.reason import unwinnable_reason
from symreg.result import Evaluation, Run, Solution, Stats
from symreg.engines.explicit.arena import Arena, Vertex
from symreg.engines.explicit.evaluate import BestResponse, best_response_cost, evaluate, simulate
from symreg.engines.explicit.methods import exact, optimistic, worst_case
from symreg.engines.explicit.paper import algorithm1


class TableStrategy:
    """A positional strategy as a table vertex -> next region (None: stop)."""

    encoding = None  # a table, not a BDD: ``relation`` encodes it on demand
    rule = None

    def __init__(self, table: dict[Vertex, Optional[str]], world, automaton):
        self.table, self.world, self.automaton = table, world, automaton

    def choose(self, v: Vertex) -> Optional[str]:
        return self.table.get(v)

    def relation(self, enc):
        return relation_by_play(self, self.world, self.automaton, enc)


class ExplicitEngine:
    name = "explicit"
    capabilities = Capabilities()

    def __init__(self, spec: Spec):
        start = time.perf_counter()
        self.spec, self.world = spec, spec.world
        self.arena = Arena(spec.world, spec.automaton)
        self.best = BestResponse(self.arena)
        self.build_seconds = time.perf_counter() - start

    @property
    def winnable(self) -> bool:
        return all(v in self.arena.winning for v in self.arena.initial)

    def solve(self, method: Method, tie_break: Optional[TieBreak] = None,
              limits: Optional[Limits] = None) -> Solution:
        """(``limits`` aside: it solves to the end, ``capabilities.anytime`` is False.)"""
        tie_break = DEFAULT_TIE_BREAK.get(method) if tie_break is None else tie_break
        start = time.perf_counter()
        stats = Stats(arena_vertices=len(self.arena.moves))
        claimed = None
        if not self.winnable:
            return Solution(world=self.world.name, method=method, engine=self.name,
                            tie_break=tie_break, winnable=False, reason=self.unwinnable_reason(),
                            seconds=time.perf_counter() - start + self.build_seconds, stats=stats)
        if method == "exact":
            table = exact(self.arena, self.best, tie_break)
        elif method == "worst-case":
            table = worst_case(self.arena, tie_break)
        elif method == "optimistic":
            table = optimistic(self.arena)
        else:  # paper
            result = algorithm1(self.arena)
            table, claimed = result.table, result.claimed_regret
            stats = replace(stats, iterations=result.iterations, converged=result.converged)
        strategy = TableStrategy(table, self.world, self.spec.automaton)
        evaluation = evaluate(self.arena, self.best, strategy.choose)
        seconds = time.perf_counter() - start + self.build_seconds
        stats = replace(stats, phases={"arena": self.build_seconds,
                                       "solve": seconds - self.build_seconds})
        return Solution(world=self.world.name, method=method, engine=self.name,
                        winnable=True, tie_break=tie_break, evaluation=evaluation,
                        strategy=strategy, claimed_regret=claimed, seconds=seconds, stats=stats)

    def alternative(self, solution: Solution) -> Solution:
        return self.solve("worst-case", "worst-case")

    def evaluate(self, strategy) -> Evaluation:
        return evaluate(self.arena, self.best, strategy.choose)

    def run(self, strategy, actual: tuple[int, ...], name: str = "") -> Run:
        return simulate(self.arena, strategy.choose, actual, name)

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        return best_response_cost(self.arena, actual)

    def unwinnable_reason(self) -> str:
        return unwinnable_reason(self.world, self.spec.automaton)

"""The search engine: exact minimum regret by a bounded AND-OR search over knowledge states.

For every world: in door worlds winning is monotone and B(K) a single-world distance (Fact 3);
with successor patterns B(K) is a shortest path in one completion of K where the winning-move
restriction cannot bind, and otherwise the winning region comes from the symbolic attractor
(``winning.py``). Its work follows the strategy it proves, not the number of
knowledge sets: per knowledge, fixed-world distances give a lower and an upper bound on the
regret-to-go (``rows.py``, ``bounds.py``), null-window tests with memoised bounds close the gap
(``game.py``), and the strategy is evaluated exactly (``evaluate.py``, ``bounded.py``).
Methods ``exact`` and ``worst-case`` are solved so, their ties broken among the attaining moves
where that is affordable (``tiebreak.py``); ``optimistic`` is the free-space planner's plan per
knowledge. ``paper`` (Algorithm 1 needs every value layer), a task where possible where a move
cannot be undone and a tie-break over zero-cost passages are not its to solve
(``capabilities``): the pipeline gives them to the symbolic engine, as it does a world this
engine hands back (``Delegated``) after a first try past its budget.
"""

from __future__ import annotations

import resource
import sys
import time
from dataclasses import replace
from typing import Callable, Optional

from symreg.engines.base import Capabilities, Delegated, EngineOptions, Limits
from symreg.engines.explicit.methods import free_space
from symreg.engines.symbolic import SymbolicEngine
from symreg.errors import ResourceLimit
from symreg.model import Spec
from symreg.play import run
from symreg.reason import unwinnable_reason
from symreg.result import Run, Solution, Stats
from symreg.vocabulary import DEFAULT_TIE_BREAK, METHODS, Method
from symreg.engines.search.arena import Key, build
from symreg.engines.search.bounded import bounded_evaluation
from symreg.engines.search.answers import Answers
from symreg.engines.search.evaluate import EVALUATION_BUDGET, Plays, visit
from symreg.engines.search.records import Chosen, Evaluated, Searched
from symreg.engines.search.game import Game, OverBudget, Stopped
from symreg.engines.search.rows import INF
from symreg.engines.search.strategy import SearchStrategy
from symreg.engines.search.tiebreak import TieBreak


PLAN_BUDGET = 50_000
"""The same for the free-space plan, whose new knowledges each cost a whole plan (a distance
over the product graph in Python): past it the symbolic evaluation is the faster
(docs/bench/decisions.md)."""

TIE_BREAK_ALLOWANCE = 20_000
"""Tests and vertices the tie-break may always spend, where half the search's is less
(docs/bench/decisions.md, "The tie-break's allowance")."""

SEARCH_SHARE = 0.8
"""The share of an anytime solve's seconds the search may take: the rest is for valuing the
strategy it proved (``_anytime``)."""

MEMORY_SHARE = 0.8
"""The share of ``max_memory`` an anytime search may hold: past it the search stops as at its
time limit, and the rest is for its answer (the strategy's table, its expected cost, a file)."""

PLANNER_ALLOWANCE = 2_000
"""Tests the worst-case method's strategy may always cost (its search and its tie-break), where
a quarter of the exact search's is less (docs/bench/decisions.md, "The worst-case method's
strategy, certified")."""


class SearchEngine(Answers):
    name = "search"
    capabilities = Capabilities(methods=tuple(m for m in METHODS if m != "paper"),
                                where_possible="reversible", zero_cost_tie_break=False,
                                anytime=True)

    def __init__(self, spec: Spec, options: EngineOptions = EngineOptions(), *,
                 symbolic: Optional[Callable[[], SymbolicEngine]] = None):
        """``options.budget``: a first try of at most that many tests and a vertex-by-vertex
        evaluation, after which the world is handed back (``Delegated``). ``symbolic``: the
        pipeline's symbolic engine, built on first use, to value a strategy too large to value
        vertex by vertex (without it, that world is handed back too)."""
        t0 = time.perf_counter()
        self.budget, self.symbolic = options.budget, symbolic
        self.spec, self.world, self.dfa = spec, spec.world, spec.automaton
        self.progress, self.max_memory = options.progress, options.max_memory
        with self.progress.phase("bounds"):
            self.arena = arena = build(self.world, self.dfa, options.backend, self.max_memory)
            self.roots = arena.roots()
            region = arena.best.region
            if region is not None:
                self._winnable = all(v in region for v in self.roots)
            else:
                self._winnable = self.world.where_possible or all(    # monotone winning
                    arena.dist.pessimistic(opened, s) < INF for s, _, opened in self.roots)
        self.phases = {"bounds": time.perf_counter() - t0}

    def _check_memory(self) -> None:
        """--max-memory for pure Python: the peak resident size, read every thousand tests."""
        if self.max_memory is None:
            return
        if _peak() > self.max_memory:
            raise ResourceLimit(f"the search reached the memory limit of "
                                f"{self.max_memory // 2**20} MiB; raise --max-memory or try a "
                                "smaller world")

    @property
    def winnable(self) -> bool:
        return self._winnable

    # ----- methods ---------------------------------------------------------------------------
    def solve(self, method: Method, tie_break: Optional[str] = None,
              limits: Optional[Limits] = None) -> Solution:
        """The search's solution; where it hands the world back (``Delegated``), the error
        carries the seconds it spent (the bounds, and the search where ``searched``). With
        ``limits``, the exact method may stop early (``_anytime``)."""
        tie_break = DEFAULT_TIE_BREAK.get(method) if tie_break is None else tie_break
        refused = self.capabilities.refuses(self.world, method, tie_break)
        if refused:     # the pipeline does not ask; a caller that does is told
            raise Delegated(refused)
        start = time.perf_counter()
        try:
            return self._solve(method, tie_break, start,
                               limits=limits if method == "exact" else None)
        except Delegated as delegated:
            delegated.seconds = sum(self.phases.values()) + (
                time.perf_counter() - start if delegated.searched else 0.0)
            raise

    def alternative(self, solution: Solution) -> Optional[Solution]:
        """The worst-case method's solution under the worst-case tie-break, within a quarter
        of the exact search's tests (or ``PLANNER_ALLOWANCE``): past it, where its ties stay
        unbroken, or where its value is not below ``solution``'s worst case (its tie-break and
        evaluation are then not worth it), None (``pipeline.certify``)."""
        budget, self.budget = self.budget, max(PLANNER_ALLOWANCE, solution.stats["tests"] // 4)
        try:
            planner = self._solve("worst-case", "worst-case", time.perf_counter(),
                                  below=solution.evaluation.worst_case_cost)
        except Delegated:
            return None
        finally:
            self.budget = budget
        return planner if planner is not None and planner.tie_break == "worst-case" else None

    def _solve(self, method: Method, tie_break: Optional[str], start: float,
               below: float = INF, limits: Optional[Limits] = None) -> Optional[Solution]:
        """The search's solution, or Delegated where another engine is to solve it; None
        where the method's value is not ``below`` (the rest is not worth it)."""
        if not self._winnable:
            return Solution(world=self.world.name, method=method, engine=self.name,
                            tie_break=tie_break, winnable=False, reason=self.unwinnable_reason(),
                            seconds=sum(self.phases.values()), stats=self._stats())
        limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(limit, 200_000))
        try:
            searched = None if method == "optimistic" else self._search(method, limits, start)
            if searched is not None and searched.value >= below:
                return None
            if searched is not None and searched.value < searched.upper:
                return self._anytime(searched, start, limits)   # stopped before they met
            t0 = time.perf_counter()
            chosen = self._choose(searched, tie_break)
            t1 = time.perf_counter()
            with self.progress.phase("exact evaluation"):
                evaluated = self._evaluate(searched, chosen)
        except OverBudget:      # only a first try has a budget that is not caught below
            raise Delegated(f"the first try ran past its budget of {self.budget} tests or its "
                            "vertex-by-vertex evaluation", searched=True) from None
        finally:
            sys.setrecursionlimit(limit)
        t2 = time.perf_counter()
        evaluation = evaluated.evaluation
        if method == "exact" and evaluation.regret != searched.value:
            raise AssertionError(f"search value {searched.value} but strategy regret "
                                 f"{evaluation.regret}")
        if chosen.score is not None and chosen.score != (
                evaluation.worst_case_cost if tie_break == "worst-case"
                else evaluation.best_case_cost):
            raise AssertionError(f"tie-break score {chosen.score} but the strategy's "
                                 f"{tie_break} cost differs")
        phases = dict(self.phases, synthesis=t0 - start, evaluation=t2 - t1)
        if searched is not None and tie_break != "none":
            phases["tie_break"] = t1 - t0
        return Solution(world=self.world.name, method=method, engine=self.name, winnable=True,
                        tie_break="none" if chosen.unbroken else tie_break,
                        evaluation=evaluation, strategy=evaluated.strategy,
                        expected=self._expected(evaluated.plays),
                        seconds=sum(phases.values()),
                        stats=self._stats(searched, chosen, evaluated.way, phases))

    def _search(self, method: Method, limits: Optional[Limits] = None,
                start: float = 0.0) -> Searched:
        """The regret game (exact) or the cost game (worst-case) solved from the start, or
        within ``limits`` (its seconds counted from before the bounds were built)."""
        progress = self.progress

        def checkpoint() -> None:   # every thousand tests: the memory limit, the test count
            self._check_memory()
            progress.tests(game.tests)
        game = Game(self.arena, "regret" if method == "exact" else "cost", checkpoint,
                    self.budget)
        gap = None
        if limits is not None:
            gap, game.test_limit, game.explore = limits.gap, limits.tests, self.arena.rule
            game.stop = self._stop(limits, start)
        thresholds = []

        def narrowed(lo: Optional[float] = None, hi: Optional[float] = None) -> None:
            if lo is not None:
                thresholds.append(lo)
            progress.narrow(lo, hi)
        bounds = [game.bounds(v) for v in self.roots]   # the value lies between them
        with progress.phase(f"{method} strategy: tests between the bounds", unit="tests",
                            bracket=(max(lo for lo, _ in bounds), max(hi for _, hi in bounds))):
            value = game.value(self.roots, progress=narrowed, gap=gap)
        upper = value if limits is None else game.root_upper(self.roots)
        return Searched(game, value, game.tests, len(thresholds) + 1, len(game.lo), upper)

    def _stop(self, limits: Limits, start: float) -> Optional[Callable[[], Optional[str]]]:
        """Why an anytime search stops now, if it does: ``SEARCH_SHARE`` of its time limit is
        over, or the process's peak resident size is past ``MEMORY_SHARE`` of ``max_memory``
        (short of memory, it still has its best strategy and its proven bound; ``_check_memory``
        would end the solve at the limit itself). None: neither limit is set."""
        end = self._end(limits, start, SEARCH_SHARE)
        room = None if self.max_memory is None else MEMORY_SHARE * self.max_memory
        if end is None and room is None:
            return None

        def stop() -> Optional[str]:
            if end is not None and time.perf_counter() > end:
                return "time limit"
            if room is not None and _peak() > room:
                return "memory limit"
            return None
        return stop

    def _choose(self, searched: Optional[Searched], tie_break: Optional[str]) -> Chosen:
        """The free-space plan (no search), the search's own strategy, or the tie-broken one."""
        if searched is None:
            return Chosen(self._free_space_plan(), None)
        game = searched.game
        if tie_break == "none":
            return Chosen(game.choose, game.move)
        return self._tie_break(searched, tie_break)

    def _tie_break(self, searched: Searched, order: str) -> Chosen:
        """The tie-broken strategy (``tiebreak.py``), or the search's own where the tie-break
        would cost more than half what the search did, in tests and in vertices, or
        ``TIE_BREAK_ALLOWANCE`` where that is more. Where the search's own strategy visits more
        than twice those vertices (facts seen on the way multiply them), so does the part of
        the arena where moves attain the value: ties stay unbroken, and the bounded evaluation
        values it. Its vertices are found first and valued only if the tie-break gives up
        (docs/bench/decisions.md, "The tie-break's allowance"). The tie-broken strategy is
        returned unless the search's own, of least regret too, has a smaller score."""
        game = searched.game
        tests = vertices = max(TIE_BREAK_ALLOWANCE, game.tests // 2)
        moves = dict(game.move)     # the search's own strategy (the tie-break adds moves)
        visits = min(2 * vertices, EVALUATION_BUDGET // self.arena.graph.states)
        own = visit(self.arena, game.choose, self.roots, visits)
        if own is None:
            if self.budget is not None:
                raise OverBudget
            return Chosen(game.choose, game.move, unbroken=(
                "the search's strategy visits too many knowledge states to compare strategies "
                "on them; --engine symbolic breaks ties"))
        tie, budget = TieBreak(game, order, vertices), game.budget
        game.budget = game.tests + tests if budget is None else budget
        try:
            with self.progress.phase(f"tie-break: least {order} cost"):
                score = tie.solve(self.roots)
        except OverBudget:
            if self.budget is not None:
                raise
            return Chosen(lambda key: game.choose(key, moves), moves, unbroken=(
                f"the moves attaining the value need more than {tests} tests or {vertices} "
                "vertices to compare; --engine symbolic breaks ties"),
                plays=own)
        except Stopped as stopped:      # an anytime solve's limit, after its value was proven
            return Chosen(lambda key: game.choose(key, moves), moves,
                          unbroken=f"the tie-break was stopped at the {stopped.reason}",
                          plays=own)
        finally:
            game.budget = budget
        best = Chosen(tie.choose, {**game.move, **tie.choice}, score=score)
        if isinstance(own, Plays):      # the search's own strategy, if cheaper still
            worst, least = own.costs()
            cost = worst if order == "worst-case" else least
            if cost < best.score:
                best = Chosen(lambda key: game.choose(key, moves), moves, score=cost, plays=own)
        return best

    def _evaluate(self, searched: Optional[Searched], chosen: Chosen) -> Evaluated:
        """The strategy and its exact evaluation: vertex by vertex within the budget, else by
        the bounded searches over its plays, else on BDDs. A tie-broken strategy is valued
        vertex by vertex without a budget: it visits only vertices its recursion scored,
        within that recursion's budget, and the other two ways value the search's own
        strategy. Where ties stay unbroken ``_tie_break`` tried the first way already, within
        its own budget: where the bounded searches cannot value the strategy (the task owed
        where possible, or the cost game), it is tried again within the evaluation's."""
        budget = (PLAN_BUDGET if searched is None else EVALUATION_BUDGET) // self.arena.graph.states
        bounded = searched is not None and not searched.game.cost_game \
            and not self.world.where_possible     # (pending doors may stop)
        plays = chosen.plays
        if plays is None and (chosen.unbroken is None or not bounded):
            plays = visit(self.arena, chosen.choose, self.roots,
                          INF if chosen.score is not None else budget)
        strategy = SearchStrategy(self.arena, chosen.choose, chosen.table)
        if isinstance(plays, Plays):
            return Evaluated(strategy, plays.evaluation(), "search", plays)
        if plays is not None:       # where the strategy fails
            return Evaluated(strategy, plays, "search")
        if self.budget is not None:
            raise OverBudget
        if searched is None:
            raise Delegated("the free-space plan visits too many knowledge states to evaluate "
                            "them one by one", searched=True)
        game = searched.game
        if bounded:
            evaluation = bounded_evaluation(game, self.roots, searched.value, budget)
            if evaluation is not None:
                return Evaluated(strategy, evaluation, "bounded")
        if not self.arena.atoms.monotone or self.symbolic is None:
            # (the symbolic sure-edge plan lacks passages ours has)
            raise Delegated("the strategy visits too many knowledge states to evaluate them "
                            "one by one", searched=True)
        sym = self.symbolic()
        nq, atoms = self.arena.graph.nq, self.arena.atoms
        strategy = sym.table_strategy((*divmod(key[0], nq), atoms.knowledge(*key[1:]), t)
                                      for key, t in sorted(game.move.items()))
        return Evaluated(strategy, sym.evaluate(strategy), "symbolic")

    def _free_space_plan(self):
        """The optimistic method: the explicit engine's canonical plan in T_opt(K), per K
        (``explicit.methods.free_space``)."""
        world, g, atoms = self.world, self.arena.graph, self.arena.atoms
        plan = free_space(world, self.dfa)

        def choose(key: Key) -> int:
            x, q = divmod(key[0], g.nq)
            if q in g.accepting:
                return -1
            target = plan((world.region_names[x], q, atoms.knowledge(*key[1:])))
            return -1 if target is None else world.region_index[target]
        return choose

    def _stats(self, searched: Optional[Searched] = None, chosen: Optional[Chosen] = None,
               way: Optional[str] = None, phases: Optional[dict] = None) -> Stats:
        """The solution's statistics (docs/usage.md), built once from the results."""
        best = self.arena.best
        stats = Stats(b_method="winning-paths" if best.binding else "fact3"
                      if self.arena.atoms.monotone else "completion-paths", bdd_nodes=None,
                      backend=None, path_searches=self.arena.dist.searches)
        if searched is not None:
            stats = replace(stats, tests=searched.tests, thresholds=searched.thresholds,
                            vertices=searched.vertices)
        if chosen is not None and chosen.unbroken is not None:
            stats = replace(stats, ties_unbroken=chosen.unbroken)
        if way is not None:
            stats = replace(stats, evaluation=way)
        if phases is not None:
            stats = replace(stats, phases=phases)
        return stats

    # ----- execution in one world ---------------------------------------------------------
    def run(self, strategy, actual: tuple[int, ...], name: str = "") -> Run:
        return run(self.world, self.dfa, strategy.choose, actual, name,
                   self.best_response_cost(actual))

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        if not self._winnable:
            return None
        known, opened = self.arena.atoms.masks(actual)
        if self.arena.best.hopeless(known & ~opened):
            return 0            # the task is impossible in this world
        return int(self.arena.best.cost(known & ~opened))

    def unwinnable_reason(self) -> str:
        return unwinnable_reason(self.world, self.dfa)


def _peak() -> int:
    """The process's peak resident size in bytes (Linux counts ``ru_maxrss`` in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024

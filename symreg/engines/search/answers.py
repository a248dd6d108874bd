"""What the search engine answers besides its exact solve: the anytime answer of a search
stopped at its limits (docs/design.md, "Anytime answers: certified regret and a proven lower
bound"), the exact evaluation of any strategy, and the expected cost on the vertices an
evaluation found. A mixin of ``SearchEngine``, whose state it reads."""

from __future__ import annotations

import time
from typing import Optional

from symreg.engines.base import Limits
from symreg.engines.search.arena import Key
from symreg.engines.search.evaluate import EVALUATION_BUDGET, Plays, visit
from symreg.engines.search.records import Chosen, Searched
from symreg.engines.search.rows import INF
from symreg.engines.search.strategy import SearchStrategy
from symreg.pipeline import expected
from symreg.result import Certificate, Evaluation, ExpectedCost, Solution

EVALUATION_SHARE = 0.9
"""The share of an anytime solve's seconds by which the exact evaluation of its strategy ends
(the search ends at ``SEARCH_SHARE``): the rest is for its expected cost, estimated where its
plays are too many to walk (``expected.estimate``)."""


class Answers:
    """The answers above, for ``SearchEngine`` (its arena, roots, world, phases, progress)."""

    def _end(self, limits: Limits, start: float, share: float) -> Optional[float]:
        """When ``share`` of an anytime solve's seconds (counted from before the bounds were
        built) is over, or None without a time limit."""
        if limits.seconds is None:
            return None
        return start - sum(self.phases.values()) + share * limits.seconds

    def _anytime(self, searched: Searched, start: float, limits: Limits) -> Solution:
        """The answer of a search stopped before its bounds met: the strategy its proofs make
        (``Game.choose``: its regret is at most the roots' proven bound), valued exactly where
        there is time, and what is proven of it (``Certificate``)."""
        game, lower, upper = searched.game, searched.value, searched.upper
        t0 = time.perf_counter()
        chosen, evaluation, plays, way = None, None, None, "bound"
        if upper < INF:
            if game.explore is None:
                chosen = Chosen(game.choose, game.move)
            else:       # a table near the start, the rule after it: a file can hold it
                table = game.table(self.roots)
                chosen = Chosen(lambda key: game.choose(key, table), table)
                alone = self._rule_alone(game.explore)
                if alone < upper:   # the rule from the start is the better incumbent
                    upper, chosen = alone, Chosen(lambda key: game.choose(key, {}), {})
            deadline = self._end(limits, start, EVALUATION_SHARE)
            if game.stopped != "memory limit":  # (else its plays would take what is left)
                with self.progress.phase("exact evaluation"):
                    plays = visit(self.arena, chosen.choose, self.roots,
                                  EVALUATION_BUDGET // self.arena.graph.states, deadline)
                    if isinstance(plays, Plays):
                        evaluation = plays.evaluation(deadline)
            if evaluation is None:
                evaluation, plays = Evaluation(True, int(upper), None, None, None), None
            else:
                way = "search"
        t1 = time.perf_counter()
        phases = dict(self.phases, synthesis=t0 - start, evaluation=t1 - t0)
        stats = self._stats(searched, chosen, way, phases)
        if evaluation is None:
            return Solution(world=self.world.name, method="exact", engine=self.name,
                            winnable=True, tie_break="none", seconds=sum(phases.values()),
                            reason="no strategy was proven within the limits", stats=stats,
                            certificate=Certificate(int(lower), None, game.stopped))
        if not lower <= evaluation.regret <= upper:
            raise AssertionError(f"the stopped search's bounds [{lower}, {upper}] "
                                 f"but its strategy's regret {evaluation.regret}")
        certificate = Certificate(int(lower), evaluation.regret, game.stopped, way != "bound")
        return Solution(world=self.world.name, method="exact", engine=self.name, winnable=True,
                        tie_break="none", evaluation=evaluation,
                        strategy=SearchStrategy(self.arena, chosen.choose, chosen.table,
                                                game.explore),
                        expected=self._expected(plays), seconds=sum(phases.values()),
                        stats=stats, certificate=certificate)

    def _rule_alone(self, rule) -> float:
        """The regret the exploration rule alone has at most from the roots (``bound_alone``:
        tighter than the inductive bound the search proves against, but only for the rule
        from the start to the end); 0 at a hopeless root, where it stops."""
        nq, hopeless = self.arena.graph.nq, self.arena.best.hopeless
        return max(0 if hopeless(known & ~opened) else
                   rule.bound_alone(*divmod(s, nq), known, opened)
                   for s, known, opened in self.roots)

    def _expected(self, plays: Optional[Plays]) -> Optional[ExpectedCost]:
        """The expected cost on the vertices the evaluation found, where the world has one and
        they were found: the walk over named vertices (``expected.py``, for every engine)
        would find them again, slower."""
        world = self.world
        if plays is None or not expected.applies(world) or expected.unknown_chance(world):
            return None
        start = time.perf_counter()
        value = plays.expected([d.p_closed for d in world.doors])
        return ExpectedCost(value, None, time.perf_counter() - start)

    def evaluate(self, strategy) -> Optional[Evaluation]:
        """Any strategy over the vertices it visits, each once, within the evaluation's
        budget (None past it)."""
        world, atoms, nq = self.world, self.arena.atoms, self.arena.graph.nq

        def choose(key: Key) -> int:
            x, q = divmod(key[0], nq)
            target = strategy.choose((world.region_names[x], q, atoms.knowledge(*key[1:])))
            return -1 if target is None else world.region_index[target]
        plays = visit(self.arena, choose, self.roots, EVALUATION_BUDGET // self.arena.graph.states)
        return plays.evaluation() if isinstance(plays, Plays) else plays


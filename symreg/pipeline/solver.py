"""The solve of one spec, in one place: the engine picked from capabilities, the method and
tie-break checked once, the engine's synthesis and evaluation, a world handed back solved by
the symbolic engine, the tie-break's certification and the expected cost, the ``Solution``.

Engines never build one another: the solver builds each (with the same ``EngineOptions``)
and gives the search, where it needs one, the symbolic engine it built.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Optional

from symreg.engines.base import Delegated, Engine, EngineOptions, Limits
from symreg.errors import SymregError
from symreg.model import Spec
from symreg.pipeline import expected
from symreg.pipeline.certify import least_worst_case
from symreg.pipeline.checks import check_limits, check_method, check_tie_break
from symreg.pipeline.pick import Name, Pick, for_method, pick
from symreg.result import Certificate, Evaluation, ExpectedCost, Run, Solution
from symreg.vocabulary import Strategy


class Solver:
    """Solves ``spec`` with the engine ``engine`` names (``pick.ENGINES``) under ``options``:
    what ``make_engine`` returns, and what ``solve``, ``simulate`` and ``compare`` run."""

    def __init__(self, spec: Spec, engine: str = "auto",
                 options: EngineOptions = EngineOptions()):
        self.spec, self.options = spec, options
        self.picked = pick(spec, engine)
        self._built: dict[str, Engine] = {}

    @property
    def world(self):
        return self.spec.world

    @property
    def name(self) -> str:
        """The engine that solves every method it can (for auto, the search or the layers)."""
        return self.picked.engine

    @property
    def engine(self) -> Engine:
        return self.built(self.picked.engine)

    def built(self, name: Name) -> Engine:
        """The engine ``name``, built once, with this solver's options."""
        if name not in self._built:
            self._built[name] = self._build(name)
        return self._built[name]

    def _build(self, name: Name) -> Engine:
        spec, options = self.spec, self.options
        if name == "explicit":
            from symreg.engines.explicit import ExplicitEngine
            return ExplicitEngine(spec)
        if name == "symbolic":
            from symreg.engines.symbolic import SymbolicEngine
            return SymbolicEngine(spec, options)
        from symreg.engines.search import SearchEngine
        budget = self.picked.budget if options.budget is None else options.budget
        return SearchEngine(spec, replace(options, budget=budget),
                            symbolic=lambda: self.built("symbolic"))

    def solve(self, method: str = "exact", tie_break: Optional[str] = None,
              limits: Optional[Limits] = None, hand_back: bool = True) -> Solution:
        """The method's strategy, evaluated exactly, certified under the tie-break, with its
        expected cost where the world gives one. With ``limits`` (the exact method), an engine
        that can stop early may return the best strategy it proved, and every solution says
        what is proven (``Certificate``). Without ``hand_back`` a world the search hands back
        raises ``Delegated`` instead of going to the symbolic engine, whose BDD operations no
        time limit can stop (``compare --time-limit``)."""
        method = check_method(method, self.spec.world)
        tie_break = check_tie_break(method, tie_break)
        limits = check_limits(limits)
        if method != "exact":     # the gap is the least regret's
            limits = None
        chosen = self._for(method, tie_break)
        engine = self.built(chosen.engine)
        try:
            solution = engine.solve(method, tie_break, limits)
        except Delegated as delegated:
            if not hand_back:
                raise
            engine = self.built("symbolic")
            solution = _handed_back(engine.solve(method, tie_break), delegated)
        if chosen.reason:
            solution = _with_fallback(solution, chosen.reason)
        solution = least_worst_case(solution, engine.alternative)
        if limits is not None:
            solution = _certified(solution)
        return _with_expected_cost(self.spec, solution, limits)

    def _for(self, method: str, tie_break: Optional[str]) -> Pick:
        """The engine for this method: the picked one, unless its capabilities say no."""
        if self.picked.engine != "search":
            return self.picked
        from symreg.engines.search import SearchEngine
        return for_method(self.spec, self.picked, SearchEngine.capabilities, method, tie_break)

    @property
    def winnable(self) -> bool:
        return self.engine.winnable

    def evaluate(self, strategy: Strategy) -> Evaluation:
        """Any strategy's exact evaluation, by this solver's engine, or on BDDs where that
        engine would visit too many knowledge states (not a strategy with a rule: its BDD is
        only the table near the start)."""
        evaluation = self.engine.evaluate(strategy)
        if evaluation is not None:
            return evaluation
        if strategy.rule is not None:
            raise SymregError("the strategy's plays are too many to value exactly (it explores "
                              "by its rule past its table); its file's certificate bounds its "
                              "regret")
        return self.built("symbolic").evaluate(strategy)

    def run(self, strategy: Strategy, actual: tuple[int, ...], name: str = "") -> Run:
        return self.engine.run(strategy, actual, name)

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        return self.engine.best_response_cost(actual)

    def unwinnable_reason(self) -> str:
        return self.engine.unwinnable_reason()


def _certified(solution: Solution) -> Solution:
    """An anytime solve's solution with its certificate: the engine's where it stopped early,
    else the least regret, proven (``optimal``)."""
    ev = solution.evaluation
    if solution.certificate is not None or ev is None or not ev.winning:
        return solution
    return replace(solution, certificate=Certificate(ev.regret, ev.regret))


def _with_fallback(solution: Solution, reason: str) -> Solution:
    return replace(solution, stats=replace(solution.stats,
                                           fallback=f"symbolic engine: {reason}"))


def _handed_back(solution: Solution, delegated: Delegated) -> Solution:
    """The symbolic engine's solution of a world the search handed back, with the seconds
    the search spent before (``search_first_try``)."""
    solution = _with_fallback(solution, delegated.reason)
    if not delegated.seconds:
        return solution
    return replace(solution, seconds=solution.seconds + delegated.seconds,
                   stats=solution.stats.with_phase("search_first_try", delegated.seconds))


def _with_expected_cost(spec: Spec, solution: Solution, limits: Optional[Limits]) -> Solution:
    """The solution with its strategy's expected cost where the world's doors have
    probabilities (``expected.py``), within a share of the solve's time (under a time limit,
    within what is left of it); the search gives its own where its evaluation found the
    strategy's vertices."""
    if solution.expected is not None or solution.strategy is None \
            or not expected.applies(spec.world):
        return solution
    if not solution.evaluation.winning:
        return replace(solution, expected=ExpectedCost(
            None, "the strategy does not guarantee the task"))
    if limits is not None and limits.seconds is not None:
        seconds, floor = max(0.0, limits.seconds - solution.seconds), 0
    else:
        seconds, floor = expected.SHARE * solution.seconds, expected.FLOOR
    if solution.certificate is not None and solution.certificate.stopped == "memory limit":
        # short of memory: a walk over the strategy's plays would take what is left
        return replace(solution, expected=expected.estimate(
            spec.world, spec.automaton, solution.strategy.choose, seconds))
    return replace(solution, expected=expected.expected_cost(
        spec.world, spec.automaton, solution.strategy, seconds, floor))

"""What every engine and every strategy offers: the one interface the rest of symreg uses.

Engines: ``explicit`` (the reference, plain dicts over the reachable arena), ``symbolic``
(value layers on BDDs) and ``search`` (a bounded AND-OR search over knowledge states); ``auto``
picks one of the last two per world (``auto.py``). A strategy is positional: it maps an
agent vertex (x, q, K) -- region name, task stage, knowledge tuple -- to the next region, or to
None (stop). Every strategy can be written as a BDD relation S(x, q, K, x') over an
``Encoding``, which is what strategy files, exports and controllers need.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import TYPE_CHECKING, Callable, Optional, Protocol, runtime_checkable

from symreg.vocabulary import METHODS, TIE_BREAKS, TIED_METHODS, Method, Strategy, TieBreak

if TYPE_CHECKING:
    from symreg.bdd.encoding import Encoding
    from symreg.result import Run, Solution


@runtime_checkable
class Engine(Protocol):
    """Implemented by ``explicit.ExplicitEngine``, ``symbolic.SymbolicEngine`` and
    ``search.SearchEngine``."""

    name: str

    @property
    def winnable(self) -> bool:
        """Whether some strategy guarantees the task in every world."""

    def solve(self, method: Method, tie_break: Optional[TieBreak] = None) -> "Solution":
        """A strategy of ``method`` and its exact evaluation (no strategy when not winnable);
        ``tie_break`` as ``check_tie_break`` reads it."""

    def run(self, strategy: Strategy, actual: tuple[int, ...], name: str = "") -> "Run":
        """``strategy`` played in the world whose fact values are ``actual``."""

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        """B of complete knowledge: the best winning strategy's cost in this very world."""

    def unwinnable_reason(self) -> str:
        """Why no strategy guarantees the task (only asked when not ``winnable``)."""


def check_method(method: str, world=None) -> Method:
    """``method`` itself, refused when unknown or when ``world``'s task cannot have it."""
    from symreg.errors import SymregError
    if method not in METHODS:
        raise SymregError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    if method == "paper" and world is not None and world.where_possible:
        raise SymregError("the paper's Algorithm 1 has no way to stop where the task is "
                          "impossible, so it cannot solve a task where possible; use exact, "
                          "worst-case or optimistic")
    return method  # type: ignore[return-value]


def check_tie_break(method: str, tie_break: Optional[str]) -> Optional[TieBreak]:
    """The tie-break ``method`` uses: ``tie_break``, by default (None) "worst-case" for the
    methods with a value function (``TIED_METHODS``) and None (not applicable) for the
    others, which refuse one given explicitly (except "none")."""
    from symreg.errors import SymregError
    if tie_break is not None and tie_break not in TIE_BREAKS:
        raise SymregError(f"unknown tie-break {tie_break!r}; choose one of "
                          f"{', '.join(TIE_BREAKS)}")
    if method in TIED_METHODS:
        return tie_break or "worst-case"
    if tie_break not in (None, "none"):
        rule = ("its own eq. (14) rule" if method == "paper"
                else "its fixed-world plan's canonical rule")
        raise SymregError(f"--tie-break {tie_break} applies to the methods "
                          f"{' and '.join(TIED_METHODS)}; {method} breaks ties by {rule}")
    return None


def least_worst_case(solution: "Solution", planner: Callable[[], Optional["Solution"]]
                     ) -> "Solution":
    """The exact method's solution under the worst-case tie-break, or the worst-case method's
    (under the same tie-break) where that has the least regret too and a smaller worst case: no
    strategy at all has a smaller worst case, and the tie-break only ranks the strategies that
    attain the value at every vertex (docs/usage.md, "Tie-break"). Every engine asks
    ``planner`` for the same canonical strategy, so they agree; it gives None where an engine
    could not find it within its budget. Its seconds count in the solve's."""
    if solution.method != "exact" or solution.tie_break != "worst-case" \
            or solution.strategy is None or not solution.evaluation.winning:
        return solution
    start = time.perf_counter()
    other = planner()
    seconds = time.perf_counter() - start
    stats = dict(solution.stats)
    stats["phases"] = dict(stats.get("phases", {}), worst_case_method=round(seconds, 4))
    own, ev = solution.evaluation, other and other.evaluation
    if ev is None or not ev.winning or ev.regret != own.regret \
            or ev.worst_case_cost >= own.worst_case_cost:
        return replace(solution, seconds=solution.seconds + seconds, stats=stats)
    stats["strategy_from"] = "worst-case"
    return replace(solution, evaluation=ev, strategy=other.strategy, expected=other.expected,
                   seconds=solution.seconds + seconds, stats=stats)


def relation_by_play(strategy: Strategy, world, dfa, enc: "Encoding"):
    """S(x, q, K, x') on exactly the vertices ``strategy`` visits from the start in some world,
    found by following it through every reveal (for strategies that are tables, not BDDs)."""
    bdd, L = enc.bdd, enc.layout
    q0 = dfa.step(dfa.initial, world.labels(world.start))
    todo = [(world.start, q0, k) for k in world.reveal(world.no_knowledge, world.start)]
    seen, s = set(todo), bdd.false
    while todo:
        v = todo.pop()
        if v[1] in dfa.accepting:
            continue
        target = strategy.choose(v)
        if target is None or not any(e.target == target and world.exists(e, v[2])
                                     for e in world.out_edges[v[0]]):
            continue
        s |= bdd.cube(L.move(world.region_index[v[0]], v[1], v[2], world.region_index[target]))
        q2 = dfa.step(v[1], world.labels(target))
        for k in world.reveal(v[2], target):
            u = (target, q2, k)
            if u not in seen:
                seen.add(u)
                todo.append(u)
    return s

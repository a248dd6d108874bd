"""The tie-break's certification: the least worst case among the least-regret strategies.

Every engine ranks only the strategies that attain the value at every vertex. The worst-case
method's strategy (under the same tie-break) may have the least regret too and a smaller worst
case: then no strategy at all has a smaller one, and the solution takes it (docs/usage.md,
"Tie-break"). Done once, here, for every engine: each gives the same canonical strategy
(``Engine.alternative``), so they agree.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Callable, Optional

from symreg.result import Solution


def least_worst_case(solution: Solution,
                     alternative: Callable[[Solution], Optional[Solution]]) -> Solution:
    """The exact method's solution under the worst-case tie-break, or ``alternative``'s where
    that has the least regret too and a smaller worst case; its seconds count in the solve's.
    Other methods and tie-breaks pass unchanged."""
    if solution.method != "exact" or solution.tie_break != "worst-case" \
            or solution.strategy is None or not solution.evaluation.winning:
        return solution
    start = time.perf_counter()
    other = alternative(solution)
    seconds = time.perf_counter() - start
    stats = solution.stats.with_phase("worst_case_method", seconds)
    own, ev = solution.evaluation, other and other.evaluation
    if ev is None or not ev.winning or ev.regret != own.regret \
            or ev.worst_case_cost >= own.worst_case_cost:
        return replace(solution, seconds=solution.seconds + seconds, stats=stats)
    return replace(solution, evaluation=ev, strategy=other.strategy, expected=other.expected,
                   seconds=solution.seconds + seconds,
                   stats=replace(stats, strategy_from="worst-case"))

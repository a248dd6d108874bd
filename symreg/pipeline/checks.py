"""The method, tie-break and limits a solve is asked for, checked once, before any work."""

from __future__ import annotations

from typing import Optional

from symreg.engines.base import Limits
from symreg.errors import SymregError
from symreg.vocabulary import DEFAULT_TIE_BREAK, METHODS, TIE_BREAKS, TIED_METHODS, Method, TieBreak


def check_method(method: str, world=None) -> Method:
    """``method`` itself, refused when unknown or when ``world``'s task cannot have it."""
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
    if tie_break is not None and tie_break not in TIE_BREAKS:
        raise SymregError(f"unknown tie-break {tie_break!r}; choose one of "
                          f"{', '.join(TIE_BREAKS)}")
    if method in TIED_METHODS:
        return tie_break or DEFAULT_TIE_BREAK[method]
    if tie_break not in (None, "none"):
        rule = ("its own eq. (14) rule" if method == "paper"
                else "its fixed-world plan's canonical rule")
        raise SymregError(f"--tie-break {tie_break} applies to the methods "
                          f"{' and '.join(TIED_METHODS)}; {method} breaks ties by {rule}")
    return None


def check_limits(limits: Optional[Limits]) -> Optional[Limits]:
    """``limits`` itself, refused where a limit cannot be met: seconds and tests positive,
    the gap a fraction in [0, 1). None, or no limit set: an exact solve."""
    if limits is None or limits == Limits():
        return None
    if limits.seconds is not None and not limits.seconds > 0:
        raise SymregError(f"the time limit must be positive, not {limits.seconds}")
    if limits.gap is not None and not 0 <= limits.gap < 1:
        raise SymregError(f"the gap is a fraction from 0 to below 1 (0.05 for 5 %), not "
                          f"{limits.gap}")
    if limits.tests is not None and limits.tests < 0:
        raise SymregError(f"the test budget must be at least 0, not {limits.tests}")
    return limits

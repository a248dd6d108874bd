"""The words every part of symreg shares: the methods, the tie-breaks, an agent vertex and what
a strategy offers. Low in the module map, so that results, engines and strategy files can all
name them without importing one another."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, Optional, Protocol, runtime_checkable

if TYPE_CHECKING:
    from symreg.bdd.encoding import Encoding

Method = Literal["exact", "paper", "worst-case", "optimistic"]
METHODS: tuple[Method, ...] = ("exact", "paper", "worst-case", "optimistic")
TieBreak = Literal["worst-case", "best-case", "none"]
TIE_BREAKS: tuple[TieBreak, ...] = ("worst-case", "best-case", "none")
TIED_METHODS: tuple[Method, ...] = ("exact", "worst-case")
"""The methods with a value function V whose attaining moves the tie-break ranges over
(docs/design.md, "Tie-break"); ``paper`` breaks ties by its own eq. (14) rule and
``optimistic`` replans a fixed-world shortest path at every knowledge, not a game value."""
DEFAULT_TIE_BREAK: dict[Method, TieBreak] = {"exact": "worst-case", "worst-case": "worst-case"}
"""The tie-break a method with a value function uses unless told (the least worst case)."""
Vertex = tuple  # (region name, task stage, Knowledge)


@runtime_checkable
class Strategy(Protocol):
    """Implemented by ``explicit.TableStrategy``, ``symbolic.SymbolicStrategy`` and
    ``search.SearchStrategy``."""

    rule: Optional[object]
    """The exploration rule (``symreg.explore.Explore``) that decides wherever ``relation`` has
    no move, or None: the relation is the whole strategy."""

    def choose(self, v: Vertex) -> Optional[str]:
        """The next region at agent vertex ``v``, or None to stop."""

    def relation(self, enc: "Encoding"):
        """The strategy as a BDD S(x, q, K, x') in ``enc``'s manager, on the vertices it visits
        from the start at least."""

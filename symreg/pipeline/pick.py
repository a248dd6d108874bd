"""Which engine solves a problem, decided from the engines' capabilities before one is built.

``auto`` runs the symbolic layers where some door is one-way (``one_way``), or where a task
owed only where possible meets a move that cannot be undone (``search.product.reversible``:
the search's bounds need every vertex winning); elsewhere the search, to the end where hidden
facts are dense (``dense``), else as a first try within ``FIRST_TRY`` tests before the layers
(the measurements: docs/bench/decisions.md, "Which engine `auto`
runs"). Per method, an engine that cannot solve it (``Capabilities``) gives way to the
symbolic engine, and the solution says why (``fallback``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Optional

from symreg.engines.base import Capabilities
from symreg.engines.search import SearchEngine
from symreg.engines.search.product import reversible
from symreg.errors import SymregError
from symreg.model import Spec, World

ENGINES = ("auto", "symbolic", "search", "explicit")
Name = Literal["symbolic", "search", "explicit"]

FIRST_TRY = 2000
"""Tests of the search's first try where hidden facts are sparse in a large map."""


def one_way(world: World) -> bool:
    """Some door is one-way: it may let the robot into a room it cannot leave, so the winning
    restriction may bind and the search's B is a search of its own, while the symbolic layers
    value every world at once (docs/bench/decisions.md, "One-way doors go to the layers")."""
    doors = {(e.source, e.target, e.door) for e in world.edges if e.door is not None}
    return any((t, s, d) not in doors for s, t, d in doors)


def dense(world: World) -> bool:
    """Where the search is the engine to run to the end (doors two-way): at least one passage
    in ten is gated by a hidden fact, or the map is small. Elsewhere the symbolic layers, which
    do not mind facts that do not matter, may win (docs/bench/decisions.md, "A first try of the
    search where doors are sparse")."""
    return 10 * len(world.gates) >= len(world.edges) or len(world.regions) <= 64


@dataclass(frozen=True)
class Pick:
    """The engine to build, for the search its first try's budget (None: none), and why the
    engine asked for gives way, where it does (it goes to the solution's ``fallback``)."""
    engine: Name
    budget: Optional[int] = None
    reason: Optional[str] = None


def pick(spec: Spec, engine: str = "auto") -> Pick:
    """The engine that solves ``spec`` for every method it can: ``engine`` as asked, or
    the one ``auto`` runs."""
    world = spec.world
    if engine not in ENGINES:
        raise SymregError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}")
    if engine != "auto":
        picked = Pick(engine)  # type: ignore[arg-type]
    elif one_way(world) or not _undoable(spec):
        return Pick("symbolic")
    else:
        picked = Pick("search", None if dense(world) else FIRST_TRY)
    if picked.engine == "search" and not _undoable(spec):
        return Pick("symbolic", reason="a task where possible in a world where a move may not "
                                       "be undone is solved by the symbolic layers")
    return picked


def _undoable(spec: Spec) -> bool:
    """Whether the search may take the task as ``spec`` owes it: its capabilities take a task
    where possible only where every move can be undone."""
    return not spec.world.where_possible or \
        SearchEngine.capabilities.where_possible == "anywhere" or \
        reversible(spec.world, spec.automaton)


def for_method(spec: Spec, picked: Pick, capabilities: Capabilities, method: str,
               tie_break: Optional[str]) -> Pick:
    """The engine that solves ``method``: the picked one where its capabilities allow, else
    the symbolic engine with the reason."""
    reason = capabilities.refuses(spec.world, method, tie_break)
    return picked if reason is None else Pick("symbolic", reason=reason)

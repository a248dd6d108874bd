"""Which engine ``--engine auto`` runs on a spec, and the search's budget there.

The symbolic layers where some door is one-way (``one_way``), or where a task owed only where
possible meets a move that cannot be undone (``search.product.reversible``: the search's bounds
need every vertex winning); elsewhere the search, to the end where hidden facts are dense
(``dense``), else as a first try within ``FIRST_TRY`` tests before the layers (docs/design.md,
"Auto"; the measurements: docs/bench/decisions.md, "Which engine `auto` runs").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Optional

from symreg.model import Spec, World
from symreg.engines.search.product import reversible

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
    """The engine ``auto`` runs, and for the search its first try's budget (None: none)."""
    engine: Literal["symbolic", "search"]
    budget: Optional[int] = None


def pick(spec: Spec) -> Pick:
    world = spec.world
    if one_way(world) or world.where_possible and not reversible(world, spec.automaton):
        return Pick("symbolic")
    return Pick("search", None if dense(world) else FIRST_TRY)

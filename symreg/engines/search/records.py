"""The search engine's results on their way to a solution: the game searched from the roots,
the strategy chosen (its own, or the tie-broken one), the strategy evaluated."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

from symreg.engines.search.arena import Key
from symreg.engines.search.evaluate import Plays
from symreg.engines.search.game import Game
from symreg.engines.search.rows import INF
from symreg.result import Evaluation
from symreg.vocabulary import Strategy


@dataclass
class Searched:
    """The game solved from the start, and its size when the search ended."""
    game: Game
    value: float
    tests: int
    thresholds: int
    vertices: int
    upper: float = INF      # the proven upper bound at the roots when it ended


@dataclass
class Chosen:
    """The strategy to evaluate: ``choose`` on keys, ``table`` its remembered moves with the
    sure-edge plan elsewhere (None: the free-space plan). ``score``: the tie-break's, where it
    broke the ties; ``unbroken``: why it did not. ``plays``: the strategy's vertices where they
    were found already (``evaluate.visit``; where ties stay unbroken, None: it visits too many
    for that)."""
    choose: Callable[[Key], int]
    table: Optional[dict]
    score: Optional[float] = None
    unbroken: Optional[str] = None
    plays: Plays | Evaluation | None = None


@dataclass
class Evaluated:
    """The strategy evaluated, and which way (``"search"``, ``"bounded"``, ``"symbolic"``);
    ``plays``: its vertices, where the way found them."""
    strategy: Strategy
    evaluation: Evaluation
    way: str
    plays: Optional[Plays] = None

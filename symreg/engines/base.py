"""What every engine offers, and what it is given: the one interface the pipeline uses.

Engines: ``explicit`` (the reference, plain dicts over the reachable arena), ``symbolic``
(value layers on BDDs) and ``search`` (a bounded AND-OR search over knowledge states). An
engine synthesizes and evaluates; it declares what it can do (``Capabilities``), and the
pipeline (``symreg.pipeline``) picks, validates, certifies and builds the solution. A strategy
is positional: it maps an agent vertex (x, q, K) -- region name, task stage, knowledge tuple --
to the next region, or to None (stop). Every strategy can be written as a BDD relation
S(x, q, K, x') over an ``Encoding``, which is what strategy files, exports and controllers need.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Optional, Protocol, runtime_checkable

from symreg.runtime.progress import SILENT, Progress
from symreg.vocabulary import METHODS, Method, Strategy, TieBreak

if TYPE_CHECKING:
    from symreg.bdd.encoding import Encoding
    from symreg.result import Evaluation, Run, Solution


@dataclass(frozen=True)
class EngineOptions:
    """What every engine is given beside the problem. ``max_memory`` is in bytes (CUDD's limit
    for BDDs, the process's resident size for the search); ``backend`` and ``reorder`` concern
    BDDs; ``budget``: the search's first try, in tests (None: none)."""

    backend: str = "cudd"
    reorder: bool = False
    max_memory: Optional[int] = None
    progress: Progress = SILENT
    budget: Optional[int] = None


@dataclass(frozen=True)
class Limits:
    """Where an anytime solve may stop short of proving the least regret: ``seconds`` after it
    began, once the proven gap (U - L) / U is at most ``gap``, or after ``tests`` tests of the
    search (a budget that does not depend on the machine, for tests). None: no such limit."""

    seconds: Optional[float] = None
    gap: Optional[float] = None
    tests: Optional[int] = None


@dataclass(frozen=True)
class Capabilities:
    """What an engine can solve, so that the pipeline picks without building it: its methods,
    where a task owed where possible may stand (``anywhere``, or ``reversible`` worlds only,
    where every move can be undone), and whether its tie-break allows zero-cost passages."""

    methods: tuple[Method, ...] = METHODS
    where_possible: Literal["anywhere", "reversible"] = "anywhere"
    zero_cost_tie_break: bool = True
    anytime: bool = False       # it may stop early with a certified answer (``Limits``)

    def refuses(self, world, method: str, tie_break: Optional[str]) -> Optional[str]:
        """Why an engine of these capabilities cannot solve ``method`` on ``world`` under
        ``tie_break`` (the reversibility a task where possible needs aside: the pipeline
        asks it), or None."""
        if method not in self.methods:
            return "Algorithm 1 iterates over every value layer"
        if not self.zero_cost_tie_break and tie_break not in (None, "none") \
                and any(e.cost == 0 for e in world.edges):
            return "the tie-break's recursion needs every edge cost positive (zero-cost edges)"
        return None


class Delegated(Exception):
    """An engine found, while solving, that another should solve the world instead (a first
    try past its budget, a strategy too large to value); ``reason`` goes to the solution's
    ``fallback``, and ``searched``: whether the engine's own work counts in the seconds."""

    def __init__(self, reason: str, searched: bool = False):
        super().__init__(reason)
        self.reason, self.searched, self.seconds = reason, searched, 0.0


@runtime_checkable
class Engine(Protocol):
    """Implemented by ``explicit.ExplicitEngine``, ``symbolic.SymbolicEngine`` and
    ``search.SearchEngine``."""

    name: str
    capabilities: Capabilities

    @property
    def winnable(self) -> bool:
        """Whether some strategy guarantees the task in every world."""

    def solve(self, method: Method, tie_break: Optional[TieBreak] = None,
              limits: Optional[Limits] = None) -> "Solution":
        """A strategy of ``method`` and its exact evaluation (no strategy when not winnable),
        under ``tie_break`` (None: the method's default, ``vocabulary.DEFAULT_TIE_BREAK``);
        the pipeline checked both. An engine with ``capabilities.anytime`` may stop at
        ``limits`` with a ``Certificate``; the others ignore them."""

    def alternative(self, solution: "Solution") -> Optional["Solution"]:
        """The worst-case method's solution under the worst-case tie-break, which the pipeline
        weighs against ``solution`` (``pipeline.certify``); None where it costs too much."""

    def evaluate(self, strategy: Strategy) -> Optional["Evaluation"]:
        """Any strategy's exact evaluation over every world (one read from a file, say); None
        where it visits more knowledge states than this engine values one by one."""

    def run(self, strategy: Strategy, actual: tuple[int, ...], name: str = "") -> "Run":
        """``strategy`` played in the world whose fact values are ``actual``."""

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        """B of complete knowledge: the best winning strategy's cost in this very world."""

    def unwinnable_reason(self) -> str:
        """Why no strategy guarantees the task (only asked when not ``winnable``)."""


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

"""What the engines return: exact evaluations of strategies, runs in one world, solutions.

Every number reported for any method comes from an exact evaluation of the strategy the method
returned (docs/design.md); ``claimed_regret`` is the paper's eq. (19) value, kept for comparison.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any, Callable, Iterator, Optional

if TYPE_CHECKING:
    from symreg.vocabulary import Strategy
    from symreg.model import World

# How a result shows itself in a notebook: its class -> its HTML. Filled by symreg.outputs.notebook, a
# module above this one (it draws with report.py and plot/), which the front door loads.
HTML_VIEWS: dict[type, Callable[[Any], str]] = {}


class Shown:
    """A result with a view in HTML (Jupyter's ``_repr_html_``), once symreg.outputs.notebook is loaded;
    without it, the plain repr."""

    def _repr_html_(self) -> Optional[str]:
        view = HTML_VIEWS.get(type(self))
        return None if view is None else view(self)


@dataclass(frozen=True)
class Witness:
    """A world in which the strategy's regret is attained: ``environment`` is a whole world
    (the best response is computed in it); the play sees only the facts ``seen``, the others
    do not change it (Fact 1), so reports list those and count the rest."""

    environment: dict[str, str]
    path: tuple[str, ...]
    cost: int
    best_response_cost: int
    seen: tuple[str, ...]
    unseen_doors: int
    unseen_patterns: int
    stopped: bool = False     # where possible: the play stops, knowing the task impossible

    @classmethod
    def of(cls, world, values: tuple[int, ...], path, cost: int, best: int,
           stopped: bool = False) -> "Witness":
        visited = set(path)
        seen = [f for f in world.facts if f.revealed_at & visited]
        unseen = [f.kind for f in world.facts if f not in seen]
        return cls(world.describe(values), tuple(path), cost, best, tuple(f.name for f in seen),
                   unseen.count("door"), unseen.count("pattern"), stopped)

    @property
    def revealed(self) -> dict[str, str]:
        return {name: self.environment[name] for name in self.seen}


@dataclass(frozen=True)
class Evaluation:
    """Exact evaluation of a positional strategy over every world."""

    winning: bool
    regret: Optional[int]
    worst_case_cost: Optional[int]
    best_case_cost: Optional[int]
    witness: Optional[Witness]
    failure: Optional[str] = None  # how the strategy fails to guarantee the task, when it does


@dataclass(frozen=True)
class Certificate:
    """What an anytime solve proved (docs/design.md, "Anytime answers: certified regret and a
    proven lower bound"): the returned
    strategy's regret is at most ``upper`` (its exact evaluation where ``evaluated``, else a
    proven bound), and the least regret at least ``lower``; ``stopped``: why the solve ended
    before they met ("time limit", "gap", "test budget", "memory limit"), None where they meet."""

    lower: int
    upper: Optional[int]          # None: no strategy was found in time
    stopped: Optional[str] = None
    evaluated: bool = True

    @property
    def optimal(self) -> bool:
        return self.upper == self.lower

    @property
    def gap(self) -> Optional[float]:
        """(U - L) / U, 0 where U = 0 (then L = 0 too); None without a strategy."""
        if self.upper is None:
            return None
        return 0.0 if self.upper == 0 else (self.upper - self.lower) / self.upper

    def to_json(self) -> dict:
        gap = self.gap
        return {"optimal": self.optimal, "lower_bound": self.lower,
                "gap": None if gap is None else round(gap, 4),
                **({"stopped": self.stopped} if self.stopped else {}),
                **({} if self.evaluated else {"regret_evaluated": False})}


@dataclass(frozen=True)
class ExpectedCost:
    """The strategy's expected cost over independent doors (``expected.py``), or None with
    the reason it was not computed; ``seconds`` the walk took. Where the walk was too large it
    is estimated: the mean over ``samples`` runs in worlds drawn with the doors' probabilities
    (seeded), ``ci95`` the half-width of its 95 % interval."""

    value: Optional[float]
    reason: Optional[str] = None
    seconds: float = 0.0
    ci95: Optional[float] = None
    samples: Optional[int] = None
    seed: Optional[int] = None


@dataclass(frozen=True)
class Run(Shown):
    """One execution of a strategy in one actual world."""

    environment: str
    path: tuple[str, ...]
    reached: bool
    cost: int
    best_response_cost: Optional[int]
    ending: Optional[str] = None  # how it ended when the task is not done (reason.run_ending)
    stopped: bool = False         # a task where possible: it stopped knowing it impossible
    # The world and its fact values, where the front door's simulate knows them (a picture
    # of the run needs them); not part of the run's value.
    world: Optional["World"] = field(default=None, repr=False, compare=False)
    actual: Optional[tuple[int, ...]] = field(default=None, repr=False, compare=False)

    @property
    def finished(self) -> bool:
        """The run ended as a strategy must: the task done, or stopped where it is impossible."""
        return self.reached or self.stopped

    @property
    def regret(self) -> Optional[int]:
        if not self.finished or self.best_response_cost is None:
            return None
        return self.cost - self.best_response_cost

    def to_json(self) -> dict:
        return {"environment": self.environment, "path": list(self.path), "reached": self.reached,
                **({"stopped": True} if self.stopped else {}),
                "cost": self.cost if self.finished else None,
                "best_response_cost": self.best_response_cost, "regret": self.regret,
                **({"ending": self.ending} if self.ending else {})}


class _Unset:
    """A statistic an engine does not have (not in the JSON), unlike None (in it, as null)."""

    def __repr__(self) -> str:
        return "UNSET"


UNSET: Any = _Unset()


@dataclass(frozen=True, kw_only=True, eq=False)   # equal as mappings (Mapping.__eq__)
class Stats(Mapping):
    """A solve's statistics, each engine setting those it has (docs/usage.md, "solve --json"):
    read as a mapping of the set ones, in the order of the fields, which is the JSON's."""

    b_method: Optional[str] = UNSET         # how B(K) was had
    bdd_nodes: Optional[int] = UNSET        # symbolic: the BDD nodes at the end (search: null)
    backend: Optional[str] = UNSET          # symbolic: the BDD package (search: null)
    path_searches: int = UNSET              # search: distance searches
    tests: int = UNSET                      # search: null-window tests
    thresholds: int = UNSET                 # search: thresholds tried
    vertices: int = UNSET                   # search: vertices with a proven bound
    ties_unbroken: str = UNSET              # search: why it left ties unbroken
    evaluation: str = UNSET                 # search: how its strategy was valued
    arena_vertices: int = UNSET             # explicit: the arena's vertices
    iterations: int = UNSET                 # paper: Algorithm 1's rounds
    converged: bool = UNSET                 # paper: whether they converged
    layers: int = UNSET                     # symbolic: value layers (paper: its layers)
    envelope: bool = UNSET                  # symbolic: whether the envelope bounded them
    phases: dict[str, float] = UNSET        # seconds per phase, rounded to 0.1 ms
    strategy_from: str = UNSET              # "worst-case": the certification's strategy
    fallback: str = UNSET                   # why the symbolic engine answered instead

    def __post_init__(self) -> None:
        if self.phases is not UNSET:
            object.__setattr__(self, "phases", {k: round(v, 4) for k, v in self.phases.items()})

    def _set(self) -> Iterator[str]:
        return (f.name for f in fields(self) if getattr(self, f.name) is not UNSET)

    def __getitem__(self, key: str):
        if key not in KNOWN_STATS or getattr(self, key) is UNSET:
            raise KeyError(key)
        return getattr(self, key)

    def __iter__(self) -> Iterator[str]:
        return self._set()

    def __len__(self) -> int:
        return sum(1 for _ in self._set())

    def with_phase(self, name: str, seconds: float) -> "Stats":
        phases = {} if self.phases is UNSET else self.phases
        return replace(self, phases={**phases, name: seconds})


KNOWN_STATS = frozenset(f.name for f in fields(Stats))


@dataclass(kw_only=True)
class Solution(Shown):
    world: str
    method: str
    engine: str
    winnable: bool
    tie_break: Optional[str] = None  # engine.TieBreak, None where it does not apply
    evaluation: Optional[Evaluation] = None
    strategy: Optional["Strategy"] = field(default=None, repr=False)
    claimed_regret: Optional[float] = None
    reason: Optional[str] = None  # why no strategy guarantees the task
    seconds: float = 0.0
    stats: Stats = field(default_factory=Stats)
    expected: Optional[ExpectedCost] = None   # where the world gives door probabilities
    certificate: Optional[Certificate] = None  # an anytime solve's (--time-limit, --gap)

    @property
    def regret(self) -> Optional[int]:
        """The returned strategy's exact regret (None: no strategy guarantees the task)."""
        return self.evaluation.regret if self.evaluation else None

    @property
    def worst_case_cost(self) -> Optional[int]:
        return self.evaluation.worst_case_cost if self.evaluation else None

    @property
    def best_case_cost(self) -> Optional[int]:
        return self.evaluation.best_case_cost if self.evaluation else None

    def to_json(self) -> dict:
        ev = self.evaluation
        out: dict[str, Any] = {
            "world": self.world, "method": self.method, "tie_break": self.tie_break,
            "engine": self.engine, "winnable": self.winnable,
            "guarantees_task": ev.winning if ev else False,
            "regret": ev.regret if ev else None,
            "worst_case_cost": ev.worst_case_cost if ev else None,
            "best_case_cost": ev.best_case_cost if ev else None,
        }
        if self.method == "paper":
            out["claimed_regret"] = json_number(self.claimed_regret)
            if out["claimed_regret"] is None and self.claimed_regret is not None:
                out["claim"] = describe_claim(self.claimed_regret)
        out["witness"] = None
        if ev and ev.witness:
            w = ev.witness
            out["witness"] = {"environment": w.environment, "revealed": w.revealed,
                              "unseen": {"doors": w.unseen_doors, "patterns": w.unseen_patterns},
                              "path": list(w.path), "cost": w.cost,
                              "best_response_cost": w.best_response_cost,
                              "stopped": w.stopped}
        if ev and ev.failure:
            out["failure"] = ev.failure
        if self.reason:
            out["reason"] = self.reason
        if self.expected is not None:
            value = self.expected.value   # a sum of float products: 1e-6 is past its error
            out["expected_cost"] = None if value is None else round(value, 6)
            if self.expected.reason:
                out["expected_cost_reason"] = self.expected.reason
            if self.expected.samples is not None:
                out["expected_cost_ci95"] = round(self.expected.ci95, 6)
                out["expected_cost_samples"] = self.expected.samples
                out["expected_cost_seed"] = self.expected.seed
            out["expected_cost_seconds"] = round(self.expected.seconds, 4)
        if self.certificate is not None:
            out.update(self.certificate.to_json())
        out["seconds"] = round(self.seconds, 4)
        out.update(self.stats.items())
        return out


def json_number(x: Optional[float]) -> Any:
    """Integers stay integers; an infinity is no number JSON has, so it is null (the text
    next to it, e.g. ``describe_claim``, says which)."""
    if x is None or math.isinf(x):
        return None
    return int(x) if float(x).is_integer() else x


def describe_claim(claimed: float) -> str:
    """Algorithm 1's eq. (19) value in words (symreg/engines/explicit/paper.py says what +-inf mean)."""
    if claimed == -math.inf:
        return ("Algorithm 1 makes no regret claim: eq. (19) compares the first move with no "
                "alternative its iterates can finish")
    if claimed == math.inf:
        return ("Algorithm 1 claims no bound: its iterates give the first move an unbounded "
                "worst case (eq. 19 is +inf)")
    return f"Algorithm 1 claims regret {json_number(claimed)} (eq. 19)"

"""The partially-known world: regions, passages, hidden facts, environments (paper Sec. III).

The paper's PK-WTS gives each unknown region a family of successor sets. symreg generalizes
its hidden information to *facts*: a door (closed/open, gating any number of edges, revealed
at any set of regions) or a successor pattern (the paper's Delta(x), revealed at x). Knowledge
is a partial assignment of the facts: a tuple with one entry per fact, ``None`` when unknown.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import TYPE_CHECKING, Iterable, Iterator, Optional

from symreg.errors import ModelError

if TYPE_CHECKING:
    from symreg.automaton import TaskAutomaton

Knowledge = tuple[Optional[int], ...]
"""One entry per fact of ``World.facts``: the value's index in the fact's domain, or None."""

DOOR_VALUES = ("closed", "open")
CLOSED, OPEN = 0, 1


@dataclass(frozen=True)
class Region:
    name: str
    labels: frozenset[str] = frozenset()
    at: tuple[float, float] | None = None


@dataclass(frozen=True)
class Edge:
    """A one-way passage; ``door`` names the door that gates it, if any."""

    source: str
    target: str
    cost: int
    door: str | None = None


@dataclass(frozen=True)
class Door:
    """One hidden boolean; ``seen_at`` are the extra regions that reveal it (beyond its edges' sources).

    ``p_closed`` is the chance that it is closed, where the world gives one: regret ignores it;
    it only serves the expected cost that probabilistic planners (the Canadian Traveller
    literature) report."""

    name: str
    seen_at: frozenset[str] = frozenset()
    p_closed: float | None = None


@dataclass(frozen=True)
class Pattern:
    """The paper's Delta(region): the actual successors are exactly one of ``options``."""

    region: str
    options: tuple[frozenset[str], ...]


@dataclass(frozen=True)
class Environment:
    """An actual world: a value index for every fact, in ``World.facts`` order."""

    name: str
    values: tuple[int, ...]


@dataclass(frozen=True)
class Fact:
    """A hidden fact as the algorithms see it: a name, a finite domain, where it is revealed."""

    name: str
    kind: str  # "door" or "pattern"
    domain: tuple[str, ...]
    revealed_at: frozenset[str]


@dataclass(frozen=True)
class Objective:
    """What the task is owed: in every world, or only where possible (where some play can do
    it, the robot stopping as soon as it knows none can). Strategies, their files and pages
    carry it: a strategy solved for one objective means nothing under the other."""

    where_possible: bool = False

    @property
    def name(self) -> str:
        return "where possible" if self.where_possible else "everywhere"


@dataclass(frozen=True)
class World:
    name: str
    regions: tuple[Region, ...]
    start: str
    edges: tuple[Edge, ...]
    doors: tuple[Door, ...] = ()
    patterns: tuple[Pattern, ...] = ()
    task: str = "true"
    environments: tuple[Environment, ...] = ()
    where_possible: bool = False
    """The task is owed only in the environments where some play does it; elsewhere the
    robot stops once its knowledge proves the task impossible (docs/design.md)."""

    @property
    def objective(self) -> Objective:
        return Objective(self.where_possible)

    def __post_init__(self) -> None:
        self.check_a3()

    # ----- lookups -------------------------------------------------------------------------
    @cached_property
    def region_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.regions)

    @cached_property
    def region_index(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.region_names)}

    def region(self, name: str) -> Region:
        return self.regions[self.region_index[name]]

    def labels(self, name: str) -> frozenset[str]:
        return self.regions[self.region_index[name]].labels

    @cached_property
    def out_edges(self) -> dict[str, tuple[Edge, ...]]:
        out: dict[str, list[Edge]] = {name: [] for name in self.region_names}
        for e in self.edges:
            out[e.source].append(e)
        return {name: tuple(es) for name, es in out.items()}

    # ----- hidden facts --------------------------------------------------------------------
    @cached_property
    def facts(self) -> tuple[Fact, ...]:
        return facts_of(self.edges, self.doors, self.patterns)

    @cached_property
    def fact_index(self) -> dict[str, int]:
        return {f.name: i for i, f in enumerate(self.facts)}

    @cached_property
    def revealed_at(self) -> dict[str, tuple[int, ...]]:
        """Region name -> indices of the facts that standing there reveals."""
        return {x: tuple(i for i, f in enumerate(self.facts) if x in f.revealed_at)
                for x in self.region_names}

    @cached_property
    def gates(self) -> dict[Edge, tuple[int, frozenset[int]]]:
        """Gated edge -> (fact index, the fact values under which the edge exists)."""
        gates: dict[Edge, tuple[int, frozenset[int]]] = {}
        patterns = {p.region: p for p in self.patterns}
        for e in self.edges:
            if e.door is not None:
                gates[e] = (self.fact_index[e.door], frozenset({OPEN}))
            elif e.source in patterns:
                options = patterns[e.source].options
                gates[e] = (self.fact_index[e.source],
                            frozenset(i for i, o in enumerate(options) if e.target in o))
        return gates

    def exists(self, edge: Edge, values: Knowledge) -> bool:
        """Whether ``edge`` exists given fact values; an unknown gating fact means no."""
        gate = self.gates.get(edge)
        return gate is None or values[gate[0]] in gate[1]

    def check_a3(self) -> None:
        """Rule A3: every fact gating an edge out of x is revealed at x."""
        for e, (i, _) in self.gates.items():
            if e.source not in self.facts[i].revealed_at:
                raise ModelError(f"fact {self.facts[i].name} gates {e.source} -> {e.target} "
                                 f"but is not revealed at {e.source}")

    # ----- knowledge -----------------------------------------------------------------------
    @cached_property
    def no_knowledge(self) -> Knowledge:
        return (None,) * len(self.facts)

    def reveal(self, knowledge: Knowledge, region: str) -> Iterator[Knowledge]:
        """Every knowledge the robot may have after arriving in ``region`` (the environment's choice)."""
        yield from self.reveal_in(knowledge, region, None)

    def reveal_in(self, knowledge: Knowledge, region: str,
                  actual: tuple[int, ...] | None) -> Iterator[Knowledge]:
        """As ``reveal``, restricted to the actual fact values when given."""
        unknown = [i for i in self.revealed_at[region] if knowledge[i] is None]
        choices: list[list[Knowledge]] = [[knowledge]]
        for i in unknown:
            values = range(len(self.facts[i].domain)) if actual is None else (actual[i],)
            choices = [[k[:i] + (v,) + k[i + 1:] for k in ks for v in values] for ks in choices]
        yield from choices[0]

    def environment(self, name: str) -> Environment:
        for env in self.environments:
            if env.name == name:
                return env
        known = ", ".join(e.name for e in self.environments) or "none"
        raise ModelError(f"no environment named {name!r} (declared: {known})")

    def all_environments(self) -> Iterator[tuple[int, ...]]:
        """Every actual world, as fact values in ``facts`` order (odometer order)."""
        sizes = [len(f.domain) for f in self.facts]
        values = [0] * len(sizes)
        while True:
            yield tuple(values)
            for i in reversed(range(len(sizes))):
                values[i] += 1
                if values[i] < sizes[i]:
                    break
                values[i] = 0
            else:
                return

    @cached_property
    def environment_count(self) -> int:
        count = 1
        for f in self.facts:
            count *= len(f.domain)
        return count

    def most_open(self, knowledge: Knowledge) -> tuple[int, ...]:
        """``knowledge`` completed with every unknown fact at its last value (doors open):
        the canonical world of a play that stopped, where every completion is alike."""
        return tuple(len(f.domain) - 1 if v is None else v for f, v in zip(self.facts, knowledge))

    def describe(self, values: Knowledge) -> dict[str, str]:
        """Fact name -> value name for the known facts (for JSON and messages)."""
        return {f.name: f.domain[v] for f, v in zip(self.facts, values) if v is not None}


def facts_of(edges: Iterable[Edge], doors: Iterable[Door],
             patterns: Iterable[Pattern]) -> tuple[Fact, ...]:
    """``World.facts``: doors first, then patterns, each in declaration order. A function of
    its own so that the parser can check environments before it builds the world."""
    edges = tuple(edges)
    facts = []
    for d in doors:
        sources = frozenset(e.source for e in edges if e.door == d.name)
        facts.append(Fact(d.name, "door", DOOR_VALUES, sources | d.seen_at))
    for p in patterns:
        facts.append(Fact(p.region, "pattern", tuple(format_option(o) for o in p.options),
                          frozenset({p.region})))
    return tuple(facts)


def format_option(option: frozenset[str]) -> str:
    return "{" + ", ".join(sorted(option)) + "}"


def compatible(a: Knowledge, b: Knowledge) -> bool:
    """Two knowledges agree wherever both know a fact."""
    return all(x is None or y is None or x == y for x, y in zip(a, b))


@dataclass
class Spec:
    """A parsed world with its task automaton, and the file it came from."""

    world: World
    automaton: "TaskAutomaton"
    path: str

    def where_possible(self) -> "Spec":
        """This spec with its task owed only where possible (``--where-possible``)."""
        return Spec(replace(self.world, where_possible=True), self.automaton, self.path)

    def summary(self) -> dict:
        """Sizes of the world and its task (``symreg check``)."""
        w = self.world
        return {"world": w.name, "regions": len(w.regions), "edges": len(w.edges),
                "doors": len(w.doors), "patterns": len(w.patterns),
                "task": w.task, "where_possible": w.where_possible, "task_class": "guarantee", "dfa_states": self.automaton.num_states,
                "knowledge_bits": sum(1 + (len(f.domain) - 1).bit_length() for f in w.facts),
                "environments": w.environment_count, "named_environments": len(w.environments)}

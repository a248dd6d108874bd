"""The BDD layout: the one place that names variables, orders them and states domain invariants.

Variables (``'`` marks the successor copy, spelled ``_p``):
- region ``x``: ceil(log2 |X|) bits, with a primed copy ``x'`` for the robot's next region;
- task stage ``q``: ceil(log2 |Q|) bits, with a primed copy;
- per hidden fact f: a ``known`` bit ``k_f`` and value bits ``v_f`` (ceil(log2 |domain|)).
  Knowledge has no primed copy: a reveal is computed in place (``EPre``), which keeps the
  relations small. Order: q q' bits, then x x' bits interleaved, then facts sorted by where
  they are revealed (the mean number of passages from the start to their revealing regions)
  so a door sits near its neighbours, whatever order the world declares them in. Domain
  invariant: codes below the domain sizes, and unknown => value 0.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from functools import cached_property
from typing import Iterable, Optional

from symreg.automaton import TaskAutomaton
from symreg.model import Knowledge, World
from symreg.bdd.backend import Backend


def _bits(n: int) -> int:
    return max(1, (n - 1).bit_length())


@dataclass(frozen=True)
class Layout:
    x: tuple[str, ...]
    xp: tuple[str, ...]
    q: tuple[str, ...]
    qp: tuple[str, ...]
    known: tuple[str, ...]               # per fact, in World.facts order
    value: tuple[tuple[str, ...], ...]   # per fact
    order: tuple[str, ...]               # the initial variable order, top first

    def to_json(self) -> dict:
        return {"x": list(self.x), "xp": list(self.xp), "q": list(self.q), "qp": list(self.qp),
                "known": list(self.known), "value": [list(v) for v in self.value],
                "order": list(self.order)}

    @classmethod
    def from_json(cls, doc: dict) -> "Layout":
        return cls(tuple(doc["x"]), tuple(doc["xp"]), tuple(doc["q"]), tuple(doc["qp"]),
                   tuple(doc["known"]), tuple(tuple(v) for v in doc["value"]), tuple(doc["order"]))

    def assignment(self, region: int, stage: int, knowledge: Knowledge) -> dict[str, bool]:
        """A vertex as values of the current-state variables (for cofactors)."""
        return (_bit_values(self.x, region) | _bit_values(self.q, stage)
                | self.knowledge_assignment(knowledge))

    def knowledge_assignment(self, knowledge: Knowledge) -> dict[str, bool]:
        """A knowledge as values of the known and value bits (an unknown fact has code 0)."""
        values = {}
        for f, v in enumerate(knowledge):
            values[self.known[f]] = v is not None
            values |= _bit_values(self.value[f], v or 0)
        return values

    def move(self, region: int, stage: int, knowledge: Knowledge, target: int) -> dict[str, bool]:
        """A vertex and the next region, as values of the current and primed region bits."""
        return self.assignment(region, stage, knowledge) | _bit_values(self.xp, target)

    def decode_next(self, assignment: dict) -> int:
        """The next-region code in an assignment of the primed region bits."""
        return sum(1 << i for i, b in enumerate(self.xp) if assignment.get(b, False))


def code(bdd: Backend, bits: Iterable[str], n: int):
    """The BDD of ``bits == n`` in ``bdd`` (bit 0 least significant); also for strategy files
    and exports, which have a layout but no world."""
    u = bdd.true
    for i, b in enumerate(bits):
        u &= bdd.var(b) if (n >> i) & 1 else ~bdd.var(b)
    return u


def _hops_from_start(world: World) -> dict[str, int]:
    """The fewest passages from the start to each region (one more than the most for the
    regions it cannot reach)."""
    hops = {world.start: 0}
    todo = deque([world.start])
    while todo:
        x = todo.popleft()
        for e in world.out_edges[x]:
            if e.target not in hops:
                hops[e.target] = hops[x] + 1
                todo.append(e.target)
    beyond = max(hops.values()) + 1
    return {x: hops.get(x, beyond) for x in world.region_names}


def _bit_values(bits, n: int) -> dict[str, bool]:
    return {b: bool((n >> i) & 1) for i, b in enumerate(bits)}


class Encoding:
    """Owns the BDD manager's variables for one world and task automaton."""

    def __init__(self, world: World, automaton: TaskAutomaton, bdd: Backend):
        self.world, self.automaton, self.bdd = world, automaton, bdd
        nx, nq = _bits(len(world.regions)), _bits(automaton.num_states)
        x = tuple(f"x{i}" for i in range(nx))
        q = tuple(f"q{i}" for i in range(nq))
        known = tuple(f"k{i}" for i in range(len(world.facts)))
        value = tuple(tuple(f"v{i}_{j}" for j in range(_bits(len(f.domain))))
                      for i, f in enumerate(world.facts))
        hops = _hops_from_start(world)
        where = {f: sum(hops[r] for r in fact.revealed_at) / max(1, len(fact.revealed_at))
                 for f, fact in enumerate(world.facts)}
        order: list[str] = []
        for a, b in zip(q, (v + "_p" for v in q)):
            order += [a, b]
        for a, b in zip(x, (v + "_p" for v in x)):
            order += [a, b]
        for f in sorted(range(len(world.facts)), key=lambda f: (where[f], f)):
            order += [known[f], *value[f]]
        self.layout = Layout(x, tuple(v + "_p" for v in x), q, tuple(v + "_p" for v in q),
                             known, value, tuple(order))
        bdd.declare(order)
        bdd.group_pairs([(a, a + "_p") for a in x + q])

    # ----- integers as cubes ---------------------------------------------------------------
    def code(self, bits: Iterable[str], n: int):
        """The BDD of ``bits == n`` (bit 0 least significant)."""
        return code(self.bdd, bits, n)

    def below(self, bits: tuple[str, ...], n: int):
        """The BDD of ``bits < n``."""
        u = self.bdd.false
        for value in range(n):
            u |= self.code(bits, value)
        return u if n < (1 << len(bits)) else self.bdd.true

    def region(self, name: str, primed: bool = False):
        return self.code(self.layout.xp if primed else self.layout.x, self.world.region_index[name])

    def stage(self, q: int, primed: bool = False):
        return self.code(self.layout.qp if primed else self.layout.q, q)

    def fact_is(self, f: int, value: int):
        return self.bdd.var(self.layout.known[f]) & self.code(self.layout.value[f], value)

    def knowledge(self, k: Knowledge):
        return self.bdd.cube(self.layout.knowledge_assignment(k))  # one call, not one per fact

    def vertex(self, x: str, q: int, k: Knowledge):
        return self.bdd.cube(self.assignment(x, q, k))

    def assignment(self, x: str, q: int, k: Knowledge) -> dict[str, bool]:
        return self.layout.assignment(self.world.region_index[x], q, k)

    # ----- invariants and variable sets ----------------------------------------------------
    @cached_property
    def invariant_knowledge(self):
        """Every fact's code inside its domain; an unknown fact has value code 0."""
        L, bdd = self.layout, self.bdd
        u = bdd.true
        for f, fact in enumerate(self.world.facts):
            u &= self.below(L.value[f], len(fact.domain))
            u &= bdd.var(L.known[f]) | self.code(L.value[f], 0)
        return u

    @cached_property
    def invariant(self):
        """The knowledge invariant, and codes in range for x and q."""
        L = self.layout
        return (self.below(L.x, len(self.world.regions))
                & self.below(L.q, self.automaton.num_states) & self.invariant_knowledge)

    @cached_property
    def initial(self):
        """The start's vertices, after what standing at the start reveals."""
        world, dfa = self.world, self.automaton
        q0 = dfa.step(dfa.initial, world.labels(world.start))
        u = self.bdd.false
        for k in world.reveal(world.no_knowledge, world.start):
            u |= self.vertex(world.start, q0, k)
        return u

    @cached_property
    def accepting(self):
        u = self.bdd.false
        for q in self.automaton.accepting:
            u |= self.stage(q)
        return u & self.invariant

    @cached_property
    def next_vars(self) -> list[str]:
        return list(self.layout.xp + self.layout.qp)

    @cached_property
    def knowledge_vars(self) -> list[str]:
        L = self.layout
        return list(L.known) + [v for vs in L.value for v in vs]

    def prime(self, u):
        """Rename x, q to x', q' (knowledge is shared by both sides)."""
        L = self.layout
        return self.bdd.let(dict(zip(L.x + L.q, L.xp + L.qp)), u)

    # ----- decoding ------------------------------------------------------------------------
    def decode_next_region(self, assignment: dict) -> Optional[str]:
        return self.world.region_names[self.layout.decode_next(assignment)]

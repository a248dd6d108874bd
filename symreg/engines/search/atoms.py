"""Knowledge as two bitmasks over atoms, the search's encoding of what the robot knows.

One atom per door (the door is open) and one per value of a successor pattern (the pattern has
that value): ``known`` holds every atom of each known fact, ``opened`` its true ones, so that a
passage's existence and a refinement are a few integer operations (``docs/design.md``, "Search
engine").
"""

from __future__ import annotations

from symreg.model import CLOSED, OPEN, World


class Atoms:
    def __init__(self, world: World):
        self.world = world
        # fact f's values are atoms base[f] .. base[f] + width - 1 (a door: open only)
        self.base, self.monotone, atom = [], True, 0
        for f in world.facts:
            self.base.append(atom)
            atom += 1 if f.kind == "door" else len(f.domain)
            self.monotone &= f.kind == "door"
        self.count = atom
        self.all = (1 << atom) - 1
        self.of_fact = [self.of(i, range(len(f.domain))) for i, f in enumerate(world.facts)]
        self.owner = [self.of_fact[f] for f in range(len(world.facts)) for _ in
                      range(1 if world.facts[f].kind == "door" else len(world.facts[f].domain))]
        self.seen = [sum((self.of_fact[f] for f in world.revealed_at[x]), 0)
                     for x in world.region_names]
        self.answers = {}   # a fact's lowest atom -> the opened atoms of its possible values
        for f, fact in enumerate(world.facts):
            self.answers[self.base[f]] = ((0, self.of_fact[f]) if fact.kind == "door" else
                                          tuple(1 << (self.base[f] + v)
                                                for v in range(len(fact.domain))))

    def of(self, f: int, values) -> int:
        """The atoms of fact f's ``values`` (a door's closed value has none)."""
        if self.world.facts[f].kind == "door":
            return (1 << self.base[f]) if OPEN in values else 0
        return sum(1 << (self.base[f] + v) for v in values)

    def gate(self, edge) -> int | None:
        """The atoms under which ``edge`` exists: 0 where it exists in every world (plain, or
        to a target every pattern of its source allows), None where in none."""
        gate = self.world.gates.get(edge)
        if gate is None:
            return 0
        f, values = gate
        if not values:
            return None
        if self.world.facts[f].kind == "pattern" and len(values) == len(self.world.facts[f].domain):
            return 0
        return self.of(f, values)

    def outcomes(self, new: int, known: int, opened: int, s: int) -> list[tuple[int, int, int]]:
        """Every way of revealing the facts whose atoms are ``new``, at product state s, in
        ``World.reveal``'s order (the lowest fact varies slowest, values in domain order)."""
        subs = [0]
        known |= new
        while new:
            low = (new & -new).bit_length() - 1
            new &= ~self.owner[low]
            subs = [a | c for a in subs for c in self.answers[low]]
        return [(s, known, opened | sub) for sub in subs]

    def masks(self, k) -> tuple[int, int]:
        """(known, opened) of a ``Knowledge`` tuple."""
        known = opened = 0
        for f, v in enumerate(k):
            if v is not None:
                known |= self.of_fact[f]
                opened |= self.of(f, (v,))
        return known, opened

    def knowledge(self, known: int, opened: int) -> tuple:
        """The ``Knowledge`` tuple of two masks."""
        return tuple(None if not known & self.of_fact[f] else self.value(f, opened)
                     for f in range(len(self.world.facts)))

    def value(self, f: int, opened: int) -> int:
        """Fact f's value in ``opened``: a door open or closed, a pattern its lowest value
        (a known pattern has one)."""
        atoms = (opened & self.of_fact[f]) >> self.base[f]
        if self.world.facts[f].kind == "door":
            return OPEN if atoms else CLOSED
        return (atoms & -atoms).bit_length() - 1

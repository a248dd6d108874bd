"""The product graph of the regions and the task automaton, with the gates of its passages.

A product state ``s = x * |Q| + q`` pairs a region with a task stage; the stage after a move is
the automaton's step on the label of the region entered (``docs/design.md``, "The product and
its one-step convention"). Every distance and every play of the search walks this graph, so it
is built once, as lists indexed by state, forwards (``out``) and backwards (``back``).
"""

from __future__ import annotations

from symreg.automaton import TaskAutomaton
from symreg.model import World
from symreg.engines.search.atoms import Atoms


class Product:
    def __init__(self, world: World, dfa: TaskAutomaton, atoms: Atoms):
        self.world, self.dfa = world, dfa
        self.nq = nq = dfa.num_states
        names = world.region_names
        self.x0 = world.region_index[world.start]
        self.q0 = dfa.step(dfa.initial, world.labels(world.start))
        self.start = self.x0 * nq + self.q0
        self.accepting = frozenset(dfa.accepting)
        self.step = [[dfa.step(q, world.labels(x)) for x in names] for q in range(nq)]
        # out[x]: (target, cost, gate) for the first edge to each target (as ``play``)
        self.out: list[list[tuple[int, int, int]]] = []
        for x in names:
            first: dict[int, tuple[int, int, int]] = {}
            for e in world.out_edges[x]:
                gate = atoms.gate(e)
                if gate is not None:
                    t = world.region_index[e.target]
                    first.setdefault(t, (t, e.cost, gate))
            self.out.append(list(first.values()))
        self.gates = [{t: gate for t, _, gate in edges} for edges in self.out]
        # back[s]: (predecessor product state, cost, gate) over non-accepting predecessors
        self.back: list[list[tuple[int, int, int]]] = [[] for _ in range(len(names) * nq)]
        for x, edges in enumerate(self.out):
            for q in range(nq):
                if q in self.accepting:
                    continue
                for t, w, gate in edges:
                    self.back[t * nq + self.step[q][t]].append((x * nq + q, w, gate))
        self.states = len(self.back)
        self.targets = [s for s in range(self.states) if s % nq in self.accepting]
        # atom_back[a]: (state, predecessor, cost) of every backward passage atom a gates
        self.atom_back: list[list[tuple[int, int, int]]] = [[] for _ in range(atoms.count)]
        for s, preds in enumerate(self.back):
            for p, w, gate in preds:
                for a in range(gate.bit_length()):
                    if (gate >> a) & 1:
                        self.atom_back[a].append((s, p, w))

    def gate(self, s: int, t: int) -> int:
        """The gate of the passage from s's region to region t."""
        return self.gates[s // self.nq][t]


def reversible(world: World, dfa: TaskAutomaton) -> bool:
    """A door world where every move between non-accepting product states that the robot can
    make from the start can be undone: the passage back exists wherever the passage did
    (ungated, or gated by the same door) and leads back to the same task stage. There a robot
    in a world that allows the task can always still do it: every vertex wins where the task
    is owed only where possible (docs/design.md, "Tasks where possible")."""
    if any(f.kind != "door" for f in world.facts):
        return False
    door = {(e.source, e.target): e.door for e in world.edges}
    q0 = dfa.step(dfa.initial, world.labels(world.start))
    seen, todo = {(world.start, q0)}, [(world.start, q0)]
    while todo:
        x, q = todo.pop()
        for e in world.out_edges[x]:
            q2 = dfa.step(q, world.labels(e.target))
            if q2 in dfa.accepting:
                continue
            if (e.target, x) not in door or door[e.target, x] not in (None, e.door) \
                    or dfa.step(q2, world.labels(x)) != q:
                return False
            if (e.target, q2) not in seen:
                seen.add((e.target, q2))
                todo.append((e.target, q2))
    return True

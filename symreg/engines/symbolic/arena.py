"""The knowledge-based game arena as BDD relations (paper Def. 3), partitioned by edge cost.

``moves[w]`` relates an agent vertex (x, q, K) to the robot's next region and task stage
(x', q') over the passages of cost w that exist under K; ``optimistic_moves[w]`` does the same
in the world where every fact K does not know is as favourable as it can be. The
environment's answer — revealing the facts seen on arrival — is not a relation: ``reveal_all``
and ``reveal_some`` compute it in place, as a universal (antagonistic) or existential
(cooperative) quantification over the values of the facts that are still unknown.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable, Literal, Optional, get_args

from symreg.bdd.encoding import Encoding

RevealMode = Literal["all", "some", "none"]
"""How the environment's answer is quantified when the robot arrives: "all" every way the
facts seen there may be revealed (antagonistic), "some" one way (cooperative), "none" not at
all (K is a static parameter: planning in a fixed world)."""


def check_reveal(reveal: str) -> RevealMode:
    """``reveal`` itself, refused when it is not a RevealMode (a typo must not mean "none")."""
    if reveal not in get_args(RevealMode):
        raise ValueError(f"unknown reveal mode {reveal!r}; choose one of "
                         f"{', '.join(get_args(RevealMode))}")
    return reveal


def least_fixpoint(start, step: Callable, progress: Optional[Callable] = None
                   ) -> tuple[object, list]:
    """mu Z. start | step(Z), and what each iterate added: ``[start, new_1, ...]``, where
    new_j = step(Z_{j-1}) minus Z_{j-1} (for a predecessor step: the vertices with a move into
    iterate j - 1, their attractor rank). ``progress()`` after each round that added some."""
    z, zold, added = start, None, [start]
    while z != zold:
        zold = z
        z = zold | step(zold)
        if z != zold:
            added.append(z & ~zold)
            if progress:
                progress()
    return z, added


@dataclass(frozen=True)
class FactReveal:
    """One hidden fact as the arena sees it: its bits and its valid codes."""

    known: str
    values: list
    domain: object       # BDD over the value bits: codes inside the domain


class SymbolicArena:
    def __init__(self, enc: Encoding):
        self.enc = enc
        world, dfa, bdd, L = enc.world, enc.automaton, enc.bdd, enc.layout
        stage_step = {}
        for labels in {r.labels for r in world.regions}:
            u = bdd.false
            for q in range(dfa.num_states):
                u |= enc.stage(q) & enc.stage(dfa.step(q, labels), primed=True)
            stage_step[labels] = u
        self.moves: dict[int, object] = {}
        self.optimistic_moves: dict[int, object] = {}
        for e in world.edges:
            step = enc.region(e.source) & enc.region(e.target, primed=True) & stage_step[
                world.labels(e.target)]
            gate = world.gates.get(e)
            exists = optimistic = bdd.true
            if gate is not None:
                f, allowed = gate
                exists = bdd.false
                for v in allowed:
                    exists |= enc.fact_is(f, v)
                optimistic = exists | ~bdd.var(L.known[f]) if allowed else exists
            self.moves[e.cost] = self.moves.get(e.cost, bdd.false) | (step & exists)
            self.optimistic_moves[e.cost] = self.optimistic_moves.get(e.cost, bdd.false) | (
                step & optimistic)
        reveals = [FactReveal(L.known[f], list(L.value[f]),
                              enc.below(L.value[f], len(fact.domain)))
                   for f, fact in enumerate(world.facts)]
        groups: dict[tuple, object] = {}      # the facts a region reveals -> those regions
        for x in world.region_names:
            if world.revealed_at[x]:
                facts = tuple(sorted(world.revealed_at[x]))
                groups[facts] = groups.get(facts, bdd.false) | enc.region(x)
        self._groups = [(where, [reveals[f] for f in facts]) for facts, where in groups.items()]
        self._revealing = bdd.false
        for where, _ in self._groups:
            self._revealing |= where

    def _revealed(self, z, reveal: Callable):
        """z with each fact seen at x revealed as ``reveal(part, fact)`` says, on the part of z
        in the regions that reveal the same facts, a group of them at a time: each step then
        works on a small part of z, and most groups are not in z at all (docs/bench/decisions.md,
        "Reveals by groups of regions")."""
        bdd = self.enc.bdd
        out = z & ~self._revealing
        for where, facts in self._groups:
            part = z & where
            if part != bdd.false:
                for r in facts:
                    part = reveal(part, r)
                out |= part
        return out

    def reveal_all(self, z):
        """{(x, q, K) : every way the facts seen at x may be revealed leads into z}."""
        bdd = self.enc.bdd

        def every(part, r):
            after = bdd.let({r.known: True}, part)
            after = (bdd.forall(r.values, after) if r.domain == bdd.true
                     else bdd.or_forall(~r.domain, after, r.values))
            return bdd.ite(bdd.var(r.known), part, after)
        return self._revealed(z, every) & self.enc.invariant

    def reveal_some(self, z):
        """{(x, q, K) : some way the facts seen at x may be revealed leads into z}."""
        bdd = self.enc.bdd

        def some(part, r):
            after = bdd.and_exists(r.domain, bdd.let({r.known: True}, part), r.values)
            return bdd.ite(bdd.var(r.known), part, after)
        return self._revealed(z, some) & self.enc.invariant

    def seen_in_a_world(self, z):
        """z over (x, q, S, C), S the facts known and C the world's value of every fact (known
        or not, so no invariant), with the facts seen at x added to S: their values are C's,
        there is nothing to quantify."""
        return self._revealed(z, lambda part, r: self.enc.bdd.let({r.known: True}, part))

    def post(self, z, relation):
        """Successors of the non-terminal vertices of z through ``relation`` (over x, q, K,
        x', q'), after the environment's reveal: each fact seen on arrival becomes known, with
        any valid value when it was unknown."""
        enc, bdd = self.enc, self.enc.bdd
        L = enc.layout
        moved = bdd.and_exists(z & self.not_terminal, relation, list(L.x + L.q))

        def any_value(part, r):
            known = bdd.var(r.known)
            return (part & known) | (known & r.domain &
                                     bdd.exist([r.known] + r.values, part & ~known))
        return self._revealed(bdd.let(dict(zip(L.xp + L.qp, L.x + L.q)), moved),
                              any_value) & enc.invariant

    @cached_property
    def every_move(self):
        """The moves of every cost, as one relation."""
        u = self.enc.bdd.false
        for m in self.moves.values():
            u |= m
        return u

    def reachable(self, initial, strategy=None, progress=None):
        """The agent vertices reachable from ``initial``: the arena's reachable part, or the
        part a strategy S(x, q, K, x') visits; ``progress()`` after each round."""
        every = self.every_move if strategy is None else self.every_move & strategy
        return least_fixpoint(initial, lambda z: self.post(z, every), progress)[0]

    def target(self, z, reveal: RevealMode):
        """z seen from the mover: revealed as ``reveal`` says, then renamed to (x', q', K)."""
        if check_reveal(reveal) == "all":
            z = self.reveal_all(z)
        elif reveal == "some":
            z = self.reveal_some(z)
        return self.enc.prime(z)

    def pre(self, z, w: int, reveal: RevealMode = "all", moves=None):
        """The predecessor through the cost-w moves, with this quantifier order:

            Pre_w(Z) = {(x, q, K) not terminal : exists x', q'. Move_w(x, q, K, x', q')
                        and Q values of the facts revealed at x'. Z(x', q', K after them)}

        where Q is "forall" for reveal "all" (CPre_w: the environment answers), "exists" for
        "some" (it cooperates) and absent for "none" (K unchanged: a fixed world)."""
        return self.pre_of_target(self.target(z, reveal), w, moves)

    def pre_of_target(self, target, w: int, moves=None):
        """As ``pre``, from z already seen from the mover (``target``)."""
        moves = self.moves if moves is None else moves
        if w not in moves:
            return self.enc.bdd.false
        u = self.enc.bdd.and_exists(moves[w], target, self.enc.next_vars)
        return u & self.not_terminal

    def into(self, z, w: int, reveal: RevealMode = "all", moves=None):
        """The cost-w moves (x, q, K, x', q') into z themselves, for strategy extraction."""
        return self.into_target(self.target(z, reveal), w, moves)

    def into_target(self, target, w: int, moves=None):
        """As ``into``, from z already seen from the mover (``target``)."""
        moves = self.moves if moves is None else moves
        if w not in moves:
            return self.enc.bdd.false
        return moves[w] & target & self.not_terminal

    @cached_property
    def current_vars(self) -> set[str]:
        """The variables of a set of agent vertices (x, q, K): its support must stay inside."""
        L = self.enc.layout
        return set(L.x + L.q) | set(self.enc.knowledge_vars)

    @cached_property
    def stopping(self):
        """The hopeless vertices of a task where possible (over K alone): no completion of K
        allows the task, so the robot stops there (docs/design.md, "Tasks where possible").
        Each world C sits in the value bits with every fact taken as known; the task is
        possible in C when the start reaches acceptance over C's passages (a backward
        fixpoint over (x, q, C)); K is hopeless when none of its completions is possible.
        Empty for a task owed everywhere."""
        enc, bdd, L = self.enc, self.enc.bdd, self.enc.layout
        world = enc.world
        if not world.where_possible:
            return bdd.false
        domain = bdd.true
        for f, fact in enumerate(world.facts):
            domain &= enc.below(L.value[f], len(fact.domain))
        in_a_world = bdd.let({L.known[f]: True for f in range(len(world.facts))},
                             self.every_move) & domain
        rename = dict(zip(L.x + L.q, L.xp + L.qp))
        done = bdd.exist(list(enc.knowledge_vars), enc.accepting) & domain
        reach, _ = least_fixpoint(done, lambda z: bdd.and_exists(
            in_a_world, bdd.let(rename, z), enc.next_vars))
        q0 = enc.automaton.step(enc.automaton.initial, world.labels(world.start))
        possible = bdd.exist(list(L.x + L.q), reach & enc.region(world.start) & enc.stage(q0))
        for f in range(len(world.facts)):        # some completion of K is possible
            possible = bdd.ite(bdd.var(L.known[f]), possible,
                               bdd.exist(list(L.value[f]), possible))
        return ~possible & enc.invariant_knowledge

    @cached_property
    def terminal(self):
        """Where a play ends: accepting vertices, and hopeless ones where the task is owed
        only where possible."""
        return self.enc.accepting | (self.stopping & self.enc.invariant)

    @cached_property
    def not_terminal(self):
        """The vertices that move on: not terminal."""
        return ~self.terminal & self.enc.invariant

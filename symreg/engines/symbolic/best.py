"""B(K): the least cost, in hindsight, of a strategy that wins in every world, over the worlds
compatible with the knowledge K (docs/design.md, Facts 1 and 3). Returned as layers over K alone:
Bset_b = {K : B(K) <= b}.

B(K) is the least, over the completions C of K (the worlds that agree with K), of B(C): the
cheapest play in the world C through moves that win at the knowledge the robot has when it makes
them (a strategy can follow that play and still win wherever the world turns out otherwise). In
the world C, the robot's knowledge is the set S of facts it has seen, valued as C says. So one
set of backward value layers over (x, q, S, C) gives B(C) for every C at once
(``layers.world_layers``), in the variables of (x, q, K): S in the known bits, C in the value
bits, which here are meaningful where a fact is unknown too. A winning move of the arena is
taken at K = (S, C restricted to S); arriving at x' adds the facts seen there to S.

The layers keep only the (x, q) whose distance from the start, every passage open, is at most
``bound`` - c, where ``bound`` is the plan over ungated passages (it exists, and wins, in every
world): a play that attains some B(C) <= ``bound`` passes nowhere else. Then
Bset_c = {K : some completion of K has B(C) <= c}.
"""

from __future__ import annotations

from dataclasses import dataclass

from symreg.runtime.progress import SILENT, Progress
from symreg.engines.symbolic.arena import SymbolicArena
from symreg.engines.symbolic.distances import distances_from_start, plain_distance
from symreg.engines.symbolic.layers import Layers, world_layers


@dataclass
class BestResponse:
    layers: Layers          # over knowledge variables only
    method: str

    def at(self, b):
        return self.layers.at(b)

    def value_of(self, k_cube):
        return self.layers.value_of(k_cube)

    @property
    def values(self) -> list:
        return self.layers.values


def best_response(arena: SymbolicArena, winning, start, progress: Progress = SILENT
                  ) -> BestResponse:
    """``winning``: the winning region; ``start``: the start region and task stage whatever
    the knowledge."""
    enc, bdd = arena.enc, arena.enc.bdd
    world, L = enc.world, enc.layout
    assert bdd.support(winning) <= arena.current_vars
    assert bdd.support(start) <= set(L.x + L.q)
    moves, domain = world_moves(arena, winning)
    done = bdd.exist(enc.knowledge_vars, enc.accepting) & domain
    at_start = start & domain & bdd.cube({   # knowing exactly what the start shows
        L.known[f]: f in world.revealed_at[world.start] for f in range(len(world.facts))})
    bound = plain_distance(world, enc.automaton)
    inside = None
    if bound is not None:
        near = distances_from_start(enc)
        inside = lambda c: near(bound - c)  # noqa: E731
    with progress.phase("B(K): layers over the worlds, the knowledge gathered in each"):
        layers = world_layers(arena, done, moves, inside, stop=at_start,
                              progress=progress.layer)
    result = Layers(false=bdd.false)
    previous = bdd.false   # over C
    for c, d in zip(layers.values, layers.sets):
        here = bdd.exist(list(L.x + L.q + L.known), d & at_start)
        if here != previous:
            result.values.append(c)
            result.sets.append(result.final | _completed(enc, here & ~previous))
            previous = here
    assert all(bdd.support(u) <= set(enc.knowledge_vars) for u in result.sets)
    return BestResponse(result, "completions")


def world_moves(arena: SymbolicArena, winning) -> tuple[dict, object]:
    """The winning moves by cost over (x, q, S, C, x', q'), each taken at K = (S, C restricted
    to S); and C's domain, every fact's code inside its domain whether known or not."""
    enc, bdd, L = arena.enc, arena.enc.bdd, arena.enc.layout
    domain = bdd.true
    for f, fact in enumerate(enc.world.facts):
        domain &= enc.below(L.value[f], len(fact.domain))
    as_known = {v: bdd.var(v) & bdd.var(L.known[f])
                for f in range(len(enc.world.facts)) for v in L.value[f]}
    return ({w: bdd.let(as_known, arena.into(winning, w, "all")) & domain for w in arena.moves},
            domain)


def _completed(enc, worlds):
    """{K : some completion of K is in ``worlds``} (a set over C in the value bits). A door
    fact K does not know is taken open (its one bit set): the worlds are upward closed in
    opened doors, since a door that opens only adds passages (Fact 3); any other fact is
    quantified, and so is every door of a task where possible, where an open door may also
    make a world possible whose best response costs more."""
    bdd, L = enc.bdd, enc.layout
    substituted = () if enc.world.where_possible else tuple(
        f for f, fact in enumerate(enc.world.facts) if fact.kind == "door")
    u = bdd.let({L.value[f][0]: bdd.var(L.value[f][0]) | ~bdd.var(L.known[f])
                 for f in substituted}, worlds)
    for f, fact in enumerate(enc.world.facts):
        if f not in substituted:
            k = bdd.var(L.known[f])
            u = bdd.ite(k, u, bdd.exist(list(L.value[f]), u))
    return u & enc.invariant_knowledge

"""B(K): the least cost, in hindsight, of a strategy that wins in every world, over the worlds
compatible with the knowledge K (docs/design.md, Facts 1 and 3). Returned as layers over K alone:
Bset_b = {K : B(K) <= b}.

Two exact ways, and the engine says which one it used (``b_method``):

- ``fact3`` (worlds whose facts are all doors): winning is monotone in the order
  unknown < closed < open, so B(K) = opt_W(T_opt(K)), the best winning play in the world that
  opens every door K does not know. It is bracketed by two fixed-world shortest paths with K as
  a static parameter: B_fast drops the winning-move restriction (a lower bound), B_up keeps
  only the moves that win even when the robot knows no more than what it sees where it stands
  and at the start (an upper bound, by monotonicity). Where the two agree for every K, both
  equal B. The cost grows with the BDDs, not with the number of knowledge sets.
- ``forward`` (any world, patterns too, and door worlds whose bounds differ): cooperative
  forward layers over the knowledge gathered along plays through winning moves,
  F_c = {(x, q, K_u) reached with cost <= c}, then Bset_c = {K : some accepting K_u in F_c is
  compatible with K}. A vertex reached with cost c is kept only where c + d_opt is at most an
  upper bound of every B(K) (the plan over ungated passages; in door worlds also the largest
  B_up): no play through it attains a B(K).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..progress import SILENT, Progress
from .arena import SymbolicArena
from .envelope import plain_distance
from .layers import Layers, forward_layers, value_layers


@dataclass
class BestResponse:
    layers: Layers          # over knowledge variables only
    method: str
    optimistic: Layers  # d_opt(x, q, K) over the passages some completion of K has

    def at(self, b):
        return self.layers.at(b)

    def value_of(self, k_cube):
        return self.layers.value_of(k_cube)

    @property
    def values(self) -> list:
        return self.layers.values


def best_response(arena: SymbolicArena, winning, initial, start,
                  progress: Progress = SILENT) -> BestResponse:
    """``initial``: the start's vertices after its revelations; ``start``: the start region
    and task stage whatever the knowledge."""
    enc, bdd = arena.enc, arena.enc.bdd
    assert bdd.support(winning) | bdd.support(initial) <= arena.current_vars
    assert bdd.support(start) <= set(enc.layout.x + enc.layout.q)
    result = None
    doors = all(f.kind == "door" for f in enc.world.facts)
    with progress.phase("B(K): lower bound, distances with unknown "
                        + ("doors open" if doors else "facts favourable")):
        optimistic = _distances(arena, arena.optimistic_moves, progress.layer)
    bound = plain_distance(enc.world, enc.automaton)   # every B(K) is at most that
    if doors:
        fast = _at_start(arena, optimistic, start)
        with progress.phase("B(K): upper bound, distances through moves that win"):
            up = _at_start(arena, _distances(arena, _winning_where_standing(arena, winning),
                                             progress.layer), start)
        if fast.values == up.values and all(a == b for a, b in zip(fast.sets, up.sets)):
            result = BestResponse(fast, "fact3", optimistic)
        elif up.final == enc.invariant_knowledge:   # and at most the largest B_up
            bound = up.values[-1] if bound is None else min(bound, up.values[-1])
    if result is None:
        inside = None if bound is None else _worth_following(optimistic, bound)
        with progress.phase("B(K): forward layers over the knowledge gathered"):
            result = BestResponse(_forward(arena, winning, initial, inside, progress.layer),
                                  "forward", optimistic)
    assert all(bdd.support(u) <= set(enc.knowledge_vars) for u in result.layers.sets)
    return result


def _distances(arena: SymbolicArena, moves, progress=None) -> Layers:
    """The shortest distance to acceptance from every (x, q, K), with K a static parameter."""
    return value_layers(arena, lambda c: arena.enc.accepting, [0], reveal="none", moves=moves,
                        progress=progress)


def _at_start(arena: SymbolicArena, dist: Layers, start) -> Layers:
    """The distances from the start, over K alone."""
    enc = arena.enc
    over_k = Layers(false=enc.bdd.false)
    previous = enc.bdd.false
    for c, d in zip(dist.values, dist.sets):
        u = enc.bdd.exist(list(enc.layout.x + enc.layout.q), d & start) & enc.invariant_knowledge
        if u != previous:
            over_k.values.append(c)
            over_k.sets.append(u)
            previous = u
    return over_k


def _winning_where_standing(arena: SymbolicArena, winning) -> dict:
    """Per cost, the moves of T_opt(K) that win at (x, q, K_x), where K_x keeps of T_opt(K)
    only the facts seen at x and at the start: a vertex the robot really reaches knows at least
    that much, so by monotonicity these moves win there too."""
    enc, bdd, world = arena.enc, arena.enc.bdd, arena.enc.world
    L = enc.layout
    at_start = set(world.revealed_at[world.start])
    groups: dict[frozenset, object] = {}
    for x in world.region_names:
        seen = frozenset(at_start | set(world.revealed_at[x]))
        groups[seen] = groups.get(seen, bdd.false) | enc.region(x)
    result = {}
    for w in arena.moves:
        winning_moves = arena.into(winning, w, "all")
        u = bdd.false
        for seen, where in groups.items():
            substitution = {}
            for f in range(len(world.facts)):
                if f in seen:   # known, with its optimistic value (open when unknown in K)
                    substitution[L.known[f]] = bdd.true
                    substitution[L.value[f][0]] = bdd.var(L.value[f][0]) | ~bdd.var(L.known[f])
                else:
                    substitution[L.known[f]] = bdd.false
                    substitution[L.value[f][0]] = bdd.false
            u |= where & bdd.let(substitution, winning_moves & where)
        result[w] = u & enc.invariant_knowledge
    return result


def _worth_following(optimistic: Layers, bound):
    """c -> the vertices a play that has cost c may pass on its way to a B(K) <= ``bound``:
    g + d_opt(v) <= B(K), since the rest of the play is a path of a world compatible with the
    knowledge at v, whose passages are among those d_opt takes."""
    return lambda c: optimistic.at(bound - c)


def _forward(arena: SymbolicArena, winning, initial, inside=None, progress=None) -> Layers:
    enc, bdd = arena.enc, arena.enc.bdd
    moves = {w: arena.into(winning, w, "all") for w in arena.moves}  # winning moves only
    seed = initial & winning
    reached = forward_layers(arena, seed, moves, inside, progress)
    result = Layers(false=bdd.false)
    previous = bdd.false
    for c, f in zip(reached.values, reached.sets):
        ends = bdd.exist(list(enc.layout.x + enc.layout.q), f & enc.accepting)
        u = _compatible_with(arena, ends)
        if u != previous:
            result.values.append(c)
            result.sets.append(u)
            previous = u
    return result


def _compatible_with(arena: SymbolicArena, ends):
    """{K : some K_u in ends agrees with K wherever both know a fact}, fact by fact in place."""
    enc, bdd = arena.enc, arena.enc.bdd
    L = enc.layout
    u = ends
    for f in range(len(enc.world.facts)):
        k, values = L.known[f], list(L.value[f])
        any_u = bdd.exist([k] + values, u)
        unknown_u = bdd.exist(values, bdd.let({k: False}, u))
        u = (~bdd.var(k) & any_u) | (bdd.var(k) & (u | unknown_u))
    return u & enc.invariant_knowledge

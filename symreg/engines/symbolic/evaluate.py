"""Exact evaluation of a positional strategy S(x, q, K, x') (docs/design.md, Fact 1), symbolically.

The games where the agent has no choice but S's: the regret layers (terminal payoff -B(K)),
the worst case (payoff 0, the environment maximising) and the best case (the environment
cooperating), all on the vertices S visits, whose values only depend on each other. A witness
play keeps the value at every reveal; a failing strategy is followed where it fails.
"""

from __future__ import annotations

from symreg.model import Knowledge
from symreg.play import walk
from symreg.reason import ending
from symreg.result import Evaluation, Witness
from symreg.engines.symbolic.layers import Layers, value_layers


def evaluate(engine, strategy) -> Evaluation:
    """The progress bars of the worst and best case run over known ranges: a play costs at
    most its regret plus its world's B, and the best case is at most the worst."""
    arena, enc, initial, progress = engine.arena, engine.enc, engine.initial, engine.progress
    with progress.phase("evaluation: the strategy's vertices", unit="rounds"):
        visited = arena.reachable(initial, strategy.moves, progress=progress.round)
    moves = {w: m & strategy.moves & visited for w, m in arena.moves.items()}
    terminal, values = engine.regret_terminal()
    with progress.phase("evaluation: regret layers"):
        regret = value_layers(arena, lambda c: terminal(c) & visited, values, moves=moves,
                              stop=initial, progress=progress.layer)
    if (initial & ~regret.final) != enc.bdd.false:
        return Evaluation(False, None, None, None, None, _failure(engine, strategy, regret.final))
    ends = arena.terminal & visited    # a stop where the task is impossible counts its cost
    with progress.phase("evaluation: worst case",
                        span=(0, regret.values[-1] + max(engine.best.values, default=0))):
        worst = value_layers(arena, lambda c: ends, [0], moves=moves, stop=initial,
                             progress=progress.layer)
    with progress.phase("evaluation: best case", span=(0, worst.values[-1])):
        best = value_layers(arena, lambda c: ends, [0], reveal="some", moves=moves,
                            stop=initial, progress=progress.layer)
    best_case = min(best.value_of(enc.knowledge(k) & engine.start_vertex())
                    for k in _initial_knowledges(engine))
    return Evaluation(True, regret.values[-1], worst.values[-1], best_case,
                      _witness(engine, strategy, regret))


def _initial_knowledges(engine) -> list[Knowledge]:
    world = engine.world
    return list(world.reveal(world.no_knowledge, world.start))


def _value(engine, layers: Layers, x: str, q: int, k: Knowledge):
    return layers.value_of(engine.enc.vertex(x, q, k))


def _witness(engine, strategy, regret: Layers) -> Witness:
    """A play attaining the regret: the environment keeps the value at each reveal."""
    world = engine.world
    w = walk(world, engine.dfa, strategy.choose, lambda k, x, q: max(
        world.reveal(k, x), key=lambda k2: _value(engine, regret, x, q, k2)))
    if w.ending != "done":     # stopped where the task is impossible: B is 0 there
        return Witness.of(world, world.most_open(w.end[2]), w.path, w.cost, 0, stopped=True)
    b = engine.best.value_of(engine.enc.knowledge(w.end[2]))
    return Witness.of(world, _completion(engine, w.end[2]), w.path, w.cost, b)


def _completion(engine, k: Knowledge) -> tuple[int, ...]:
    """A whole world compatible with k whose best response costs B(k): symbolically, every
    fact k does not know is fixed in turn to the largest value that keeps B at B(k) (for door
    worlds this is T_opt(k), Fact 3). Canonical, so both backends give the same world."""
    world, best, enc = engine.world, engine.best, engine.enc
    b = best.value_of(enc.knowledge(k))
    worlds = best.at(b) & enc.invariant_knowledge
    values = list(k)
    for f, v in enumerate(k):
        if v is None:
            values[f] = next(u for u in reversed(range(len(world.facts[f].domain)))
                             if (worlds & enc.fact_is(f, u)) != enc.bdd.false)
        worlds &= enc.fact_is(f, values[f])
    return tuple(values)


def _failure(engine, strategy, safe) -> str:
    """Follow the strategy where the environment keeps it outside the set where it surely
    succeeds, until it stops or repeats a vertex."""
    world, enc = engine.world, engine.enc
    w = walk(world, engine.dfa, strategy.choose, lambda k, x, q: next(
        k2 for k2 in world.reveal(k, x) if (enc.vertex(x, q, k2) & ~safe) != enc.bdd.false))
    assert w.ending != "done", "a play outside the safe set does not get the task done"
    return ending(world, w.end[0], w.end[2], looped=w.ending == "looped")

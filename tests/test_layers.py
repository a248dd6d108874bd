"""The symbolic layer functions: they refuse a reveal mode they do not know (a typo used to mean
"none", planning in a fixed world, silently), and the layers over the worlds step each vertex
once."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings

from symreg.parser import load, parse
from symreg.printer import to_srg
from symreg.symbolic import SymbolicEngine
from symreg.symbolic.best import world_moves
from symreg.symbolic.layers import _layered, extract, value_layers, world_layers
from worlds import worlds

MOTIVATING = Path(__file__).resolve().parent.parent / "specs" / "motivating.srg"


@pytest.fixture(scope="module")
def engine():
    return SymbolicEngine(load(MOTIVATING))


@pytest.mark.parametrize("call", [
    lambda e: value_layers(e.arena, lambda c: e.enc.accepting, [0], reveal="al"),
    lambda e: extract(e.arena, value_layers(e.arena, lambda c: e.enc.accepting, [0]),
                      reveal="any"),
    lambda e: e.arena.pre(e.enc.accepting, 0, reveal="ALL"),
], ids=["value_layers", "extract", "pre"])
def test_unknown_reveal_mode_is_refused(engine, call):
    with pytest.raises(ValueError, match="unknown reveal mode"):
        call(engine)


@pytest.mark.parametrize("reveal", ["all", "some", "none"])
def test_every_mode_gives_layers_over_current_variables(engine, reveal):
    layers = value_layers(engine.arena, lambda c: engine.enc.accepting, [0], reveal=reveal)
    assert layers.values[0] == 0 and layers.final != engine.bdd.false
    for u in layers.sets:
        assert engine.bdd.support(u) <= engine.arena.current_vars


# The start reaches a at cost 0 and the goal through it at 3 (directly at 5): a enters layer 0
# by a zero-cost move, after the layer's first iterate.
ZERO_COST = parse("""world zero
region s, a
region g : goal
start s
edge s -> a cost 0
edge a -> g cost 3
edge s -> g cost 5
task "F goal"
""", "zero.srg").world


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck),
          database=None)
@given(worlds(max_regions=6, max_doors=3, patterns=True, max_cost=4))
@example(ZERO_COST)
def test_world_layers_step_each_ring_once(world):
    """The layers over the worlds step only the vertices that entered at c - w into layer c;
    stepping the whole layer D_{c-w} each time, the definition, gives the same layers
    (zero-cost moves, doors and successor patterns included)."""
    engine = SymbolicEngine(parse(to_srg(world), "<random>"))
    arena, enc, bdd = engine.arena, engine.enc, engine.bdd
    moves, domain = world_moves(arena, engine.winning)
    done = bdd.exist(enc.knowledge_vars, enc.accepting) & domain
    rings = world_layers(arena, done, moves)
    whole = _layered(arena, moves, lambda c: done, [0],
                     seen=lambda z: enc.prime(arena.seen_in_a_world(z)),
                     step=lambda target, w: bdd.and_exists(moves[w], target, enc.next_vars))
    assert rings.values == whole.values
    assert all(a == b for a, b in zip(rings.sets, whole.sets))

"""The envelope (``symbolic.envelope``): every vertex an optimal strategy visits is inside it,
and the layers restricted to it give the same values and the same strategy as the whole
arena's. (The cut of B(K)'s layers is checked in test_best.py.)"""

from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st

from symreg.engines.explicit import ExplicitEngine
from symreg.worlds.generate import city
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.engines.symbolic import SymbolicEngine
from symreg.engines.symbolic.envelope import envelope
from helpers import outcome, reached
from worlds import BINDING, shortcut_world, worlds

TIE_BREAKS = ("none", "worst-case", "best-case")


def check_envelope(spec) -> None:
    explicit = ExplicitEngine(spec)
    inside = SymbolicEngine(spec)
    whole = SymbolicEngine(spec, envelope=False)
    for method in ("exact", "worst-case"):
        p = (envelope(inside.arena, inside.best, lambda: inside.optimistic,
                      regret=method == "exact") if inside.best else None)
        for tie_break in TIE_BREAKS:
            ref = explicit.solve(method, tie_break)
            got, full = inside.solve(method, tie_break), whole.solve(method, tie_break)
            assert outcome(got) == outcome(full) == outcome(ref), (method, tie_break)
            if ref.strategy is None:
                continue
            doors = all(f.kind == "door" for f in spec.world.facts)
            assert got.stats["envelope"] == doors and not full.stats["envelope"]
            for v in reached(explicit, ref.strategy.choose):
                assert not doors or inside.enc.vertex(*v) & p != inside.bdd.false, v
                assert got.strategy.choose(v) == full.strategy.choose(v), (method, tie_break, v)
            if got.evaluation.winning:
                assert got.evaluation.witness == full.evaluation.witness


DOOR_WORLDS = st.booleans().flatmap(lambda chain: worlds(
    max_regions=6, max_doors=4, patterns=False, max_cost=12, max_environments=0, chain=chain))


@settings(max_examples=150)
@given(DOOR_WORLDS)
def test_optimal_strategies_stay_inside_the_envelope(world):
    """Random door worlds: zero-cost edges, metric costs, dense doors, unwinnable ones."""
    check_envelope(parse(to_srg(world), "doors.srg"))


def test_envelope_in_binding_and_shortcut_worlds():
    """Where winning binds B(K) and where a cheap uncertain door competes with a sure route."""
    for name, text in BINDING.items():
        check_envelope(parse(text, f"{name}.srg"))
    for seed in range(60):
        check_envelope(parse(to_srg(shortcut_world(random.Random(seed))), f"s{seed}.srg"))


def test_no_envelope_with_successor_patterns():
    """The bounds are Fact 3's, for doors: with a pattern the layers span the arena."""
    text = """world w
region a
region b : goal
region c
start a
edge a -> b cost 3
edge a -> c cost 1
edge c -> b cost 1
edge c -> a cost 1
successors c : {b} | {a}
task "F goal"
"""
    engine = SymbolicEngine(parse(text, "pattern.srg"))
    assert envelope(engine.arena, engine.best, lambda: engine.optimistic, regret=True) is None
    assert engine.solve("exact").stats["envelope"] is False


def test_envelope_leaves_out_part_of_a_city():
    """On a city the envelope leaves reachable vertices out: far streets, or knowledge that
    makes them a detour, cannot be on an optimal play."""
    spec = parse(to_srg(city(size=4, doors=6, seed=0)), "city.srg")
    engine = SymbolicEngine(spec)
    p = envelope(engine.arena, engine.best, lambda: engine.optimistic, regret=True)
    vertices = list(ExplicitEngine(spec).arena.moves)
    inside = [v for v in vertices if engine.enc.vertex(*v) & p != engine.bdd.false]
    assert 0 < len(inside) < len(vertices)

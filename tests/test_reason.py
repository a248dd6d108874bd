"""One reason for an unwinnable world, from the world alone, the same for every engine.

``impossibility`` is checked against the brute force's per-world feasibility (the least cost
of any path in each world, inf when there is none) on random worlds with doors and patterns.
"""

from __future__ import annotations

import math

from hypothesis import event, given, settings

from bruteforce import BruteForce
from symreg.api import make_engine
from symreg.engines.base import EngineOptions
from symreg.engines.explicit import ExplicitEngine
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.reason import impossibility, unwinnable_reason
from symreg.engines.symbolic import SymbolicEngine
from worlds import worlds


def agrees(values: tuple[int, ...], facts: dict[int, int]) -> bool:
    return all(values[f] == v for f, v in facts.items())


@settings(max_examples=200)
@given(worlds(min_regions=2, max_regions=5, max_doors=3, max_environments=0, chain=True,
              tasks=("F a", "F a & F b", "(!b U a) & F b", "F(a & F b)", "X F a")))
def test_impossibility_against_bruteforce(world):
    spec = parse(to_srg(world), "<random>")
    world = spec.world
    brute = BruteForce(world, spec.automaton)
    feasible = {t: not math.isinf(c) for t, c in zip(brute.environments, brute.unrestricted_opt())}
    facts = impossibility(world, spec.automaton)
    if facts is None:
        event("possible everywhere")
        assert all(feasible.values())
        if not brute.winnable:
            event("defeated through what it shows")
            assert world.patterns  # a door-only world is won by the all-closed world's path
        return
    event("impossible everywhere" if facts == {} else "impossible somewhere")
    assert not brute.winnable
    assert not any(ok for t, ok in feasible.items() if agrees(t, facts))
    for f in facts:  # each fact given is needed
        rest = {g: v for g, v in facts.items() if g != f}
        assert any(ok for t, ok in feasible.items() if agrees(t, rest))


@settings(max_examples=80)
@given(worlds(max_regions=4, max_doors=2, max_environments=0))
def test_reason_identical_across_engines(world):
    spec = parse(to_srg(world), "<random>")
    engines = [ExplicitEngine(spec), SymbolicEngine(spec, EngineOptions(backend="cudd")),
               SymbolicEngine(spec, EngineOptions(backend="autoref")), make_engine(spec, "search")]
    winnable = {e.winnable for e in engines}
    assert len(winnable) == 1
    solutions = [e.solve(m) for e in engines for m in ("exact", "optimistic")]
    reasons = {s.reason for s in solutions}
    if winnable.pop():
        event("winnable")
        assert reasons == {None}
        assert len({s.evaluation.regret for s in solutions if s.method == "exact"}) == 1
    else:
        event("unwinnable")
        assert reasons == {unwinnable_reason(spec.world, spec.automaton)}


def test_impossible_everywhere_is_said_so():
    """A task whose first region is wrong: no environment helps, so none is named."""
    spec = parse('region s\nregion g : a\nstart s\ndoor d : s -> g cost 1\ntask "a"\n', "<t>")
    assert SymbolicEngine(spec).solve("exact").reason == (
        "the task cannot be done in any environment: no path from s does it, whatever is hidden")


LATE = """
region s
region k1 : a
region k2 : c
region p
region x : b
region y : d
start s
edge s -> k1 cost 1
edge s -> k2 cost 1
edge k1 -> p cost 1
edge k2 -> p cost 1
edge p -> x cost 1
edge p -> y cost 1
successors p : {x} | {y}
task "(F a & F b) | (F c & F d)"
"""


def test_defeated_through_what_it_shows():
    """Possible in both worlds, but the robot must choose k1 or k2 before p shows which."""
    spec = parse(LATE, "<late>")
    assert impossibility(spec.world, spec.automaton) is None
    reasons = {e.solve("exact").reason
               for e in (ExplicitEngine(spec), SymbolicEngine(spec), make_engine(spec, "search"))}
    assert reasons == {unwinnable_reason(spec.world, spec.automaton)}
    assert "can be done in every environment" in reasons.pop()

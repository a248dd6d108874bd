"""The symbolic engine, on both BDD backends, against the explicit reference engine.

Every method must give identical exactly-evaluated values, and the strategies must be the same
moves at every vertex they reach (both engines break ties by the same canonical rule); the
symbolic evaluation of a strategy must equal the explicit evaluation of the same strategy.
"""

from __future__ import annotations

import random
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from symreg.engines.base import EngineOptions
from symreg.engines.explicit import ExplicitEngine
from symreg.engines.explicit.evaluate import evaluate
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from symreg.api import METHODS
from symreg.engines.symbolic import SymbolicEngine
from test_best import binds
from worlds import BINDING, shortcut_world, worlds

SPECS = sorted(Path(__file__).resolve().parent.parent.joinpath("specs").glob("*.srg"))
BACKENDS = ("cudd", "autoref")

def outcome(solution) -> tuple:
    ev = solution.evaluation
    if ev is None:
        return (solution.winnable,)
    return (solution.winnable, ev.winning, ev.regret, ev.worst_case_cost, ev.best_case_cost)


def reached(engine: ExplicitEngine, choose) -> set:
    """The arena vertices a strategy visits in some world."""
    arena = engine.arena
    seen, todo = set(), list(arena.initial)
    while todo:
        v = todo.pop()
        if v in seen or arena.accepting(v):
            continue
        seen.add(v)
        m = next((m for m in arena.moves[v] if m.target == choose(v)), None)
        if m is not None:
            todo.extend(m.outcomes)
    return seen


def check_agree(spec) -> None:
    explicit = ExplicitEngine(spec)
    symbolic = {b: SymbolicEngine(spec, EngineOptions(backend=b)) for b in BACKENDS}
    for method in METHODS:
        ref = explicit.solve(method)
        for backend, engine in symbolic.items():
            got = engine.solve(method)
            assert outcome(got) == outcome(ref), (method, backend, to_srg(spec.world))
            if ref.strategy is None:
                continue
            assert got.stats["b_method"] == "completions"
            if method == "paper":
                assert got.claimed_regret == ref.claimed_regret, (backend, to_srg(spec.world))
                assert got.stats["iterations"] == ref.stats["iterations"]
            # the same moves wherever the strategy goes
            for v in reached(explicit, ref.strategy.choose):
                assert got.strategy.choose(v) == ref.strategy.choose(v), (method, backend, v)
            # the symbolic evaluation equals the explicit evaluation of the symbolic strategy
            again = evaluate(explicit.arena, explicit.best, got.strategy.choose)
            assert (again.winning, again.regret, again.worst_case_cost, again.best_case_cost) == (
                got.evaluation.winning, got.evaluation.regret, got.evaluation.worst_case_cost,
                got.evaluation.best_case_cost)
            if got.evaluation.winning:
                w = got.evaluation.witness
                assert w.cost - w.best_response_cost == got.evaluation.regret
                assert w == ref.evaluation.witness, (method, backend, to_srg(spec.world))  # one rule
                assert set(w.seen) == {f.name for f in spec.world.facts
                                       if f.revealed_at & set(w.path)}
            # every named environment: the same run, the same best response
            for env in spec.world.environments:
                assert (engine.run(got.strategy, env.values, env.name)
                        == explicit.run(ref.strategy, env.values, env.name))


@pytest.mark.parametrize("path", SPECS, ids=[p.stem for p in SPECS])
def test_specs_agree(path):
    check_agree(load(path))


@pytest.mark.parametrize("name", sorted(BINDING))
def test_binding_worlds(name):
    check_agree(parse(BINDING[name], f"{name}.srg"))


def test_trap_regret_is_exact():
    """In `trap` the best response never enters the room (it could be stuck there), so it
    costs 10 in every world and the safe strategy has regret 0; the optimistic B would
    claim 2 and regret 8."""
    spec = parse(BINDING["trap"], "trap.srg")
    engine = SymbolicEngine(spec)
    assert binds(engine)
    solution = engine.solve("exact")
    assert solution.evaluation.regret == 0
    assert solution.evaluation.worst_case_cost == 10


# half of the worlds get a known two-way chain through all regions, so that many are winnable
RANDOM = st.booleans().flatmap(lambda chain: worlds(max_regions=5, max_doors=3,
                                                    max_environments=1, chain=chain))


@settings(max_examples=200)
@given(RANDOM)
def test_random_worlds_agree(world):
    spec = parse(to_srg(world), "random.srg")
    engine = SymbolicEngine(spec)
    event("winnable" if engine.winnable else "not winnable")
    if engine.best:
        event(f"B by {engine.best.method}")
    event("patterns" if world.patterns else "doors only")
    check_agree(spec)


def test_shortcut_worlds_agree():
    """Seeded shortcut worlds (cheap uncertain doors beside an expensive known route): unlike
    the broad worlds, many of them have a positive regret and a binding restriction."""
    check_shortcut_worlds(range(100), positive=4)


@pytest.mark.slow
def test_more_shortcut_worlds_agree():
    check_shortcut_worlds(range(100, 600), positive=20)


def check_shortcut_worlds(seeds, positive: int) -> None:
    seen: Counter[str] = Counter()
    for seed in seeds:
        world = shortcut_world(random.Random(seed))
        spec = parse(to_srg(world), f"shortcut{seed}.srg")
        try:
            check_agree(spec)
        except AssertionError as error:
            raise AssertionError(f"seed {seed}:\n{to_srg(world)}") from error
        engine = ExplicitEngine(spec)
        if engine.winnable:
            regret = engine.solve("exact").evaluation.regret
            seen["regret > 0" if regret else "regret 0"] += 1
    assert seen["regret > 0"] >= positive and seen["regret 0"] >= 10, seen


@pytest.mark.slow
@settings(max_examples=3000)
@given(st.booleans().flatmap(lambda chain: worlds(max_regions=6, max_doors=4,
                                                  max_environments=1, chain=chain)))
def test_random_worlds_agree_slow(world):
    check_agree(parse(to_srg(world), "random.srg"))

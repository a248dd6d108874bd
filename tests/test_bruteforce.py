"""The explicit engine against a brute force over every strategy and every world.

On random tiny worlds: ``exact`` attains the brute-force minimum regret of eq. (6); the other
methods never beat it; every reported evaluation (regret, worst- and best-case cost, witness) is
what simulating the returned strategy in every world gives; the worst-case planner attains the
brute-force min-max cost. Then the brute force on the named worlds of tests/worlds.py (the
engines' values on them: test_engine_suite.py).
"""

from __future__ import annotations

import random
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import assume, event, given, note, settings
from hypothesis import strategies as st

from bruteforce import BruteForce
from symreg.engines.explicit import ExplicitEngine
from symreg.model import World
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from worlds import SHORTCUT_TASKS as TASKS
from worlds import SECOND_ROUTE, TRAP, TWO_DOORS, shortcut_world, worlds

METHODS = ("exact", "paper", "worst-case", "optimistic")
SPECS = Path(__file__).resolve().parent.parent / "specs"


# ----- random worlds ---------------------------------------------------------------------------
shortcut_worlds = st.randoms(use_true_random=False).map(shortcut_world)
broad_worlds = worlds(min_regions=2, max_regions=5, max_doors=3, max_environments=0,
                      tasks=TASKS, coordinates=False, name="broad")


# ----- the checks ------------------------------------------------------------------------------
def values_of(world: World, description: dict[str, str]) -> tuple[int, ...]:
    return tuple(f.domain.index(description[f.name]) for f in world.facts)


def check_against_bruteforce(world: World) -> list[str]:
    """Every check on one world; returns what happened (for statistics)."""
    spec = parse(to_srg(world), "<random>")
    world = spec.world
    events = []
    brute = BruteForce(world, spec.automaton)
    engine = ExplicitEngine(spec)
    solutions = {m: engine.solve(m) for m in METHODS}
    assert engine.winnable == brute.winnable
    if not brute.winnable:
        assert brute.regret is None and brute.opt is None
        for s in solutions.values():
            assert not s.winnable and s.evaluation is None and s.strategy is None and s.reason
        return ["unwinnable"]
    regret = brute.regret
    events.append("regret > 0" if regret > 0 else "regret 0")
    opt = brute.opt
    if opt != brute.unrestricted_opt():
        events.append("best response restricted")  # the winning-move restriction binds
    assert solutions["exact"].evaluation.regret == regret
    assert solutions["worst-case"].evaluation.worst_case_cost == brute.min_max_cost
    for method, s in solutions.items():
        ev = s.evaluation
        verdict = brute.judge(s.strategy.choose)
        # the evaluation is what simulating the strategy in every world gives
        assert (ev.winning, ev.regret, ev.worst_case_cost, ev.best_case_cost) == (
            verdict.winning, verdict.regret, verdict.worst_case_cost, verdict.best_case_cost)
        if not ev.winning:
            assert method == "optimistic", f"{method} does not guarantee the task: {ev.failure}"
            assert ev.failure and ev.witness is None
            events.append("optimistic fails")
            continue
        assert ev.regret >= regret
        if ev.regret > regret:
            events.append(f"{method} worse than exact")
        # the witness world attains the regret
        w = ev.witness
        t = values_of(world, w.environment)
        play = brute.play(s.strategy.choose, t)
        assert (play.path, play.cost) == (w.path, w.cost)
        assert w.best_response_cost == opt[brute.index[t]]
        assert w.cost - w.best_response_cost == ev.regret
        # it lists the facts its play sees; the others do not change the play (Fact 1)
        seen = {f.name for f in world.facts if f.revealed_at & set(w.path)}
        assert set(w.seen) == seen and w.revealed == {n: w.environment[n] for n in seen}
        assert w.unseen_doors + w.unseen_patterns == len(world.facts) - len(seen)
        for other in brute.environments:
            if all(other[i] == t[i] for i, f in enumerate(world.facts) if f.name in seen):
                assert brute.play(s.strategy.choose, other).path == w.path
        # runs in every world: the same paths and costs, and the right cost in hindsight
        for t, p in zip(brute.environments, verdict.plays):
            run = engine.run(s.strategy, t)
            assert (run.reached, run.path, run.cost) == (True, p.path, p.cost)
            assert run.best_response_cost == opt[brute.index[t]]
    return events


def check_property(world: World) -> None:
    note(to_srg(world))
    for e in check_against_bruteforce(world):
        event(e)




@settings(max_examples=300)
@given(shortcut_worlds)
def test_shortcut_worlds_match_bruteforce(world):
    check_property(world)


@settings(max_examples=300)
@given(broad_worlds)
def test_broad_worlds_match_bruteforce(world):
    assume(world.environment_count <= 64)
    check_property(world)


@pytest.mark.slow
@settings(max_examples=3000)
@given(shortcut_worlds)
def test_shortcut_worlds_match_bruteforce_slow(world):
    check_property(world)


@pytest.mark.slow
@settings(max_examples=3000)
@given(broad_worlds)
def test_broad_worlds_match_bruteforce_slow(world):
    assume(world.environment_count <= 64)
    check_property(world)


def test_seeded_sweep_of_shortcut_worlds():
    """1500 shortcut worlds from seeds 0..1499, outside hypothesis: its draws favour simple
    values, and this gives several times more positive-regret worlds than the 300 examples.
    Also guards the generator: it must keep producing worlds where uncertainty matters."""
    seen: Counter[str] = Counter()
    for seed in range(1500):
        world = shortcut_world(random.Random(seed))
        try:
            seen.update(check_against_bruteforce(world))
        except AssertionError as error:
            raise AssertionError(f"seed {seed}:\n{to_srg(world)}") from error
    assert seen["regret > 0"] >= 60 and seen["unwinnable"] >= 100, seen
    assert seen["best response restricted"] >= 10 and seen["paper worse than exact"] >= 1, seen


# ----- named worlds ----------------------------------------------------------------------------
# Every engine's values on these worlds are checked in test_engine_suite.py; here the brute
# force is checked against the same hand derivations (tests/worlds.py), including what only it
# can tell: the best response without the winning-move restriction.
def brute_of(text: str) -> BruteForce:
    spec = parse(text)
    return BruteForce(spec.world, spec.automaton)


def test_bruteforce_on_the_motivating_example():
    spec = load(SPECS / "motivating.srg")
    brute = BruteForce(spec.world, spec.automaton)
    assert brute.opt == [10, 3] and brute.regret == 2 and brute.min_max_cost == 10


def test_bruteforce_on_the_second_route():
    brute = brute_of(SECOND_ROUTE)
    assert brute.opt == [12, 7] and brute.regret == 3
    paper = ExplicitEngine(parse(SECOND_ROUTE)).solve("paper")
    assert brute.judge(paper.strategy.choose).regret == 5
    assert brute_of(SECOND_ROUTE.replace("edge r0 <-> r3 cost 6\n", "")).regret == 3


def test_bruteforce_on_two_doors():
    brute = brute_of(TWO_DOORS)
    assert brute.opt == [11, 10, 3, 3]  # (d0, d1) = cc, co, oc, oo
    assert brute.regret == 6
    paper = ExplicitEngine(parse(TWO_DOORS)).solve("paper")
    assert brute.judge(paper.strategy.choose).regret == 8


def test_bruteforce_best_response_restricted_to_winning_moves():
    brute = brute_of(TRAP)
    both_open = brute.index[(1, 1)]  # (e, d)
    assert brute.opt[both_open] == 8 and brute.unrestricted_opt()[both_open] == 2
    assert brute.regret == 2 and brute.regret_against(brute.unrestricted_opt()) == 6
    optimistic = ExplicitEngine(parse(TRAP)).solve("optimistic")
    assert not brute.judge(optimistic.strategy.choose).winning

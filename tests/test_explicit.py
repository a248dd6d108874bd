"""The explicit engine against a brute force over every strategy and every world (issue 3).

On random tiny worlds: ``exact`` attains the brute-force minimum regret of eq. (6); the other
methods never beat it; every reported evaluation (regret, worst- and best-case cost, witness) is
what simulating the returned strategy in every world gives; the worst-case planner attains the
brute-force min-max cost. Then named worlds: the paper's motivating example, two worlds where
Algorithm 1 returns a strategy with more regret than the optimum, and one where the best
response's restriction to winning moves decides the answer.
"""

from __future__ import annotations

import random
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, event, given, note, settings
from hypothesis import strategies as st

from bruteforce import BruteForce
from symreg.explicit import ExplicitEngine
from symreg.model import World
from symreg.parser import load, parse
from symreg.printer import to_srg
from worlds import SHORTCUT_TASKS as TASKS
from worlds import shortcut_world, worlds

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


PROPERTY = dict(derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings(max_examples=300, **PROPERTY)
@given(shortcut_worlds)
def test_shortcut_worlds_match_bruteforce(world):
    check_property(world)


@settings(max_examples=300, **PROPERTY)
@given(broad_worlds)
def test_broad_worlds_match_bruteforce(world):
    assume(world.environment_count <= 64)
    check_property(world)


@pytest.mark.slow
@settings(max_examples=3000, **PROPERTY)
@given(shortcut_worlds)
def test_shortcut_worlds_match_bruteforce_slow(world):
    check_property(world)


@pytest.mark.slow
@settings(max_examples=3000, **PROPERTY)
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
def solve_all(spec):
    engine = ExplicitEngine(spec)
    return engine, {m: engine.solve(m) for m in METHODS}, BruteForce(spec.world, spec.automaton)


def test_motivating_example():
    spec = load(SPECS / "motivating.srg")
    engine, s, brute = solve_all(spec)
    assert brute.regret == 2 and brute.min_max_cost == 10
    exact = s["exact"]
    assert exact.evaluation.regret == 2
    no_wall = engine.run(exact.strategy, spec.world.environment("no_wall").values, "no_wall")
    wall = engine.run(exact.strategy, spec.world.environment("wall").values, "wall")
    assert (no_wall.path, no_wall.cost, no_wall.best_response_cost) == (("r0", "r2", "r5"), 3, 3)
    assert (wall.cost, wall.best_response_cost, wall.regret) == (12, 10, 2)
    assert wall.path == ("r0", "r2", "r0", "r1", "r3", "r4", "r5")
    worst = s["worst-case"].evaluation
    assert (worst.worst_case_cost, worst.regret) == (10, 7)
    assert worst.witness.environment == {"wall": "open"} and worst.witness.cost == 10
    assert s["paper"].evaluation.regret == 2


# Algorithm 1 fooled by a second route. The robot must visit a (r3) and b (r2). Going for a
# first (r0 r1 r3, or r0 r3 directly, both cost 6) shows door d0 at r3: open, r3 -> r2 finishes
# at 7; closed, the robot walks back (15, against 12 in hindsight). Going for b first costs 12
# in every world. True regrets: a-first 3 (closed: 15 - 12), b-first 5 (open: 12 - 7).
# Eq. (8) scores a move by its worst cost minus the best cost of the *other* moves at the same
# vertex. With two routes to r3 each one is scored against the other's best case, 7, from the
# world where d0 is open, while its worst case, 15, happens where d0 is closed: 15 - 7 = 8.
# b-first is scored 12 - 7 = 5, so Algorithm 1 goes for b. Without the second route
# (r0 <-> r3), the only alternative to r1 is b-first, 15 - 12 = 3, and it chooses right.
SECOND_ROUTE = """\
world second_route
region r0
region r1
region r2 : b
region r3 : a
start r0
edge r0 <-> r1 cost 3
edge r0 <-> r2 cost 3
edge r1 <-> r3 cost 3
edge r0 <-> r3 cost 6
door d0 : r3 -> r2 cost 1
task "F a & F b"
environment open { d0 open }
environment closed { d0 closed }
"""


def test_paper_fooled_by_a_second_route():
    spec = parse(SECOND_ROUTE)
    engine, s, brute = solve_all(spec)
    assert brute.opt == [12, 7]
    assert brute.regret == s["exact"].evaluation.regret == 3
    paper = s["paper"]
    assert paper.evaluation.regret == 5 and paper.claimed_regret == 5
    assert engine.run(paper.strategy, spec.world.environment("open").values).path[:2] == ("r0", "r2")
    assert brute.judge(paper.strategy.choose).regret == 5
    # remove the second route: Algorithm 1 is right again
    spec = parse(SECOND_ROUTE.replace("edge r0 <-> r3 cost 6\n", ""))
    _, s, brute = solve_all(spec)
    assert brute.regret == s["exact"].evaluation.regret == s["paper"].evaluation.regret == 3


# Algorithm 1 compares worlds that are not the same world, and its eq. (19) value is not the
# regret of its strategy. From r0: via r1 (5) to r3 (6) is safe, 11; r2 (3) shows both doors:
# d0 open, r2 -> r3 at 0 (3 in all); d0 closed and d1 open, r2 r1 r3 (10); both closed, back
# through r0 (17, against 11 in hindsight). Going to r2 first has true regret 6. Eq. (8) scores
# it aVal - cVal = 17 - 6, the 6 being r1's best case (r0 r1 r2 r3 with both doors open, a world
# where hindsight pays 3): 11. Going to r1 first scores 13 - 3 = 10 (its worst case, r0 r1 r2 r1
# r3 with d1 open and d0 closed, against r2's best case from a world where d0 is open). So
# Algorithm 1 goes to r1 and claims 10, but that strategy's true regret is 8 (r0 r1 r3 = 11
# where d0 is open and d1 closed, against r0 r2 r3 = 3).
TWO_DOORS = """\
world two_doors
region r0
region r1
region r2
region r3 : a
start r0
edge r0 <-> r1 cost 5
edge r0 <-> r2 cost 3
edge r1 <-> r3 cost 6
door d0 : r2 -> r3 cost 0
door d1 : r1 <-> r2 cost 1 seen at r2
task "F a"
"""


def test_paper_claims_other_than_its_regret():
    spec = parse(TWO_DOORS)
    engine, s, brute = solve_all(spec)
    assert brute.opt == [11, 10, 3, 3]  # (d0, d1) = cc, co, oc, oo
    assert brute.regret == s["exact"].evaluation.regret == 6
    paper = s["paper"]
    assert paper.claimed_regret == 10
    assert paper.evaluation.regret == brute.judge(paper.strategy.choose).regret == 8
    assert paper.evaluation.witness.environment == {"d0": "open", "d1": "closed"}
    assert paper.evaluation.witness.path == ("r0", "r1", "r3")


# The best response must itself win in every world (eq. 6: min over Stra_phi). Door e is a
# one-way way into room r, whose only exit is door d to the target t; d can be seen from p.
# In the world where both are open, the cheapest path is s r t (2), but entering r without
# knowing d may trap the robot, so the best response there looks from p first: s p s r t (8).
# Against that, going straight to t (10) has regret 2; against the unrestricted 2 it would be 8,
# and the detour through p would look better (6), which is wrong.
TRAP = """\
world trap
region s
region p
region r
region t : a
start s
edge s -> t cost 10
edge s <-> p cost 3
door e : s -> r cost 1
door d : r -> t cost 1 seen at p
task "F a"
"""


def test_best_response_restricted_to_winning_moves():
    spec = parse(TRAP)
    engine, s, brute = solve_all(spec)
    both_open = brute.index[(1, 1)]  # (e, d)
    assert brute.opt[both_open] == 8 and brute.unrestricted_opt()[both_open] == 2
    assert brute.regret == s["exact"].evaluation.regret == 2
    assert brute.regret_against(brute.unrestricted_opt()) == 6
    exact = s["exact"]
    run = engine.run(exact.strategy, (1, 1))
    assert (run.path, run.cost, run.best_response_cost) == (("s", "t"), 10, 8)
    for t in brute.environments:
        assert engine.run(exact.strategy, t).best_response_cost == brute.opt[brute.index[t]]
    # the free-space planner walks into the trap
    optimistic = s["optimistic"].evaluation
    assert not optimistic.winning and not brute.judge(s["optimistic"].strategy.choose).winning

"""The brute force of eq. (6) (tests/bruteforce.py) itself, on the named worlds of
tests/worlds.py, against the same hand derivations the engines meet (test_engine_suite.py),
including what only it can tell: the best response without the winning-move restriction.
Every engine is checked against it on random worlds in test_differential.py.
"""

from __future__ import annotations

from bruteforce import BruteForce
from helpers import MOTIVATING
from symreg.engines.explicit import ExplicitEngine
from symreg.language.parser import load, parse
from worlds import SECOND_ROUTE, TRAP, TWO_DOORS


def brute_of(text: str) -> BruteForce:
    spec = parse(text)
    return BruteForce(spec.world, spec.automaton)


def test_bruteforce_on_the_motivating_example():
    spec = load(MOTIVATING)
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

"""The paper's case study (Sec. V, Fig. 3) as reproduced by specs/firefighting.srg.

The minimum-regret strategy first looks at building3's door from square2; in T1 it crosses
building3, takes an extinguisher in park3 and reaches the fire in square4; in T2 it turns back
to park1, takes an extinguisher and crosses building2 to square4. The symbolic and the explicit
engine agree.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from symreg.language.parser import load
from symreg.api import METHODS, compare, make_engine

FIREFIGHTING = Path(__file__).resolve().parent.parent / "specs" / "firefighting.srg"
# The open regions from which the robot can see a door of building3 or building2.
LOOK_TARGETS = ("square2", "park3", "park1", "square4")


@pytest.fixture(scope="module")
def spec():
    return load(FIREFIGHTING)


@pytest.fixture(scope="module", params=["symbolic", "explicit"])
def runs(request, spec):
    engine = make_engine(spec, request.param)
    solution = engine.solve("exact")
    assert solution.winnable and solution.evaluation.winning
    world = spec.world
    return {name: engine.run(solution.strategy, world.environment(name).values, name)
            for name in ("T1", "T2")}


def in_order(path, regions) -> bool:
    """``regions`` occur in ``path`` in this order (not necessarily next to each other)."""
    rest = iter(path)
    return all(any(x == r for x in rest) for r in regions)


def first_look(path) -> str:
    return next(x for x in path if x in LOOK_TARGETS)


def test_t1_through_building3(runs):
    run = runs["T1"]
    assert run.reached and run.path[0] == "base" and run.path[-1] == "square4"
    assert first_look(run.path) == "square2"
    assert in_order(run.path, ["square2", "building3", "park3", "square4"])
    assert "park1" not in run.path and "building2" not in run.path
    assert run.regret == 0  # the door was there: nothing to regret


def test_t2_back_to_park1_and_through_building2(runs):
    run = runs["T2"]
    assert run.reached and run.path[0] == "base" and run.path[-1] == "square4"
    assert first_look(run.path) == "square2"
    assert in_order(run.path, ["square2", "park1", "building2", "square4"])
    assert "building3" not in run.path and "park3" not in run.path
    assert run.path.index("square2") < run.path.index("park1")


def test_the_same_strategy_in_both_engines(spec):
    paths = {}
    for engine in ("symbolic", "explicit"):
        eng = make_engine(spec, engine)
        solution = eng.solve("exact")
        paths[engine] = [eng.run(solution.strategy, e.values, e.name).path
                         for e in spec.world.environments]
    assert paths["symbolic"] == paths["explicit"]


def test_compare_lists_every_method_and_exact_has_least_regret(spec):
    rows = compare(spec)
    assert list(METHODS) == ["exact", "paper", "worst-case", "optimistic"]
    assert [r.method for r in rows] == ["exact", "worst-case", "optimistic", "paper"]
    regrets = {r.method: r.solution.evaluation.regret for r in rows}
    assert all(r.solution.winnable for r in rows)
    assert regrets["exact"] == min(v for v in regrets.values() if v is not None)
    # The regret-optimal strategy wins everywhere (the known detour over the bridges).
    exact = rows[0]
    assert exact.failures == 0 and exact.failed_named == []
    assert exact.environments == spec.world.environment_count
    # The worst-case planner pays the detour everywhere, so it regrets more than exact.
    assert regrets["worst-case"] > regrets["exact"]

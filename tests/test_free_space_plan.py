"""The search's optimistic (free-space) plan: one plan per set of doors known closed, and a
budget of plans past which it hands the world to the symbolic engine, its seconds counting
the try."""

from __future__ import annotations

import pytest

from helpers import FIREFIGHTING, MAPS
from symreg.api import make_engine
from symreg.language.parser import load, parse
from symreg.model import OPEN


@pytest.fixture(scope="module")
def rooms40():
    """room-64-64-8 with 40 doors: the free-space plan visits some 5000 knowledge states."""
    from symreg.worlds.movingai import import_map, srg_text
    return parse(srg_text(import_map(MAPS / "room-64-64-8.map", doors=40, seed=0, task="F p1",
                                     labels={"p1": (50, 50)})), "rooms40.srg")



def test_a_free_space_plan_too_large_to_value_one_by_one_gives_up_early(rooms40, monkeypatch):
    """Each new knowledge costs the search a whole plan; past a small budget of them it hands
    the plan to the symbolic engine, and its seconds count the try."""
    import symreg.engines.explicit.methods as methods
    import symreg.engines.search as search
    from symreg.engines.symbolic import SymbolicEngine
    plans = []
    real = methods.optimistic_plan
    monkeypatch.setattr(methods, "optimistic_plan",
                        lambda world, dfa, k: plans.append(k) or real(world, dfa, k))
    engine = make_engine(rooms40, "search")
    solution = engine.solve("optimistic")
    assert solution.engine == "symbolic" and "free-space plan" in solution.stats["fallback"]
    assert len(plans) <= search.PLAN_BUDGET // engine.engine.arena.graph.states
    phases = solution.stats["phases"]
    assert phases["search_first_try"] > 0
    assert solution.seconds == pytest.approx(sum(phases.values()), abs=1e-3)
    alone = SymbolicEngine(rooms40).solve("optimistic")
    assert solution.evaluation == alone.evaluation



def test_the_free_space_plan_is_one_per_set_of_doors_known_closed(monkeypatch):
    """In a door world T_opt(K) depends only on the doors K knows closed."""
    import symreg.engines.explicit.methods as methods
    import symreg.engines.search as search
    spec = load(FIREFIGHTING)
    plans = []
    real = methods.optimistic_plan
    monkeypatch.setattr(methods, "optimistic_plan",
                        lambda world, dfa, k: plans.append(k) or real(world, dfa, k))
    solution = search.SearchEngine(spec).solve("optimistic")
    assert solution.engine == "search" and plans
    assert all(OPEN not in k for k in plans) and len(set(plans)) == len(plans)


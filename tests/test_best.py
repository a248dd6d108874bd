"""B(K) from the layers over the worlds (``symbolic.best``) against the explicit engine's
cooperative distances through winning moves, at every knowledge, not only at the ends that
strategies reach: random worlds with doors, successor patterns, zero-cost edges and metric
costs, hand-made binding worlds, shortcut worlds and corridor rooms."""

from __future__ import annotations

import itertools
import random

from hypothesis import event, given, settings
from hypothesis import strategies as st

from symreg.engines.explicit import ExplicitEngine
from symreg.engines.explicit.arena import INF
from symreg.worlds.generate import as_spec, patterns, rooms
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.engines.symbolic import SymbolicEngine
from helpers import binds
from worlds import BINDING, shortcut_world, worlds


def check_best(spec) -> bool:
    """B at every knowledge; whether the restriction binds (None: not winnable)."""
    symbolic, explicit = SymbolicEngine(spec), ExplicitEngine(spec)
    assert symbolic.winnable == explicit.winnable
    if not symbolic.winnable:
        return None
    assert symbolic.best.method == "completions"
    world = spec.world
    for k in itertools.product(*[(None, *range(len(f.domain))) for f in world.facts]):
        b, _ = explicit.best(k)
        assert symbolic.best.value_of(symbolic.enc.knowledge(k)) == (None if b == INF else b), k
    return binds(symbolic)


@settings(max_examples=200)
@given(st.booleans().flatmap(lambda chain: worlds(max_regions=5, max_doors=3, max_cost=12,
                                                  max_environments=0, chain=chain)))
def test_best_response_at_every_knowledge_in_random_worlds(world):
    binding = check_best(parse(to_srg(world), "random.srg"))
    event("not winnable" if binding is None else "binds" if binding else "does not bind")
    event("patterns" if world.patterns else "doors only")


def test_best_response_at_every_knowledge_where_the_restriction_binds():
    """Hand-made binding worlds and corridor rooms, where a room may trap the robot; shortcut
    worlds and pattern grids beside them."""
    specs = [parse(text, "binding.srg") for text in BINDING.values()]
    specs += [as_spec(rooms(4, 6, seed)) for seed in range(8)]
    specs += [as_spec(patterns(4, 4, seed)) for seed in range(3)]
    specs += [parse(to_srg(shortcut_world(random.Random(seed))), "shortcut.srg")
              for seed in range(30)]
    seen = [check_best(spec) for spec in specs]
    assert seen.count(True) >= 4 and seen.count(False) >= 10, seen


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

"""The exploration rule (``symreg.explore``) and the strategies that end in it.

In every world of random Canadian Traveller graphs (every edge uncertain, the task owed where
possible), the rule ends with the task done or at a hopeless knowledge, and at every vertex of
its play what it still pays is at most both its bounds there, the inductive one falling by at
least each step's cost. An anytime answer whose table ends in
the rule is a strategy file that a controller runs as the engine's strategy, with a regret
(every world, brute force) within its certificate.
"""

from __future__ import annotations

import json
import random

import pytest

from symreg.api import make_engine
from symreg.engines.base import Limits
from symreg.engines.explicit.evaluate import evaluate
from symreg.engines.search.arena import build
from symreg.errors import StrategyFileError
from symreg.reason import hopeless
from symreg.strategy import Controller, content_digest, execute, read, save
from symreg.language.printer import to_srg
from symreg.worlds.ctp import to_world
from symreg.worlds.generate import as_spec, delaunay
from helpers import random_graph


def graphs(count: int, smallest: int = 4, largest: int = 6):
    for seed in range(count):
        rng = random.Random(seed)
        if seed % 2:
            yield as_spec(to_world(delaunay(rng.randint(smallest, largest), seed=seed)))
        else:
            yield as_spec(to_world(random_graph(rng, rng.randint(smallest, largest - 1))))


@pytest.mark.parametrize("spec", list(graphs(16)), ids=lambda s: s.world.name)
def test_the_rule_ends_and_costs_at_most_its_bound_everywhere(spec):
    world, dfa = spec.world, spec.automaton
    arena = build(world, dfa)
    rule, atoms, nq = arena.rule, arena.atoms, arena.graph.nq
    assert rule is not None
    for actual in world.all_environments():
        region = world.start
        q = dfa.step(dfa.initial, world.labels(region))
        k = next(world.reveal_in(world.no_knowledge, region, actual))
        trail = []      # (the two bounds at the vertex, cost so far)
        cost = 0
        while True:
            x = world.region_index[region]
            known, opened = atoms.masks(k)
            trail.append((rule.bound(x, q, known, opened),
                          rule.bound_alone(x, q, known, opened), cost))
            t = rule.choose(x, q, known, opened)
            if t < 0:
                break
            target = world.region_names[t]
            edge = next(e for e in world.out_edges[region]
                        if e.target == target and world.exists(e, k))
            cost += edge.cost
            region, q = target, dfa.step(q, world.labels(target))
            k = next(world.reveal_in(k, region, actual))
            assert len(trail) <= len(world.edges) * (len(world.facts) + 2), "the rule loops"
        assert q in dfa.accepting or hopeless(world, dfa, k)
        assert all(cost - spent <= min(bound, alone) for bound, alone, spent in trail), \
            (actual, trail, cost)
        assert all(b0 >= s1 - s0 + b1 for (b0, _, s0), (b1, _, s1) in zip(trail, trail[1:])), \
            ("the bound is not inductive", actual, trail)


@pytest.mark.parametrize("spec", list(graphs(8, 5, 6)), ids=lambda s: s.world.name)
@pytest.mark.parametrize("tests", [0, 5, 40])
def test_a_file_ending_in_the_rule_runs_as_the_engines_strategy(spec, tests, tmp_path):
    world = spec.world
    engine = make_engine(spec, "search")
    solution = engine.solve("exact", None, Limits(tests=tests))
    if solution.strategy.rule is None:      # proven least: a table, as any exact strategy
        assert solution.certificate.optimal
        return
    path = tmp_path / "s.json"
    save(solution, engine, path)
    file = read(path)
    assert "rule" in file.doc and file.doc["values"]["regret"] == solution.regret
    explicit = make_engine(spec, "explicit")
    least = explicit.solve("exact", "none").regret
    again = evaluate(explicit.engine.arena, explicit.engine.best, solution.strategy.choose)
    worst = 0
    for actual in world.all_environments():
        controller = Controller(file)
        path_taken, done, cost = execute(controller, world, actual)
        assert path_taken == list(engine.run(solution.strategy, actual).path)
        best = explicit.best_response_cost(actual)
        worst = max(worst, cost - (best if done else 0))
        assert done or controller.stop_reason is not None
    c = solution.certificate
    assert c.lower <= least <= again.regret == worst <= c.upper


def test_with_no_test_at_all_the_answer_is_the_rule_and_its_bound():
    """Past what a search can prove in time, the answer is still a certified strategy."""
    spec = as_spec(to_world(delaunay(30, seed=0)))
    engine = make_engine(spec, "search")
    solution = engine.solve("exact", None, Limits(tests=0, seconds=3))  # (no exact value)
    arena = engine.engine.arena
    c = solution.certificate
    assert solution.strategy is not None and solution.strategy.rule is not None
    roots = [(*divmod(s, arena.graph.nq), known, opened) for s, known, opened in arena.roots()
             if not arena.best.hopeless(known & ~opened)]
    inductive = max(arena.rule.bound(*root) for root in roots)
    alone = max(arena.rule.bound_alone(*root) for root in roots)
    assert c.upper == min(inductive, alone) and alone < inductive   # (the rule from the start)
    assert solution.strategy.table == {}
    assert not c.optimal and c.lower <= c.upper


def test_a_file_ending_in_the_rule_is_written_at_any_size(cli, monkeypatch, tmp_path):
    """Past what a table holds the file is written from the search's arena (no symbolic one,
    whose hopeless set is far too large there), the controller runs it as the engine's
    strategy, and simulating its witness within a time limit stops there, saying so."""
    import symreg.strategy
    world = to_world(delaunay(20, seed=0))
    spec = as_spec(world)
    engine = make_engine(spec, "search")
    solution = engine.solve("exact", None, Limits(tests=50, seconds=5))
    assert solution.strategy.rule is not None
    monkeypatch.setattr(symreg.strategy, "SymbolicArena",
                        lambda enc: pytest.fail("the symbolic arena was built"))
    path = tmp_path / "s.json"
    save(solution, engine, path)
    rng = random.Random(0)
    for _ in range(20):
        actual = tuple(rng.randrange(2) for _ in world.facts)
        trail, done, cost = execute(Controller(read(path)), world, actual)
        run = engine.run(solution.strategy, actual)
        assert (trail, cost) == (list(run.path), run.cost) and done == run.reached
    spec_path = tmp_path / "w.srg"
    spec_path.write_text(to_srg(world))
    r = cli("simulate", spec_path, "--strategy", path, "--env", "witness", "--time-limit", "1")
    assert r.code == 2 and "not all valued within the time limit of 1 s" in r.err


def test_a_damaged_rule_is_refused(tmp_path):
    spec = as_spec(to_world(delaunay(6, seed=2)))
    engine = make_engine(spec, "search")
    solution = engine.solve("exact", None, Limits(tests=0))
    path = tmp_path / "s.json"
    save(solution, engine, path)
    doc = json.loads(path.read_text())
    doc["rule"]["out"][0][0][2] = 3       # a gate of two doors
    doc["digest"] = content_digest(doc)
    path.write_text(json.dumps(doc))
    with pytest.raises(StrategyFileError, match="its rule is not the 'explore' rule"):
        read(path)

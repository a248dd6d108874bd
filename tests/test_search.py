"""The search engine's own machinery: B(K) through winning moves, the pick of ``auto``, the
evaluation of strategies too large to value vertex by vertex (bounded searches, the symbolic
sure-edge plan), strategy relations with pending doors, the first try's budget. The search
against the explicit engine and the brute force on random worlds: test_differential.py
(``TestSearch``).
"""

from __future__ import annotations

import itertools
import random

import pytest

from symreg.engines.base import Engine
from symreg.vocabulary import Strategy
from symreg.engines.explicit import ExplicitEngine
from symreg.engines.explicit.evaluate import evaluate
from symreg.worlds.generate import city, patterns, rooms
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.pipeline.pick import FIRST_TRY
from symreg.engines.search import SearchEngine
from symreg.api import make_engine
from symreg.engines.base import EngineOptions
from symreg.pipeline.solver import Solver
from helpers import check_witness, first_drawn, values
from worlds import BINDING, shortcut_world



@pytest.mark.parametrize("name", sorted(BINDING))
def test_binding_worlds(name):
    """One-way doors into rooms that may trap the robot: B needs the winning-move restriction."""
    spec = parse(BINDING[name], name)
    got = SearchEngine(spec).solve("exact", "none")
    assert got.stats["b_method"] == "winning-paths"
    assert got.evaluation.regret == ExplicitEngine(spec).solve("exact").evaluation.regret


@pytest.mark.parametrize("seed", range(80))
def test_best_response_through_winning_moves_for_any_knowledge(seed):
    """B(K) where winning binds (corridor rooms with one-way doors, and shortcut worlds with
    traps), asked for knowledges in a random order so that plays found for some answer others
    (``BestResponse._cooperative``), against the explicit engine's cooperative distances."""
    rng = random.Random(seed)
    arena = None
    while arena is None or not arena.best.binding:    # (most draws cannot trap the robot)
        if seed % 2:
            size = rng.randint(2, 4)
            world = rooms(size, rng.randint(size, min(3 * size, 7)), rng.randrange(99))
        else:
            world = shortcut_world(rng, max_regions=6, max_doors=5)
        spec = parse(to_srg(world), "<binding>")
        arena = SearchEngine(spec).arena
    explicit = ExplicitEngine(spec)
    for _ in range(60):
        k = tuple(rng.choice((None, *range(len(f.domain)))) for f in spec.world.facts)
        known, opened = arena.atoms.masks(k)
        assert arena.best.cost(known & ~opened) == explicit.best(k)[0], (k, to_srg(spec.world))


@pytest.mark.parametrize("name", sorted(BINDING))
def test_best_response_through_winning_moves_from_less_knowledge_to_more(name):
    """As above, every knowledge of the hand-made binding worlds, the ones that know less
    first."""
    spec = parse(BINDING[name], name)
    explicit, arena = ExplicitEngine(spec), SearchEngine(spec).arena
    every = itertools.product(*[(None, *range(len(f.domain))) for f in spec.world.facts])
    for k in sorted(every, key=lambda k: sum(v is not None for v in k)):
        known, opened = arena.atoms.masks(k)
        assert arena.best.cost(known & ~opened) == explicit.best(k)[0], k


def test_binding_patterns_and_paper():
    """A pattern without a passage common to its options: the robot wins only by looking at
    s first, so d_pess is infinite where it wins; the search asks the symbolic W. Algorithm 1
    goes to the symbolic engine."""
    pattern = parse('region s\nregion a : goal\nregion b\nstart s\nedge s -> a cost 1\n'
                    'edge s -> b cost 1\nedge b -> a cost 1\nsuccessors s : {a} | {b}\n'
                    'task "F goal"\n', "p")
    got = SearchEngine(pattern).solve("exact")
    assert got.engine == "search" and got.stats["b_method"] == "winning-paths"
    assert got.evaluation.regret == ExplicitEngine(pattern).solve("exact").evaluation.regret
    door = parse(BINDING["two_rooms"], "two_rooms")
    paper = make_engine(door, "search").solve("paper")
    assert "Algorithm 1" in paper.stats["fallback"]
    assert paper.claimed_regret == ExplicitEngine(door).solve("paper").claimed_regret


def test_auto_by_structure():
    """auto: the symbolic layers where a door is one-way, the search to the end where hidden
    facts are dense, a first try of it where they are sparse in a large map."""
    small = parse(to_srg(patterns(4, 3, 0)), "grid")
    assert make_engine(small).name == "search" and make_engine(small).picked.budget is None
    one_way = parse(BINDING["trap"], "trap")   # a one-way door: B is a search of its own
    assert make_engine(one_way).name == "symbolic"
    sparse = city(12, 2, 0)
    assert make_engine(parse(to_srg(sparse), "city")).picked.budget == FIRST_TRY


@pytest.mark.parametrize("engine", ["explicit", "symbolic", "search"])
def test_engines_and_strategies_implement_the_protocols(engine):
    spec = parse(BINDING["two_rooms"], "two_rooms")
    e = make_engine(spec, engine)
    assert isinstance(e.engine, Engine)
    assert isinstance(e.solve("exact").strategy, Strategy)


@pytest.mark.parametrize("way", ["bounded", "symbolic"])
@pytest.mark.parametrize("seed", range(30))
def test_evaluation_of_large_search_strategies(seed, way, monkeypatch):
    """Past its vertex budget the search's strategy is evaluated by bounded searches over its
    plays (regret, witness, best and worst case), or on BDDs (the proving moves, else the
    symbolic sure-edge plan): the optimum, and values the explicit engine confirms. With
    patterns the symbolic sure-edge plan lacks passages the search's has, so the symbolic
    engine solves the world instead, and says so."""
    import symreg.engines.search
    monkeypatch.setattr(symreg.engines.search, "visit", lambda *args: None)
    if way == "symbolic":
        monkeypatch.setattr(symreg.engines.search, "bounded_evaluation", lambda *args: None)
    world, spec = first_drawn(seed, lambda rng: shortcut_world(rng, max_regions=6, max_doors=4),
                        lambda spec: ExplicitEngine(spec).winnable)
    explicit, search = ExplicitEngine(spec), make_engine(spec, "search")
    for method in ("exact", "worst-case"):
        got, ref = search.solve(method, "none"), explicit.solve(method)
        expected = way if method == "exact" else "symbolic"
        if expected == "symbolic" and not search.engine.arena.atoms.monotone:
            assert got.engine == "symbolic" and "too many" in got.stats["fallback"]
        else:
            assert got.stats["evaluation"] == expected
        again = evaluate(explicit.arena, explicit.best, got.strategy.choose)
        assert values(again) == values(got.evaluation), (method, to_srg(world))
        key = "regret" if method == "exact" else "worst_case_cost"
        assert getattr(got.evaluation, key) == getattr(ref.evaluation, key)
        check_witness(search, got)


@pytest.mark.parametrize("seed", [*range(100), 293, 533])   # 293, 533: ties of sure paths
def test_bounded_evaluation_on_dense_door_cities(seed):
    """Where most doors never matter to the plan (a city with many of its spare streets
    unknown), the bounded searches value the search's strategies as the pass over every vertex
    they visit does: the best case keeps doors pending until the plan's move depends on them."""
    from symreg.engines.search.bounded import _best_case, bounded_evaluation
    from symreg.engines.search.evaluate import evaluate as one_by_one
    rng = random.Random(seed)
    size = rng.choice([3, 4, 5])
    spec = parse(to_srg(city(size, rng.randint(2, (size - 1) ** 2), seed)), "city")
    search = SearchEngine(spec)
    for method in ("exact", "worst-case"):
        searched = search._search(method)
        game = searched.game
        reference = one_by_one(search.arena, game.choose, search.roots, 10 ** 6)
        assert _best_case(game, search.roots, [10 ** 6]) == reference.best_case_cost, method
        if method == "exact":
            got = bounded_evaluation(game, search.roots, searched.value, 10 ** 6)
            assert values(got) == values(reference)


@pytest.mark.parametrize("seed", range(60))
def test_strategy_relation_with_pending_doors(seed):
    """The search's strategy as a BDD relation, one cube per set of vertices that differ only in
    doors its move does not depend on: the relation of following it through every reveal, for
    its own strategy and a tie-broken one, on dense cities and on worlds with zero-cost edges."""
    from symreg.engines.base import relation_by_play
    from symreg.bdd.backend import Backend
    from symreg.bdd.encoding import Encoding
    def make(rng):
        size = rng.choice([3, 4, 5])
        return (city(size, rng.randint(2, (size - 1) ** 2), seed) if seed % 2 else
                shortcut_world(rng, max_regions=6, max_doors=3))

    def accept(spec):
        search = make_engine(spec, "search")
        return search.winnable and search.engine.arena.atoms.monotone and all(
            search.solve("exact", t).engine == "search" for t in ("none", "worst-case"))

    world, spec = first_drawn(seed, make, accept)
    search = make_engine(spec, "search")
    for tie_break in ("none", "worst-case"):
        got = search.solve("exact", tie_break)
        assert got.strategy.table is not None
        enc = Encoding(spec.world, spec.automaton, Backend())
        expected = relation_by_play(got.strategy, spec.world, spec.automaton, enc)
        assert got.strategy.relation(enc) == expected, (tie_break, to_srg(world))


def test_first_try_past_its_budget_hands_the_world_to_the_symbolic_engine():
    """auto on few doors in a large map: a budgeted first try, then the symbolic layers, with
    the same exact regret and a solution that says what happened."""
    spec = parse(BINDING["two_rooms"], "two_rooms")
    tried = Solver(spec, "search", EngineOptions(budget=0)).solve("exact", "none")
    assert tried.engine == "symbolic" and "first try" in tried.stats["fallback"]
    assert tried.evaluation.regret == ExplicitEngine(spec).solve("exact").evaluation.regret


@pytest.mark.parametrize("seed", range(8))
def test_evaluation_of_large_search_strategies_with_patterns(seed, monkeypatch):
    """With patterns the bounded searches value the strategy too (its worst case over every
    vertex it reaches: no world keeps the sure-edge plan's passages as they are); past them the
    world goes to the symbolic engine, and the solution says so."""
    import symreg.engines.search
    monkeypatch.setattr(symreg.engines.search, "visit", lambda *args: None)
    world = patterns(4, 4, seed)
    spec = parse(to_srg(world), "grid")
    explicit, search = ExplicitEngine(spec), make_engine(spec, "search")
    got = search.solve("exact", "none")
    assert got.engine == "search" and got.stats["evaluation"] == "bounded"
    again = evaluate(explicit.arena, explicit.best, got.strategy.choose)
    assert values(again) == values(got.evaluation), to_srg(world)
    assert got.evaluation.regret == explicit.solve("exact").evaluation.regret
    check_witness(search, got)
    worst = search.solve("worst-case", "none")
    assert worst.engine == "symbolic" and "too many knowledge states" in worst.stats["fallback"]
    assert (worst.evaluation.worst_case_cost
            == explicit.solve("worst-case").evaluation.worst_case_cost)

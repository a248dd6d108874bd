"""The search engine against the explicit reference engine (itself checked against the brute
force of eq. (6)) and the symbolic engine, on random door worlds (dense doors, metric costs,
zero-cost edges (cycles), binding winning-move restrictions, unwinnable worlds) and worlds with
successor patterns (random ones, and the pattern grids of ``generate patterns``).

The search is tested here with the tie-break "none" (tie-breaks: test_tie_break.py).
Strategies of the same value may differ between engines (ties), so the search strategy is
evaluated again by the explicit engine: its regret must be the optimum and its reported worst
and best case must be its own.
"""

from __future__ import annotations

import itertools
import random

import pytest
from hypothesis import given, settings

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
from worlds import BINDING, shortcut_world, worlds



def drawn(seed: int, make, accept):
    """The first (world, spec) that ``make(rng)`` draws and ``accept(spec)`` takes, from seeds
    derived from ``seed``: every parametrized case then checks something."""
    for attempt in itertools.count():
        world = make(random.Random(seed * 7919 + attempt))
        spec = parse(to_srg(world), "<random>")
        if accept(spec):
            return world, spec


def values(ev) -> tuple:
    return (ev.winning, ev.regret, ev.worst_case_cost, ev.best_case_cost)


def check_against_explicit(world) -> None:
    spec = parse(to_srg(world), "<random>")
    explicit, search = ExplicitEngine(spec), SearchEngine(spec)
    assert search.winnable == explicit.winnable, to_srg(world)
    for method in ("exact", "worst-case", "optimistic"):
        ref, got = explicit.solve(method), search.solve(method, "none")
        if ref.evaluation is None:
            assert got.evaluation is None and got.reason == ref.reason
            continue
        again = evaluate(explicit.arena, explicit.best, got.strategy.choose)
        assert values(again) == values(got.evaluation), (method, to_srg(world))
        if method == "exact":
            assert got.evaluation.regret == ref.evaluation.regret, to_srg(world)
        elif method == "worst-case":
            assert got.evaluation.worst_case_cost == ref.evaluation.worst_case_cost
        else:   # the same canonical free-space plan
            assert values(got.evaluation) == values(ref.evaluation), to_srg(world)
        if got.evaluation.winning:
            check_witness(search, got)
    for actual in list(world.all_environments())[:16]:
        assert search.best_response_cost(actual) == explicit.best_response_cost(actual)


def check_witness(engine, solution) -> None:
    """The witness is a play of the strategy, in a world where it attains the regret."""
    w, world = solution.evaluation.witness, engine.world
    actual = tuple(f.domain.index(w.environment[f.name]) for f in world.facts)
    run = engine.run(solution.strategy, actual)
    assert (run.path, run.cost, run.best_response_cost) == (w.path, w.cost, w.best_response_cost)
    assert w.cost - w.best_response_cost == solution.evaluation.regret
    assert set(w.seen) == {f.name for f in world.facts if f.revealed_at & set(w.path)}


@settings(max_examples=150)
@given(worlds(max_regions=6, max_doors=4, patterns=False, max_cost=5))
def test_small_costs_and_zero_cost_cycles(world):
    check_against_explicit(world)


@settings(max_examples=100)
@given(worlds(max_regions=6, max_doors=5, patterns=False, max_cost=60, chain=True))
def test_metric_costs_dense_doors(world):
    check_against_explicit(world)


@pytest.mark.parametrize("setting", [("WHOLE_GRAPH", 0), ("ROWS", 2), ("ROW_ENTRIES", 1)])
@settings(max_examples=60)
@given(worlds(max_regions=6, max_doors=5, patterns=False, max_cost=30, chain=True))
def test_distances_by_astar_and_with_few_rows_kept(setting, world):
    """Large product graphs get d_pess by an A* per state, small ones rows; d_opt is rows
    everywhere, the oldest dropped past ``ROWS`` rows or ``ROW_ENTRIES`` states. Forced on
    small worlds, each gives the explicit engine's answers."""
    import symreg.engines.search.rows as rows
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(rows, *setting)
        check_against_explicit(world)


@pytest.mark.parametrize("seed", range(100))
def test_shortcut_worlds(seed):
    check_against_explicit(shortcut_world(random.Random(seed), max_regions=6, max_doors=4))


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


@settings(max_examples=3000)
@given(worlds(max_regions=7, max_doors=5, patterns=False, max_cost=30))
@pytest.mark.slow
def test_many_random_worlds(world):
    check_against_explicit(world)


@settings(max_examples=200)
@given(worlds(max_regions=6, max_doors=3, patterns=True, max_cost=8, chain=True))
def test_pattern_worlds(world):
    """Successor patterns, with doors or without: where winning cannot bind B is a path in one
    completion of K; where it may, W comes from the symbolic attractor and B is a cooperative
    play through moves whose every answer stays in W."""
    check_against_explicit(world)


@pytest.mark.parametrize("size,k,seed", [(3, 2, seed) for seed in range(6)]
                         + [(4, k, seed) for k in (3, 4) for seed in range(6)])
def test_pattern_grids(size, k, seed):
    """The paper's own model: every cell's streets known, k cells with three successor
    patterns. Their options share the cell's tree streets, so winning cannot bind."""
    world = patterns(size, k, seed)
    got = SearchEngine(parse(to_srg(world), "grid")).solve("exact", "none")
    assert got.stats["b_method"] == "completion-paths"
    check_against_explicit(world)


@settings(max_examples=2000)
@given(worlds(max_regions=7, max_doors=4, patterns=True, max_cost=30, chain=True))
@pytest.mark.slow
def test_many_random_pattern_worlds(world):
    check_against_explicit(world)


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
    world, spec = drawn(seed, lambda rng: shortcut_world(rng, max_regions=6, max_doors=4),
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

    world, spec = drawn(seed, make, accept)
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

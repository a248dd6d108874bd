"""Tie-breaking among the strategies that attain the method's value.

S* is the set the tie-break ranges over (docs/design.md, "Tie-break"): the positional
strategies that take a move attaining V at every vertex of finite value and win. On random
worlds with zero-cost edges and successor patterns: the explicit and symbolic engines give the
same strategy for every tie-break, the search engine the same values; the method's own value (regret for exact, worst case for worst-case) does not
depend on it; and a brute force over S* (every attaining strategy, judged by simulation in
every world) finds the engine's worst case (best case) as the least over its winning members.
"""

from __future__ import annotations

import json
import random
from collections import Counter

import pytest
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from bruteforce import BruteForce
from symreg.cli import main
from symreg.vocabulary import TIE_BREAKS
from symreg.errors import SymregError
from symreg.engines.explicit import ExplicitEngine
from symreg.engines.explicit.arena import INF
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.engines.search import SearchEngine
from symreg.api import compare, make_engine, solve
from symreg.worlds.ctp import to_world
from symreg.worlds.generate import as_spec
from symreg.outputs.report import solution_lines
from symreg.strategy import read
from helpers import outcome, random_graph, reached
from worlds import WAREHOUSE, grid_world, worlds

TIED = ("exact", "worst-case")
# small costs (0 included) make ties and zero-cost cycles common
RANDOM = st.booleans().flatmap(lambda chain: worlds(max_regions=5, max_doors=2, max_cost=2,
                                                    max_environments=0, chain=chain))


class TooMany(Exception):
    pass


def value_function(engine: ExplicitEngine, method: str) -> dict:
    """V over the arena: regret-to-go (exact) or worst-case cost-to-go (worst-case)."""
    arena = engine.arena
    if method == "exact":
        return arena.minmax(lambda v: -engine.best(v[2])[0])
    return arena.minmax(lambda v: 0)


def attaining_strategies(arena, value, cap: int = 3000):
    """Every positional strategy taking an attaining move (cost + max outcome value = value)
    at each vertex it reaches from the start, as tables on those vertices."""
    def attaining(v):
        return [m for m in arena.moves[v]
                if m.cost + max(value[u] for u in m.outcomes) == value[v]]

    found = []

    def extend(table: dict, todo: list) -> None:
        while todo and (todo[-1] in table or arena.accepting(todo[-1])):
            todo = todo[:-1]
        if not todo:
            found.append(dict(table))
            if len(found) > cap:
                raise TooMany
            return
        v, rest = todo[-1], todo[:-1]
        for m in attaining(v):
            table[v] = m.target
            extend(table, rest + list(m.outcomes))
            del table[v]

    extend({}, list(arena.initial))
    return found


def check_tie_breaks(spec) -> list[str]:
    explicit, symbolic, search = (make_engine(spec, e) for e in ("explicit", "symbolic", "search"))
    events = []
    for method in TIED:
        solutions = {}
        for tie_break in TIE_BREAKS:
            ref = explicit.solve(method, tie_break)
            got = symbolic.solve(method, tie_break)
            assert ref.tie_break == got.tie_break == tie_break
            assert outcome(got) == outcome(ref), (method, tie_break, to_srg(spec.world))
            searched = search.solve(method, tie_break)   # "none": its own strategy
            if searched.tie_break == tie_break != "none":  # else it says why it left the ties
                assert outcome(searched) == outcome(ref), (method, tie_break, "search")
            solutions[tie_break] = ref
            if ref.strategy is None:
                continue
            assert ref.evaluation.winning   # a member of S*
            assert got.evaluation.witness == ref.evaluation.witness, (method, tie_break)
            for v in reached(explicit.engine, ref.strategy.choose):
                assert got.strategy.choose(v) == ref.strategy.choose(v), (method, tie_break, v)
        if not explicit.winnable:
            return ["not winnable"]
        own = "regret" if method == "exact" else "worst_case_cost"
        assert len({getattr(s.evaluation, own) for s in solutions.values()}) == 1
        # the brute force over S*
        value = value_function(explicit.engine, method)
        try:
            members = attaining_strategies(explicit.engine.arena, value)
        except TooMany:
            events.append("too many attaining strategies")
            continue
        brute = BruteForce(spec.world, spec.automaton)
        verdicts = [brute.judge(table.get) for table in members]
        winning = [v for v in verdicts if v.winning]
        assert winning, "the canonical strategy is an attaining strategy that wins"
        if method == "exact":
            assert {v.regret for v in winning} == {solutions["none"].evaluation.regret}
        else:
            assert {v.worst_case_cost for v in winning} == {
                solutions["none"].evaluation.worst_case_cost}
        least = min(v.worst_case_cost for v in winning)
        if method == "exact":   # or the worst-case method's, where its regret is the least too
            planner = explicit.solve("worst-case", "worst-case").evaluation
            if planner.regret == solutions["none"].evaluation.regret \
                    and planner.worst_case_cost < least:
                least = planner.worst_case_cost
                events.append("exact: the worst-case method's strategy lowers the worst case")
        assert least == solutions["worst-case"].evaluation.worst_case_cost
        assert min(v.best_case_cost for v in winning) == \
            solutions["best-case"].evaluation.best_case_cost
        events.append(f"{len(members)} attaining, {len(members) - len(winning)} losing")
        if solutions["worst-case"].evaluation.worst_case_cost < \
                solutions["none"].evaluation.worst_case_cost:
            events.append(f"{method}: worst-case tie-break lowers the worst case")
        if solutions["best-case"].evaluation.best_case_cost < \
                solutions["none"].evaluation.best_case_cost:
            events.append(f"{method}: best-case tie-break lowers the best case")
    return events


@settings(max_examples=150)
@given(RANDOM)
def test_random_worlds(world):
    spec = parse(to_srg(world), "random.srg")
    assume(spec.world.environment_count <= 64)
    for e in check_tie_breaks(spec):
        event(e if "attaining" not in e else ("some attaining strategy loses" if
                                              not e.endswith(" 0 losing") else "all win"))
    event("zero-cost edges" if any(e.cost == 0 for e in world.edges) else "no zero-cost edge")
    event("patterns" if world.patterns else "doors only")


def test_grid_worlds():
    """Seeded small grids with unit costs: unlike the random worlds, some of them have ties
    that the tie-break resolves better than the canonical rule."""
    # seed 264: a tie where exact's worst-case tie-break lowers the worst case
    check_grid_worlds([*range(100), 264], lowers_best=2)


@pytest.mark.slow
def test_more_grid_worlds():
    check_grid_worlds(range(100, 900), lowers_best=6)


def check_grid_worlds(seeds, lowers_best: int) -> None:
    seen: Counter[str] = Counter()
    for seed in seeds:
        spec = parse(to_srg(grid_world(random.Random(seed))), f"grid{seed}.srg")
        try:
            seen.update(e for e in check_tie_breaks(spec) if "lowers" in e)
        except AssertionError as error:
            raise AssertionError(f"seed {seed}:\n{to_srg(spec.world)}") from error
    assert seen["worst-case: best-case tie-break lowers the best case"] >= lowers_best, seen
    assert seen["exact: worst-case tie-break lowers the worst case"] >= 1, seen


@pytest.mark.parametrize("seed", [33, 57, 98])
def test_the_worst_case_methods_strategy_where_its_regret_is_the_least(seed):
    """Small CTP graphs with a rescue (the random graphs of test_ctp.py) where the worst-case
    method's strategy has the least regret and a worst case below every strategy that attains
    the value everywhere (the brute force over them): every engine returns it for exact under
    the default tie-break, and says so (docs/usage.md, "Tie-break"); the search may have one
    as cheap at hand already (its own strategy)."""
    rng = random.Random(seed)
    world = to_world(random_graph(rng, rng.randint(4, 5)), rescue=rng.randint(10, 25))
    spec = as_spec(world)
    assert "exact: the worst-case method's strategy lowers the worst case" in \
        check_tie_breaks(spec)
    for engine in ("explicit", "symbolic", "search"):
        made = make_engine(spec, engine)
        solution, planner = made.solve("exact"), made.solve("worst-case")
        ev = solution.evaluation
        assert (ev.regret, ev.worst_case_cost) == (planner.evaluation.regret,
                                                   planner.evaluation.worst_case_cost), engine
        if engine != "search" or "strategy_from" in solution.stats:
            assert solution.stats["strategy_from"] == "worst-case", engine
            assert "the worst-case method's strategy" in solution_lines(solution)[1]


def test_warehouse_by_hand():
    """The warehouse (tests/worlds.py). With the item picked (rack_a through the gate, seen at
    a1, or rack_b in aisle B) the robot is at j2 and goes to the sorter, which shows its
    pattern: pack 2 more ({pack, j2}), 6 ({returns, j2}), 9 ({j2}: back to j2, returns, pack);
    going straight from j2 to returns and pack (7) never beats the sorter's regret.

    - Aisle A first (j1 a1): open, rack_a and j2 at 7, then 9 / 13 / 16 against B = 9 / 13 / 14
      (regret 2); closed, aisle A is one-way, so a2 a3 j2 b2 rack_b b2 j2 at 11, then
      13 / 17 / 20 against B = 11 / 15 / 16 (aisle B): regret 4, worst case 20.
    - Aisle B first (j1 b1 b2 rack_b b2 j2 at 9, the gate never seen): 11 / 15 / 18 against
      B = 9 / 13 / 14 (the gate taken at its best, open): regret 4, worst case 18.

    Both attain the regret 4 at j1; the canonical rule (none) takes the first region declared,
    a1 (worst case 20, best case 9: gate open and {pack, j2}); the worst-case tie-break takes
    b1 (18, best case 11), the best-case one keeps a1."""
    spec = parse(WAREHOUSE, "warehouse.srg")
    expected = {"none": (4, 20, 9, "a1"), "worst-case": (4, 18, 11, "b1"),
                "best-case": (4, 20, 9, "a1")}
    for engine in (make_engine(spec, "explicit"), make_engine(spec, "symbolic"),
                   make_engine(spec, "symbolic", "autoref")):
        for tie_break, (regret, worst, best, first) in expected.items():
            s = engine.solve("exact", tie_break)
            ev = s.evaluation
            assert (ev.regret, ev.worst_case_cost, ev.best_case_cost) == (regret, worst, best)
            jammed = spec.world.environment("jammed").values
            assert engine.run(s.strategy, jammed).path[:3] == ("dock", "j1", first)
    default = solve(spec)   # auto: the search engine hands the tie-break to the layers
    assert default.tie_break == "worst-case"
    assert default.evaluation.worst_case_cost == 18
    assert default.evaluation.witness.path == (
        "dock", "j1", "b1", "b2", "rack_b", "b2", "j2", "sorter", "j2", "returns", "pack")


def test_search_engine_breaks_ties_or_says_why_not(monkeypatch):
    """On door worlds the search breaks ties itself (positive costs), or hands zero-cost
    worlds to the symbolic engine; its values are the explicit engine's. Past its budget it
    leaves them: the solution says "none" and why."""
    doors_only = "\n".join(line for line in WAREHOUSE.splitlines()
                            if not line.startswith(("successors", "environment")))
    for text, engine in ((doors_only, "search"),
                         (doors_only.replace("a1 -> a2 cost 1", "a1 -> a2 cost 0"), "symbolic")):
        spec = parse(text, "doors.srg")
        search, explicit = make_engine(spec, "search"), make_engine(spec, "explicit")
        for tie_break in TIE_BREAKS:
            got, ref = search.solve("exact", tie_break), explicit.solve("exact", tie_break)
            assert got.tie_break == tie_break
            if tie_break != "none":   # with none the search keeps a strategy of its own
                assert outcome(got) == outcome(ref)
                assert got.engine == engine
                assert engine == "search" or "zero-cost" in got.stats["fallback"]
    import symreg.engines.search.tiebreak as tiebreak

    def over_budget(self, roots):
        raise tiebreak.OverBudget
    monkeypatch.setattr(tiebreak.TieBreak, "solve", over_budget)
    unbroken = SearchEngine(parse(doors_only, "doors.srg")).solve("exact")
    assert unbroken.tie_break == "none" and "tests" in unbroken.stats["ties_unbroken"]
    # its own strategy, valued once the tie-break gave up
    own = SearchEngine(parse(doors_only, "doors.srg")).solve("exact", "none")
    assert outcome(unbroken) == outcome(own)


def test_methods_without_a_value_function():
    """paper and optimistic: no tie-break (null); one given explicitly is an error, the
    default and "none" are not."""
    spec = parse(WAREHOUSE, "warehouse.srg")
    engine = make_engine(spec, "explicit")     # the pipeline checks the tie-break
    for method in ("paper", "optimistic"):
        assert engine.solve(method).tie_break is None
        assert engine.solve(method, "none").tie_break is None
        with pytest.raises(SymregError, match="tie-break"):
            engine.solve(method, "best-case")
    with pytest.raises(SymregError, match="unknown tie-break"):
        solve(spec, tie_break="cheapest")
    rows = compare(spec, engine=engine, tie_break="best-case")
    assert {r.method: r.to_json()["tie_break"] for r in rows} == {
        "exact": "best-case", "worst-case": "best-case", "paper": None, "optimistic": None}


def test_command_line(tmp_path, capsys):
    path = tmp_path / "warehouse.srg"
    path.write_text(WAREHOUSE)
    assert main(["solve", str(path), "--json", "--quiet"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["tie_break"], out["regret"], out["worst_case_cost"]) == ("worst-case", 4, 18)
    assert main(["solve", str(path), "--method", "paper", "--tie-break", "worst-case",
                 "--quiet"]) == 2
    assert "eq. (14)" in capsys.readouterr().err
    assert main(["solve", str(path), "--method", "paper", "--quiet"]) == 0
    # strategy files record the tie-break; without one (none) they are as before
    files = {}
    for tie_break in TIE_BREAKS:
        files[tie_break] = tmp_path / f"{tie_break}.json"
        assert main(["solve", str(path), "--tie-break", tie_break, "-o",
                     str(files[tie_break]), "--quiet"]) == 0
    capsys.readouterr()
    assert read(files["worst-case"]).doc["tie_break"] == "worst-case"
    assert "tie_break" not in read(files["none"]).doc and read(files["none"]).tie_break == "none"
    assert main(["export", str(files["best-case"])]) == 0
    assert "exact strategy (tie-break best-case), regret 4" in capsys.readouterr().out
    assert main(["simulate", str(path), "--env", "witness", "--tie-break", "best-case",
                 "--json", "--quiet"]) == 0
    assert json.loads(capsys.readouterr().out)["cost"] == 20


def test_edited_tie_break_is_refused(tmp_path):
    from symreg.strategy import content_digest
    path = tmp_path / "warehouse.srg"
    path.write_text(WAREHOUSE)
    out = tmp_path / "s.json"
    assert main(["solve", str(path), "-o", str(out), "--quiet"]) == 0
    doc = json.loads(out.read_text())
    doc["tie_break"] = "cheapest"
    doc["digest"] = content_digest(doc)   # a consistent digest: the content check must see it
    out.write_text(json.dumps(doc))
    with pytest.raises(SymregError, match="tie-break 'cheapest'"):
        read(out)


def check_search_tie_break(spec, search, same_witness: bool) -> None:
    """The search's tie-broken strategy is the explicit engine's on every vertex it visits."""
    explicit = make_engine(spec, "explicit")
    for method in TIED:
        for tie_break in ("worst-case", "best-case"):
            ref, got = explicit.solve(method, tie_break), search.solve(method, tie_break)
            assert got.engine == "search" and got.tie_break == tie_break, got.stats
            assert outcome(got) == outcome(ref), (method, tie_break, to_srg(spec.world))
            if ref.strategy is None:
                continue
            if same_witness:
                assert got.evaluation.witness == ref.evaluation.witness, (method, tie_break)
            for v in reached(explicit.engine, ref.strategy.choose):
                assert got.strategy.choose(v) == ref.strategy.choose(v), (method, tie_break, v)


@settings(max_examples=100)
@given(worlds(max_regions=6, max_doors=4, patterns=False, max_cost=30, max_environments=0,
              chain=True))
def test_search_tie_break_on_door_worlds_with_metric_costs(world):
    """With every cost positive the search breaks ties itself, on the moves and the order the
    explicit engine uses: the same strategy on every vertex it visits, so the same values and
    the same witness, and the tie-broken strategy moves as the explicit one does."""
    assume(all(e.cost > 0 for e in world.edges))
    spec = parse(to_srg(world), "doors.srg")
    check_search_tie_break(spec, make_engine(spec, "search"), same_witness=True)


@settings(max_examples=100)
@given(worlds(max_regions=6, max_doors=3, patterns=True, max_cost=30, max_environments=0,
              chain=True))
def test_search_tie_break_on_pattern_worlds(world):
    """With successor patterns too (winning binding or not): the explicit engine's strategy
    on every vertex it visits, so the same values. (The witness may complete patterns it did
    not see otherwise; test_differential.py checks that it is a play attaining the regret.)"""
    assume(all(e.cost > 0 for e in world.edges))
    spec = parse(to_srg(world), "patterns.srg")
    search = make_engine(spec, "search")
    assume(any(f.kind == "pattern" for f in world.facts))
    check_search_tie_break(spec, search, same_witness=False)


def test_one_unseen_door_is_taken_at_its_best(cli, srg_file):
    out = cli("solve", srg_file(WAREHOUSE), "--engine", "explicit")
    assert "(1 other door the play does not see, taken at its best)" in out.out


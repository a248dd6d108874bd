"""Canadian Traveller graphs (symreg/worlds/ctp.py, ``generate.delaunay``) and the expected cost of a
strategy (symreg/pipeline/expected.py): the import's world, every bad file at its line and column, the
round trip between ``generate delaunay`` and ``import ctp``, and the expected cost against a
brute-force average over every environment."""

from __future__ import annotations

import heapq
import itertools
import json
import math
import random

import pytest

from helpers import MOTIVATING, random_graph
from symreg.api import make_engine, solve
from symreg.worlds.ctp import Graph, GraphEdge, graph_text, parse_graph, to_world
from symreg.errors import SpecError, SymregError
from symreg.pipeline.expected import RUNS, estimate, expected_cost
from symreg.worlds.generate import as_spec, delaunay, delaunay_points
from symreg.model import CLOSED
from symreg.language.parser import load
from symreg.play import walk
from symreg.language.printer import to_srg

SMALL = """\
c a small graph
c with comments, blank lines, and edges of every kind
p 4 5

e 1 2 0.5 3
e 2 4 0.25 4
e 1 3 0.1 2
e 3 4 0 5
e 1 4 1 9
"""


# ----- the import ------------------------------------------------------------------------------
def test_the_world_of_a_graph():
    world = to_world(parse_graph(SMALL, "small.graph", "small"))
    assert world.region_names == ("v1", "v2", "v3", "v4") and world.start == "v1"
    assert world.labels("v4") == {"goal"} and not world.labels("v1")
    assert world.task == "F goal" and world.where_possible
    # every uncertain edge a door with its probability, seen from both of its ends
    assert {d.name: d.p_closed for d in world.doors} == {"e1": 0.5, "e2": 0.25, "e3": 0.1}
    seen = {f.name: f.revealed_at for f in world.facts}
    assert seen == {"e1": {"v1", "v2"}, "e2": {"v2", "v4"}, "e3": {"v1", "v3"}}
    passages = {(e.source, e.target): (e.cost, e.door) for e in world.edges}
    assert passages[("v2", "v1")] == (3, "e1") and passages[("v1", "v2")] == (3, "e1")
    # p = 0: a known passage; p = 1: never there
    assert passages[("v3", "v4")] == (5, None) and passages[("v4", "v3")] == (5, None)
    assert ("v1", "v4") not in passages


def test_rescue_and_must():
    graph = parse_graph(SMALL)
    world = to_world(graph, where_possible=False, rescue=30)
    assert not world.where_possible
    rescue = {(e.source, e.target): e for e in world.edges if e.door is None}
    assert rescue[("v1", "v4")].cost == 30 and rescue[("v4", "v1")].cost == 30
    assert to_world(graph, rescue="sum").out_edges["v1"][-1].cost == 3 + 4 + 2 + 5 + 9
    # start and goal already joined by an edge: the rescue goes through a region of its own
    joined = Graph("g", 2, (GraphEdge(1, 2, 0.5, 4),))
    world = to_world(joined, rescue=7)
    assert "rescue" in world.region_names
    costs = {(e.source, e.target): e.cost for e in world.edges if e.door is None}
    assert costs[("v1", "rescue")] + costs[("rescue", "v2")] == 7
    assert costs[("v2", "rescue")] + costs[("rescue", "v1")] == 7
    with pytest.raises(SymregError, match="at least 2"):
        to_world(joined, rescue=1)


def test_the_task_names_only_the_goal():
    graph = parse_graph(SMALL)
    assert to_world(graph, task="F (goal & X goal)").task == "F (goal & X goal)"
    with pytest.raises(SymregError, match="names `p1`, but a CTP graph has one label"):
        to_world(graph, task="F (p1 & F goal)")
    with pytest.raises(SymregError, match="safety"):
        to_world(graph, task="G goal")


def test_the_world_reads_back_through_srg():
    world = to_world(parse_graph(SMALL, name="small"), rescue=12)
    assert as_spec(world).world == world


def test_import_on_the_command_line(cli, tmp_path):
    path = tmp_path / "small.graph"
    path.write_text(SMALL)
    out = tmp_path / "small.srg"
    r = cli("import", "ctp", path, "-o", out, "--rescue", "40", "--must")
    assert r.code == 0 and r.out == "", r.err
    assert "4 nodes, 5 edges (3 unknown doors, 1 known (p = 0), 1 left out (p = 1))" in r.err
    world = load(str(out)).world
    assert world == to_world(parse_graph(SMALL, name="small"), "F goal", False, 40)
    r = cli("import", "ctp", path)
    assert r.code == 0 and 'task "F goal" where possible' in r.out


@pytest.mark.parametrize("text, where, message", [
    ("", ":1:1:", "not a CTP graph: no `p V E` line"),
    ("c only a comment\n", ":1:1:", "no `p V E` line"),
    ("e 1 2 0.5 3\np 2 1\n", ":1:1:", "an edge before the `p V E` line"),
    ("p 3\n", ":1:4:", "`p` takes two fields"),
    ("p 3 x\n", ":1:5:", "E `x` is not a whole number"),
    ("p 1 0\n", ":1:3:", "at least 2 vertices"),
    ("p 2 1\np 2 1\n", ":2:1:", "a second `p` line; the graph was announced at line 1"),
    ("p 2 1\ne 1 2 0.5\n", ":2:10:", "`e` takes four fields u v p w"),
    ("p 2 1\ne 1 3 0.5 2\n", ":2:5:", "endpoint `3` is not a vertex: they are numbered 1 to 2"),
    ("p 2 1\ne 0 2 0.5 2\n", ":2:3:", "endpoint `0` is not a vertex"),
    ("p 2 1\ne 2 2 0.5 2\n", ":2:5:", "the edge joins vertex 2 to itself"),
    ("p 3 2\ne 1 2 0.5 2\ne 2 1 0.1 4\n", ":3:3:",
     "a second edge between vertices 1 and 2; the first is at line 2"),
    ("p 2 1\ne 1 2 1.5 2\n", ":2:7:", "probability `1.5` is not a number between 0 and 1"),
    ("p 2 1\ne 1 2 -0.1 2\n", ":2:7:", "probability `-0.1`"),
    ("p 2 1\ne 1 2 nan 2\n", ":2:7:", "probability `nan`"),
    ("p 2 1\ne 1 2 0.5 2.5\n", ":2:11:", "cost `2.5` is not a positive integer"),
    ("p 2 1\ne 1 2 0.5 0\n", ":2:11:", "cost `0` is not a positive integer"),
    ("p 3 1\ne 1 2 0.5 2\ne 2 3 0.5 2\n", ":3:1:", "more edges than the 1 that the `p` line"),
    ("p 3 2\ne 1 2 0.5 2\n", ":1:1:", "the `p` line announces 2 edges but the file has 1"),
    ("p 2 1\nx 1 2\n", ":2:1:", "starts with `c`, `p` or `e`, not `x`"),
    (b"p 2 1\n\xff\n", ":1:1:", "not a UTF-8 text file"),
])
def test_bad_graphs(cli, tmp_path, text, where, message):
    path = tmp_path / "bad.graph"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    out = tmp_path / "w.srg"
    r = cli("import", "ctp", path, "-o", out)
    assert r.code == 2
    first = r.err.splitlines()[0]
    assert first.startswith(f"{path}{where} error: ") and message in first, r.err
    assert "Traceback" not in r.err and not out.exists()
    if not isinstance(text, bytes):
        with pytest.raises(SpecError):
            parse_graph(text)


def test_bad_options(cli, capsys, tmp_path):
    path = tmp_path / "small.graph"
    path.write_text(SMALL)
    for options, message in ((["--rescue", "0"], "the rescue passage costs a positive integer, not 0"),
                             (["--rescue", "x"], "not an integer cost or `sum`"),
                             (["--task", "F p1"], "names `p1`")):
        try:
            r = cli("import", "ctp", path, "-o", tmp_path / "w.srg", *options)
        except SystemExit as stop:      # argparse's own refusal: exit 2, usage on stderr
            assert stop.code == 2 and message in capsys.readouterr().err
            continue
        assert r.code == 2 and message in r.err and not (tmp_path / "w.srg").exists()
    r = cli("import", "ctp", tmp_path / "none.graph")
    assert r.code == 2 and r.err.strip() == \
        f"{tmp_path / 'none.graph'}: error: cannot read the graph: No such file or directory"


# ----- generate delaunay -----------------------------------------------------------------------
@pytest.mark.parametrize("nodes, uncertain, seed", [(5, 1.0, 0), (8, 1.0, 3), (20, 1.0, 1),
                                                    (30, 0.25, 2)])
def test_delaunay_graphs(nodes, uncertain, seed):
    graph = delaunay(nodes, uncertain, seed)
    assert graph == delaunay(nodes, uncertain, seed)
    assert parse_graph(graph_text(graph), name=graph.name) == graph
    edges = graph.edges
    # a triangulation of points in general position: planar, connected, at least the hull
    assert nodes - 1 <= len(edges) <= 3 * nodes - 6
    assert all(e.cost >= 1 and 1 <= e.u < e.v <= nodes for e in edges)
    assert sorted((e.u, e.v) for e in edges) == [(e.u, e.v) for e in edges]
    reached, todo = {1}, [1]
    while todo:
        x = todo.pop()
        for e in edges:
            for a, b in ((e.u, e.v), (e.v, e.u)):
                if a == x and b not in reached:
                    reached.add(b)
                    todo.append(b)
    assert reached == set(range(1, nodes + 1))
    uncertain_edges = [e for e in edges if e.p > 0]
    assert all(0 < e.p < 1 for e in uncertain_edges)
    if uncertain == 1:
        assert len(uncertain_edges) == len(edges)
    else:
        assert 0 < len(uncertain_edges) < len(edges)
    assert all(e.p == 0 for e in delaunay(nodes, 0.0, seed).edges)


@pytest.mark.parametrize("seed", range(4))
def test_delaunay_geometry(seed):
    """Against the points: start and goal the farthest pair, costs the rounded lengths, and the
    edges exactly those of the triangles whose circumcircle holds no other point."""
    n = 12
    graph, points = delaunay(n, 1.0, seed), delaunay_points(n, seed)
    assert all(1 <= x <= 100 and 1 <= y <= 100 for x, y in points)
    far = max(math.dist(a, b) for a in points for b in points)
    assert math.dist(points[0], points[-1]) == far
    assert all(e.cost == max(1, round(math.dist(points[e.u - 1], points[e.v - 1])))
               for e in graph.edges)
    empty = set()
    for i, j, k in itertools.combinations(range(n), 3):
        centre, radius = _circumcircle(points[i], points[j], points[k])
        if centre and all(math.dist(centre, points[m]) > radius
                          for m in range(n) if m not in (i, j, k)):
            empty |= {(i + 1, j + 1), (i + 1, k + 1), (j + 1, k + 1)}
    assert {(e.u, e.v) for e in graph.edges} == empty


def _circumcircle(a, b, c):
    d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
    if abs(d) < 1e-12:
        return None, 0.0
    sa, sb, sc = (p[0] ** 2 + p[1] ** 2 for p in (a, b, c))
    centre = ((sa * (b[1] - c[1]) + sb * (c[1] - a[1]) + sc * (a[1] - b[1])) / d,
              (sa * (c[0] - b[0]) + sb * (a[0] - c[0]) + sc * (b[0] - a[0])) / d)
    return centre, math.dist(centre, a)


def test_generate_is_deterministic_and_meets_import(cli, tmp_path):
    files = []
    for i in range(2):
        files.append(tmp_path / f"{i}" / "delaunay9_s4.graph")
        files[-1].parent.mkdir()
        r = cli("generate", "delaunay", "--nodes", 9, "--seed", 4, "--format", "graph",
                "-o", files[-1])
        assert r.code == 0, r.err
    assert files[0].read_bytes() == files[1].read_bytes()
    other = tmp_path / "other.graph"
    cli("generate", "delaunay", "--nodes", 9, "--seed", 5, "--format", "graph", "-o", other)
    assert other.read_bytes() != files[0].read_bytes()
    for options in ([], ["--rescue", "sum", "--must"]):
        imported, generated = tmp_path / "imported.srg", tmp_path / "generated.srg"
        assert cli("import", "ctp", files[0], "-o", imported, *options).code == 0
        assert cli("generate", "delaunay", "--nodes", 9, "--seed", 4, "-o", generated,
                   *options).code == 0
        assert load(str(imported)).world == load(str(generated)).world
    r = cli("generate", "delaunay", "--nodes", 9, "--format", "graph", "--rescue", "9")
    assert r.code == 2 and "--rescue shapes the world" in r.err
    for bad, message in ((["--nodes", 2], "at least 3 nodes"),
                         (["--nodes", 5, "--uncertain", "1.5"], "between 0 and 1")):
        r = cli("generate", "delaunay", *bad)
        assert r.code == 2 and message in r.err


@pytest.mark.parametrize("nodes, uncertain, seed, rescue", [
    (5, 1.0, 0, 150), (5, 1.0, 0, None), (7, 0.6, 1, None), (7, 0.5, 4, None),
    (8, 0.6, 6, None), pytest.param(7, 1.0, 0, None, marks=pytest.mark.slow)])
def test_delaunay_worlds_solve_alike(nodes, uncertain, seed, rescue):
    """The three engines solve generated CTP worlds (where possible, some of whose worlds leave
    no way to the goal; or with a rescue) to the same regret, which their strategies attain in
    their runs, and report those strategies' expected costs, each the average of its runs."""
    world = to_world(delaunay(nodes, uncertain, seed), rescue=rescue)
    spec = as_spec(world)
    regrets = set()
    for name in ("explicit", "search", "symbolic"):
        engine = make_engine(spec, name)
        solution = solve(spec, engine=engine)
        assert solution.evaluation.winning
        runs = [engine.run(solution.strategy, actual) for actual in world.all_environments()]
        assert all(run.finished for run in runs)
        assert solution.regret == max(run.cost - run.best_response_cost for run in runs)
        assert any(run.stopped for run in runs) == (rescue is None)
        average, _ = _brute_force(world, engine, solution.strategy)
        assert solution.expected.value == pytest.approx(average)
        regrets.add(solution.regret)
    assert len(regrets) == 1


def _search_against_explicit(seeds) -> int:
    """The search's regret (exact) and worst case (worst-case) on small Delaunay graphs where
    possible, every edge or most of them unknown, equal the explicit engine's: its lower
    bounds there (the proof of impossibility a robot owes, docs/design.md) never overshoot."""
    compared = 0
    for seed in seeds:
        world = to_world(delaunay(5 + seed % 3, 1.0 if seed % 2 else 0.7, seed))
        if len(world.doors) > 11:
            continue
        spec = as_spec(world)
        for method in ("exact", "worst-case"):
            a, b = (make_engine(spec, name).solve(method, "none").evaluation
                    for name in ("explicit", "search"))
            value = "regret" if method == "exact" else "worst_case_cost"
            assert getattr(a, value) == getattr(b, value), (seed, method)
        compared += 1
    return compared


def test_the_search_agrees_on_random_graphs():
    assert _search_against_explicit(range(30)) > 15


@pytest.mark.slow
def test_the_search_agrees_on_more_random_graphs():
    assert _search_against_explicit(range(30, 430)) > 200


def test_the_tie_break_is_never_worse_than_the_searchs_own_strategy():
    """The default tie-break's worst case is at most that of the search's own strategy, which
    has the same regret (on seeds 1 and 5 it was above it: 1065 against 1035, 910 against
    856)."""
    for seed in range(7):
        spec = as_spec(to_world(delaunay(7, 1.0, seed), rescue="sum"))
        tied, own = (make_engine(spec, "search").solve("exact", t).evaluation
                     for t in ("worst-case", "none"))
        assert tied.regret == own.regret and tied.worst_case_cost <= own.worst_case_cost, seed


# ----- the expected cost -----------------------------------------------------------------------
def _probability(world, actual) -> float:
    return math.prod(d.p_closed if v == CLOSED else 1 - d.p_closed
                     for d, v in zip(world.doors, actual))


def _brute_force(world, engine, strategy) -> tuple[float, int]:
    """The average of the strategy's cost over every environment, each weighted by its
    probability (a run that stops where possible counts its cost so far), and how many runs
    stopped."""
    total, stopped = 0.0, 0
    for actual in world.all_environments():
        run = engine.run(strategy, actual)
        assert run.reached or run.stopped
        stopped += run.stopped
        total += _probability(world, actual) * run.cost
    return total, stopped


@pytest.mark.parametrize("engine, rescue", [("explicit", True), ("search", True),
                                            ("explicit", False), ("search", False)])
def test_expected_cost_is_the_average_over_environments(engine, rescue):
    """With a rescue every run reaches the goal; without one, where possible, some stop. The
    search values its strategy on the vertices its evaluation found, the explicit engine by
    the walk over named vertices."""
    rng = random.Random(27)
    branching = stopped = 0
    for _ in range(12):
        world = to_world(random_graph(rng, rng.randint(3, 5)),
                         rescue=rng.randint(10, 25) if rescue else None)
        spec = as_spec(world)
        eng = make_engine(spec, engine)
        solution = solve(spec, engine=eng, tie_break="best-case")   # (it explores)
        assert solution.expected.reason is None
        costs = {eng.run(solution.strategy, a).cost for a in world.all_environments()}
        branching += len(costs) > 1
        average, stops = _brute_force(world, eng, solution.strategy)
        stopped += stops
        assert solution.expected.value == pytest.approx(average)
    assert branching >= 6     # most of the strategies do not just take the rescue
    assert (stopped == 0) == rescue


class ReplanOrStop:
    """The optimistic traveller where possible: the shortest path over the passages not known
    closed, or stop when there is none (a strategy that stops in some worlds)."""

    def __init__(self, world):
        self.world = world

    def choose(self, v):
        x, _, knowledge = v
        w = self.world
        best, first, heap = {x: 0}, {}, [(0, x, None)]
        while heap:
            d, y, step = heapq.heappop(heap)
            if d > best[y]:
                continue
            if "goal" in w.labels(y):
                return step
            for e in w.out_edges[y]:
                gate = w.gates.get(e)
                if gate is not None and knowledge[gate[0]] == CLOSED:
                    continue
                if d + e.cost < best.get(e.target, math.inf):
                    best[e.target] = d + e.cost
                    heapq.heappush(heap, (d + e.cost, e.target, step or e.target))
        return None

    def relation(self, enc):
        raise NotImplementedError


def test_a_run_that_stops_counts_its_cost_so_far():
    rng = random.Random(3)
    stopped = 0
    for _ in range(15):
        world = to_world(random_graph(rng, rng.randint(3, 6)))
        spec = as_spec(world)
        strategy = ReplanOrStop(world)
        expected = expected_cost(world, spec.automaton, strategy, seconds=math.inf)
        total = 0.0
        for actual in world.all_environments():
            w = walk(world, spec.automaton, strategy.choose,
                     lambda k, x, q: next(world.reveal_in(k, x, actual)))
            stopped += w.ending == "stopped"
            total += _probability(world, actual) * w.cost
        assert expected.value == pytest.approx(total)
    assert stopped > 0


def test_past_the_budget_the_expected_cost_is_estimated_within_its_interval():
    """A walk cut short gives way to the estimate: the mean of seeded runs in worlds drawn with
    the doors' probabilities, whose 95 % interval holds the exact figure on nearly every graph
    (it is a 95 % interval: 14 of 16 at least)."""
    rng = random.Random(5)
    held, cut_short = 0, 0
    for _ in range(16):
        world = to_world(random_graph(rng, rng.randint(4, 6)))
        spec = as_spec(world)
        strategy = solve(spec, engine="search").strategy
        exact = expected_cost(world, spec.automaton, strategy, seconds=math.inf)
        cut = expected_cost(world, spec.automaton, strategy, seconds=0.0, floor=2)
        if cut.samples is not None:     # (a strategy of two vertices is walked whole)
            cut_short += 1
            assert (cut.samples, cut.seed, cut.reason) == (RUNS[0], 0, None)
        big = estimate(world, spec.automaton, strategy.choose, 0.0, runs=(2000, 2000))
        assert big.samples == 2000 and big.ci95 >= 0
        held += abs(big.value - exact.value) <= big.ci95
    assert cut_short > 8 and held >= 14


def test_no_expected_cost_without_probabilities(cli, tmp_path):
    world = to_world(delaunay(6, 1.0, 0), rescue=150)
    # a door without a probability: no figure, and why
    text = to_srg(world).replace(f" closed with probability {world.doors[0].p_closed!r}", "", 1)
    path = tmp_path / "w.srg"
    path.write_text(text)
    out = json.loads(cli("solve", path, "--json", "--quiet").out)
    assert out["expected_cost"] is None and out["expected_cost_reason"] == \
        "door e1 has no probability"
    # no probability at all: not reported
    out = json.loads(cli("solve", MOTIVATING, "--json", "--quiet").out)
    assert "expected_cost" not in out
    r = cli("solve", path, "--quiet")
    assert "expected cost not computed: door e1 has no probability" in r.out
    # nor when it is estimated (an anytime solve stopped short of memory estimates it)
    spec = load(path)
    assert estimate(spec.world, spec.automaton, lambda v: None, 0.0).reason == \
        "door e1 has no probability"


def test_compare_sets_the_expected_costs_side_by_side(cli, tmp_path):
    path = tmp_path / "d.srg"
    cli("generate", "delaunay", "--nodes", 5, "--rescue", 150, "-o", path)
    rows = json.loads(cli("compare", path, "--methods", "exact,optimistic", "--json",
                          "--quiet").out)
    world = load(str(path)).world
    spec = as_spec(world)
    for row in rows:
        solution = solve(spec, row["method"])
        assert row["expected_cost"] == pytest.approx(solution.expected.value)
    table = cli("compare", path, "--methods", "exact,optimistic", "--quiet").out
    assert "| expected cost |" in table and "each door closed independently" in table
    assert "expected cost" not in cli("compare", MOTIVATING, "--quiet").out

"""Anytime answers are certified: stopped at any budget, L <= V* <= regret(s) <= U.

A solve with limits (a test budget here: deterministic, unlike seconds) returns the best
strategy it proved and a ``Certificate``: its lower bound never exceeds the least regret (the
explicit engine's), the returned strategy's regret (evaluated again on the explicit arena)
lies between them and never exceeds the printed upper bound, and ``optimal`` only where they
meet. Every engine answers; the ones that cannot stop early prove the least regret.
"""

from __future__ import annotations

import json
import random
from dataclasses import replace

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from symreg.api import make_engine, solve
from symreg.engines.base import Limits
from symreg.engines.explicit.evaluate import evaluate
from symreg.errors import SymregError
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.outputs.report import format_solution
from symreg.worlds.ctp import to_world
from symreg.worlds.generate import as_spec, delaunay
from helpers import random_graph as _random_graph
from worlds import worlds


def check_certified(spec, tests: int, engine: str = "auto") -> str:
    """The certificate of a solve stopped after ``tests`` tests, against the explicit engine;
    what happened, for the tests' events."""
    explicit = make_engine(spec, "explicit")
    if not explicit.winnable:
        return "not winnable"
    least = explicit.solve("exact", "none").regret
    solution = make_engine(spec, engine).solve("exact", None, Limits(tests=tests))
    c = solution.certificate
    assert c is not None and c.lower <= least, (c, least, to_srg(spec.world))
    if solution.evaluation is None:           # no strategy proven within the budget
        assert c.upper is None and solution.strategy is None
        return "no strategy in time"
    again = evaluate(explicit.engine.arena, explicit.engine.best, solution.strategy.choose)
    assert again.winning, to_srg(spec.world)
    assert least <= again.regret <= c.upper == solution.regret, (least, again.regret, c)
    if c.evaluated:
        assert again.regret == c.upper
    assert c.optimal == (c.lower == c.upper)
    if c.optimal:
        assert c.upper == least and c.gap == 0
    return "optimal" if c.optimal else "stopped"


@settings(max_examples=120)
@given(worlds(max_regions=5, max_doors=3, max_environments=0, chain=True),
       st.integers(0, 60), st.booleans())
def test_random_worlds_stopped_anywhere(world, tests, where_possible):
    spec = parse(to_srg(replace(world, where_possible=where_possible)), "<random>")
    assume(spec.world.environment_count <= 64)
    check_certified(spec, tests)


@pytest.mark.parametrize("seed", range(24))
def test_ctp_graphs_stopped_anywhere(seed):
    """Canadian Traveller graphs, every edge uncertain, the task owed where possible: the
    search's regime, where no passage is sure and only a proof gives an upper bound."""
    rng = random.Random(seed)
    world = to_world(_random_graph(rng, rng.randint(4, 6)))
    for tests in (0, rng.randint(1, 30), rng.randint(30, 300)):
        check_certified(as_spec(world), tests)


@pytest.mark.parametrize("engine", ["explicit", "symbolic", "search"])
def test_every_engine_answers_with_a_certificate(engine):
    spec = as_spec(to_world(delaunay(6, seed=3)))
    assert check_certified(spec, 0, engine) == ("stopped" if engine == "search" else "optimal") \
        or engine == "search"


def test_a_gap_stops_the_search_once_the_bounds_are_close():
    spec = as_spec(to_world(delaunay(7, seed=1)))
    least = make_engine(spec, "explicit").solve("exact", "none").regret
    solution = solve(spec, gap=0.5)
    c = solution.certificate
    assert c.lower <= least <= c.upper and c.gap <= 0.5
    exact = solve(spec, gap=0.0)
    assert exact.certificate.optimal and exact.regret == least


def test_without_limits_nothing_changes():
    spec = as_spec(to_world(delaunay(6, seed=0)))
    plain = solve(spec)
    assert plain.certificate is None and "optimal" not in plain.to_json()


def test_the_command_line_prints_what_is_proven(cli, srg_file, tmp_path):
    spec = srg_file(to_srg(to_world(delaunay(7, seed=1))))
    out = cli("solve", spec, "--gap", "0.5", "--json", "-o", tmp_path / "s.json")
    assert out.code == 0
    answer = json.loads(out.out)
    assert answer["lower_bound"] <= answer["regret"] and answer["gap"] <= 0.5
    assert answer["optimal"] == (answer["lower_bound"] == answer["regret"])
    values = json.loads((tmp_path / "s.json").read_text())["values"]
    assert values["lower_bound"] == answer["lower_bound"] and "optimal" in values
    text = cli("solve", spec, "--gap", "0.5")
    assert text.code == 0 and ("regret at most" in text.out or "proven" in text.out)
    for bad in (("--gap", "1.5"), ("--time-limit", "0")):
        with pytest.raises(SystemExit) as refused:      # argparse's usage error
            cli("solve", spec, *bad)
        assert refused.value.code == 2


def test_limits_are_checked():
    spec = as_spec(to_world(delaunay(5, seed=0)))
    for limits in (Limits(seconds=-1), Limits(gap=1.0), Limits(tests=-2)):
        with pytest.raises(SymregError):
            make_engine(spec).solve("exact", None, limits)


@pytest.mark.parametrize("engine", ["explicit", "symbolic", "search"])
def test_a_strategy_files_certificate_can_be_checked(cli, srg_file, tmp_path, engine):
    """simulate --strategy FILE --env witness values the file's strategy exactly (any engine)
    and runs it in the world attaining its regret: the printed regret, where it was evaluated."""
    spec = srg_file(to_srg(to_world(delaunay(7, seed=1))))
    strategy = tmp_path / "s.json"
    solved = json.loads(cli("solve", spec, "--tie-break", "none", "--gap", "0.5", "--json",
                            "-o", strategy).out)
    run = cli("simulate", spec, "--strategy", strategy, "--env", "witness", "--engine", engine,
              "--json")
    assert run.code == 0, run.err
    assert json.loads(run.out)["regret"] == solved["regret"]


def test_the_page_of_an_anytime_strategy_says_it_is_not_proven_least(cli, srg_file, tmp_path):
    from symreg.outputs.view import page_data
    from symreg.strategy import read
    spec_path = srg_file(to_srg(to_world(delaunay(7, seed=1))))
    strategy, page = tmp_path / "s.json", tmp_path / "s.html"
    answer = json.loads(cli("solve", spec_path, "--tie-break", "none", "--gap", "0.5",
                            "--json", "-o", strategy).out)
    assert cli("view", strategy, "--spec", spec_path, "-o", page).code == 0
    values = page_data(parse(spec_path.read_text(), str(spec_path)), read(strategy))["values"]
    assert (values["optimal"], values["lower_bound"]) == (answer["optimal"], answer["lower_bound"])
    assert "not proven least" in page.read_text()


def test_compare_shows_what_an_anytime_row_proves():
    from symreg.api import compare
    from symreg.outputs.report import format_comparison
    spec = as_spec(to_world(delaunay(7, seed=1)))
    rows = [r.to_json() for r in compare(spec, methods=["exact", "worst-case"], gap=0.99)]
    exact, planner = rows
    assert exact["lower_bound"] <= exact["regret"] and "optimal" not in planner
    table = format_comparison(rows)
    assert (f"<= {exact['regret']} (>= {exact['lower_bound']})" in table) == (not exact["optimal"])


def test_compare_under_a_time_limit_leaves_out_a_row_that_cannot_stop_early():
    """Only the exact method answers early: any other row gets the limit and is left out past
    it, rather than holding the comparison (the paper's default budget is as before)."""
    from argparse import Namespace
    from symreg.cli.compare import _budget, paper_budget
    args = Namespace(time_limit=3.0, methods=["exact", "worst-case", "paper"])
    assert _budget(args, "exact", True, [])[0] is None
    seconds, why = _budget(args, "worst-case", True, [])
    assert seconds == 3.0 and "time limit of 3 s" in why
    assert _budget(args, "paper", True, [])[0] == paper_budget([])
    assert _budget(Namespace(time_limit=None, methods=[]), "worst-case", True, [])[0] is None


def test_a_limit_that_comes_during_the_tie_break_leaves_ties_unbroken():
    """The value proven within the test budget, the tie-break after it stopped by the same
    budget: the search's own strategy, of least regret, with the ties unbroken saying why."""
    spec = as_spec(to_world(delaunay(5, seed=3)))
    engine = make_engine(spec, "search")
    least = make_engine(spec, "explicit").solve("exact", "none").regret
    stopped = 0
    for tests in range(10, 200, 10):
        solution = engine.solve("exact", "best-case", Limits(tests=tests))
        c = solution.certificate
        assert c.lower <= least <= solution.regret <= c.upper
        if solution.stats.get("ties_unbroken") == "the tie-break was stopped at the test budget":
            stopped += 1
            assert c.optimal and solution.regret == least and solution.tie_break == "none"
    assert stopped > 0


@pytest.mark.parametrize("seed", range(4))
def test_memory_running_short_stops_the_search_with_its_best_strategy(monkeypatch, seed):
    """Past its share of --max-memory the search stops as at its time limit (its peak read
    here as what a probe reports, after a random number of looks): the strategy it proved,
    certified, never valued vertex by vertex (that would take the memory left), its expected
    cost estimated."""
    import symreg.engines.search as search
    rng = random.Random(seed)
    spec = as_spec(to_world(delaunay(6, seed=seed)))
    limit, looks = 2**40, iter(range(rng.randint(0, 12), -1, -1))
    monkeypatch.setattr(search, "_peak", lambda: 0 if next(looks, 0) else
                        int((search.MEMORY_SHARE + 0.1) * limit))
    explicit = make_engine(spec, "explicit")
    least = explicit.solve("exact", "none").regret
    solution = make_engine(spec, "search", max_memory=limit).solve("exact", None,
                                                                   Limits(tests=10**6))
    c = solution.certificate
    assert c.lower <= least <= solution.regret <= c.upper
    if c.stopped == "memory limit":
        assert not c.evaluated and solution.expected.samples is not None
        text = format_solution(solution)
        assert "stopped at the memory limit" in text and "memory being short" in text
        again = evaluate(explicit.engine.arena, explicit.engine.best, solution.strategy.choose)
        assert least <= again.regret <= c.upper
    else:       # proven before the probe said so
        assert c.optimal


def test_a_time_limit_holds_for_a_method_that_cannot_stop_early():
    """``solve --method optimistic --time-limit S`` stops at S saying why (exit 2), as
    ``--timeout`` would, where the limit comes first; the exact method keeps its anytime
    answer, a strategy file simulated is valued within S by itself, bench limits each run."""
    from argparse import Namespace
    from symreg.cli import _hard_limit
    from symreg.cli.bench import bench_command
    from symreg.cli.simulate import simulate_command
    from symreg.cli.solve import solve_command

    def limit(**given):
        args = dict(run=solve_command, method="exact", timeout=None, time_limit=None,
                    strategy=None)
        return _hard_limit(Namespace(**{**args, **given}))
    seconds, message = limit(method="optimistic", time_limit=3.0)
    assert seconds == 3.0 and message.startswith("the optimistic method had not finished")
    assert limit(method="worst-case", time_limit=3.0, timeout=10.0)[0] == 3.0
    assert limit(method="worst-case", time_limit=3.0, timeout=2.0) == (2.0, None)
    assert limit(time_limit=3.0) == (None, None)
    assert limit(run=simulate_command, method="paper", time_limit=3.0)[0] == 3.0
    assert limit(run=simulate_command, method="paper", time_limit=3.0,
                 strategy="s.json") == (None, None)
    assert limit(run=bench_command, timeout=300.0, time_limit=3.0) == (None, None)

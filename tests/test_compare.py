"""``symreg compare``: the rows that finished when a limit stops it (shown, drawn, its exit
code), the seconds its runs take, the mean cost exact where the plays are few and over a sample
said so where they are many, the paper's method last (and not where possible), its claimed
regret explained on the plot; and the plays behind the exact means, against every run."""

from __future__ import annotations

import json
import time
from collections import Counter
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import symreg.api
from helpers import FIREFIGHTING, MAPS, MOTIVATING
from symreg.engines.explicit import ExplicitEngine
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from symreg.outputs import plot
from symreg.outputs.plot import comparisons
from symreg.worlds.generate import city
from worlds import BINDING, worlds

TRAP = BINDING["trap"] + "environment shut { d closed }\n"

def test_compare_says_when_costs_are_a_sample(cli, srg_file, monkeypatch):
    monkeypatch.setattr(symreg.api, "PLAYS", 0)               # no walk over every play
    monkeypatch.setattr(symreg.api, "SAMPLE_SHARE", float("inf"))   # the whole sample
    many = srg_file(to_srg(city(5, 11, 0)), "many.srg")      # 2^11 environments
    out = cli("compare", many, "--methods", "exact")
    assert out.code == 0 and out.out.count("\n| exact") == 1
    assert "over a sample of 1000 environments (seed 0), not all of them" in out.out
    row, = json.loads(cli("compare", many, "--methods", "exact", "--json").out)
    assert (row["environments"], row["sample_seed"]) == (1000, 0)
    few = srg_file(to_srg(city(3, 4, 0)), "few.srg")          # 2^4 environments
    out = cli("compare", few, "--methods", "worst-case,exact")
    assert "sample" not in out.out and "| 0/16 " in out.out
    assert out.out.index("| worst-case") < out.out.index("| exact")


def test_compare_keeps_the_rows_that_finished(cli, srg_file, paper_out_of_time):
    out = cli("compare", srg_file(TRAP), "--methods", "exact,paper,worst-case")
    assert out.code == 0 and out.err == "the time limit of 9 s was reached\n"   # exact is there
    lines = out.out.splitlines()
    assert lines[2].startswith("| exact ") and lines[2].split("|")[2].strip() == "0"
    assert lines[3].split("|")[1:3] == [" paper      ", " time limit "]
    assert lines[4].split("|")[1:3] == [" worst-case ", " not run    "]
    assert lines[5] == "stopped by the time limit: paper did not finish; worst-case did not start"
    assert lines[6] == "tie-break: worst-case for exact"   # paper has none; worst-case not run
    as_json = json.loads(cli("compare", srg_file(TRAP), "--methods", "exact,paper", "--json").out)
    assert as_json[1] == {"method": "paper", "finished": False}


def slow_runs(monkeypatch, seconds: float) -> list:
    """Every run of the explicit engine takes ``seconds`` longer; the list records them."""
    runs, run = [], ExplicitEngine.run

    def slow(self, *args, **kwargs):
        time.sleep(seconds)
        runs.append(args)
        return run(self, *args, **kwargs)

    monkeypatch.setattr(ExplicitEngine, "run", slow)
    return runs


def test_compare_seconds_count_the_runs(monkeypatch):
    spec = parse(TRAP, "trap.srg")
    runs = slow_runs(monkeypatch, 0.05)
    walk = symreg.api.every_play
    monkeypatch.setattr(symreg.api, "every_play", lambda *a: time.sleep(0.05) or walk(*a))
    row, = symreg.api.compare(spec, ["exact"], engine="explicit")
    assert len(runs) == 1   # the named environment (the two worlds: every play at once)
    assert row.run_seconds >= 2 * 0.05 and row.seconds == row.solution.seconds + row.run_seconds
    assert row.to_json()["seconds"] == round(row.seconds, 4)
    assert row.to_json()["run_seconds"] == round(row.run_seconds, 4)


def test_compare_time_limit_covers_the_runs(cli, srg_file, monkeypatch):
    slow_runs(monkeypatch, 2.0)
    out = cli("compare", srg_file(TRAP), "--engine", "explicit", "--methods", "exact,paper",
              "--timeout", "1")
    assert out.code == 2 and out.err == "the time limit of 1 s was reached\n"
    assert out.out.splitlines()[2].split("|")[1:3] == [" exact  ", " time limit "]


def test_compare_takes_the_mean_exactly_where_plays_are_few(cli, tmp_path):
    """16.7 M environments, a few hundred plays: the mean over every one, and the seconds of
    the runs in a column of their own."""
    from symreg.worlds.movingai import import_map, srg_text
    world = tmp_path / "rooms24.srg"
    world.write_text(srg_text(import_map(MAPS / "room-64-64-8.map", doors=24, seed=0,
                                         task="F p1", labels={"p1": (50, 50)})))
    r = cli("compare", world, "--methods", "exact,optimistic", "--json", "--quiet")
    assert r.code == 0, r.err
    rows = json.loads(r.out)
    assert [(j["environments"], j["sample_seed"]) for j in rows] == [(2**24, None)] * 2
    assert all(0 <= j["run_seconds"] <= j["seconds"] for j in rows)
    table = cli("compare", world, "--methods", "exact", "--quiet").out
    assert "| of which runs |" in table and "| 0/16777216 |" in table and "sample" not in table


@pytest.fixture
def compared(monkeypatch):
    """The comparison figures the command line draws (and writes)."""
    figures = []
    real = comparisons.comparison_figure
    monkeypatch.setattr(comparisons, "comparison_figure",
                        lambda rows, **kw: figures.append(real(rows, **kw)) or figures[-1])
    return figures


def test_a_comparison_a_limit_cut_short_is_shown_and_drawn(cli, tmp_path, paper_out_of_time,
                                                           compared):
    out = tmp_path / "c.png"
    r = cli("compare", MOTIVATING, "--plot", out)
    assert r.code == 0 and r.err == "the time limit of 9 s was reached\n"
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ticks = [t.get_text() for t in compared[0].axes[0].get_xticklabels()]
    assert ticks == ["exact", "worst-case", "optimistic", "paper\n(did not finish)"]
    assert "| paper      | time limit |" in r.out
    nothing = cli("compare", MOTIVATING, "--methods", "paper", "--plot", tmp_path / "n.png")
    assert nothing.code == 2 and not (tmp_path / "n.png").exists()


def test_a_sample_says_so_on_the_plot_and_stops_at_a_share_of_the_solve(cli, srg_file,
                                                                          monkeypatch, compared):
    import symreg.api
    from symreg.worlds.generate import city
    monkeypatch.setattr(symreg.api, "PLAYS", 0)              # as if the plays were many
    monkeypatch.setattr(symreg.api, "SAMPLE_SHARE", 0.0)     # the least sample
    many = srg_file(to_srg(city(5, 11, 0)), "many.srg")      # 2^11 environments
    r = cli("compare", many, "--methods", "exact", "--plot", many.with_suffix(".png"))
    assert r.code == 0, r.err
    assert "over a sample of 100 environments (seed 0), not all of them" in r.out
    assert "over a sample of 100 environments (seed 0)" in compared[0].texts[0].get_text()


def test_the_papers_claimed_regret_is_explained_on_the_plot(compared):
    from symreg.api import compare
    spec = load(FIREFIGHTING)
    fig = plot.comparison_figure(compare(spec, engine="explicit"))
    ticks = [t.get_text() for t in fig.axes[0].get_xticklabels()]
    assert "paper\n(claims regret 14)" in ticks
    assert any("a negative one is no regret at all" in t.get_text().replace("\n", " ")
               for t in fig.texts)


def test_compare_runs_the_paper_last_and_not_where_possible():
    from symreg.api import comparable
    spec = load(MOTIVATING)
    assert comparable(spec) == ("exact", "worst-case", "optimistic", "paper")
    assert comparable(spec.where_possible()) == ("exact", "worst-case", "optimistic")


def test_a_command_killed_at_its_limit_exits_as_its_rows_say():
    """Killed inside a long C call, a comparison with rows finished is still usable."""
    import signal
    import time

    from symreg.runtime import deadline

    def stuck() -> int:
        deadline.report({"method": "exact"})
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})   # as inside CUDD
        time.sleep(30)
        return 1

    seen = []
    assert deadline.run(stuck, 0.1, lambda reports: seen.extend(reports) or 0) == 0
    assert seen == [{"method": "exact"}]
    assert deadline.run(stuck, 0.1, lambda reports: None) == 2



# ----- the plays behind the exact means ----------------------------------------------------------
RANDOM = st.tuples(st.booleans(), st.booleans()).flatmap(lambda flags: worlds(
    max_regions=5, max_doors=3, max_environments=0, chain=flags[0]).map(
        lambda w: replace(w, where_possible=flags[1])))


@settings(max_examples=150)
@given(RANDOM)
def test_every_play_stands_for_the_runs_in_every_environment(world):
    """Brute force: every environment's run is one of the plays, ending alike at the same
    cost, and each play stands for as many environments as run it (optimistic strategies get
    stuck and loop; where possible they stop)."""
    from symreg.engines.explicit import ExplicitEngine
    from symreg.play import every_play, run
    spec = parse(to_srg(world), "random.srg")
    engine = ExplicitEngine(spec)
    if not engine.winnable:
        return
    for method in ("exact", "optimistic"):
        choose = engine.solve(method).strategy.choose
        plays = every_play(spec.world, spec.automaton, choose, 10_000)
        runs = Counter()
        for actual in spec.world.all_environments():
            r = run(spec.world, spec.automaton, choose, actual, "", None)
            runs[r.path, r.reached, r.stopped, r.cost] += 1
        walked = Counter()
        for r, n in plays:
            walked[r.path, r.reached, r.stopped, r.cost] += n
        assert walked == runs
        assert every_play(spec.world, spec.automaton, choose, 0) is None



@pytest.mark.parametrize("seed", range(4))
def test_the_optimistic_rows_plan_is_the_methods_and_its_seen_regret_a_lower_bound(seed):
    """The row ``compare --time-limit`` keeps for the optimistic method past the limit runs the
    plan the method returns: over every environment its mean cost is the solved row's, and the
    largest regret of its runs is the method's exact regret (a sample's is at most that)."""
    from symreg.api import Comparison, free_space_row
    from symreg.worlds.ctp import to_world
    from symreg.worlds.generate import as_spec, delaunay
    spec = as_spec(to_world(delaunay(6, seed=seed)))
    solved, = symreg.api.compare(spec, ["optimistic"], engine="search")
    row = free_space_row(spec, "search", limit=spec.world.environment_count)
    assert isinstance(row, Comparison) and row.solution.regret is None
    assert row.environments == spec.world.environment_count and row.sample_seed is None
    assert (row.mean_cost, row.failures) == (solved.mean_cost, solved.failures)
    assert row.regret_seen == solved.solution.regret
    sampled = free_space_row(spec, "search", limit=20)
    assert sampled.environments < spec.world.environment_count
    assert sampled.regret_seen <= solved.solution.regret
    assert row.to_json()["regret_seen"] == row.regret_seen and row.to_json()["regret"] is None


def test_compare_past_the_time_limit_keeps_the_optimistic_row(cli, srg_file):
    from symreg.worlds.ctp import to_world
    from symreg.worlds.generate import delaunay
    world = srg_file(to_srg(to_world(delaunay(7, seed=0))))
    r = cli("compare", world, "--methods", "exact,optimistic,worst-case", "--time-limit",
            "0.05", "--quiet")
    assert r.code == 0, r.err
    optimistic = next(line for line in r.out.splitlines() if line.startswith("| optimistic"))
    assert optimistic.split("|")[2].strip().endswith("(seen)")
    assert ">= R (seen): its regret was not evaluated within the time limit" in r.out
    assert "worst-case left out" in r.err and "optimistic" not in r.err
    rows = json.loads(cli("compare", world, "--methods", "optimistic", "--time-limit", "0.05",
                          "--json", "--quiet").out)
    assert rows[0]["regret"] is None and rows[0]["regret_seen"] >= 0
    assert rows[0]["expected_cost"] > 0

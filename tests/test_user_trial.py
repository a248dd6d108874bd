"""What a user trial on unseen real maps found: the worst case can be drawn, a
damaged embedded map only loses the backdrop, a fallback's seconds are counted, and compare
reports what finished, with exact means where plays are few."""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from symreg.api import make_engine
from symreg.outputs import plot
from symreg.outputs.plot import comparisons, runs
from symreg.model import OPEN
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from worlds import CUT_OFF, worlds

ROOT = Path(__file__).resolve().parent.parent
MOTIVATING = ROOT / "specs" / "motivating.srg"
MAPS = ROOT / "maps"


@pytest.fixture
def drawn(monkeypatch):
    """The figures the command line draws (and writes)."""
    figures = []
    real = runs.run_figure

    def keep(*args, **kwargs):
        figures.append(real(*args, **kwargs))
        return figures[-1]

    monkeypatch.setattr(runs, "run_figure", keep)   # where plot_run looks it up
    return figures


def titles(fig) -> list[str]:
    return [t.get_text() for t in fig.texts]


# ----- the worst case, drawn ---------------------------------------------------------------------
@pytest.mark.parametrize("how", [("--env", "witness"),
                                 ("--set", "wall=closed", "--default", "open")],
                         ids=["witness", "set"])
def test_the_witness_and_an_adhoc_world_are_drawn(cli, tmp_path, drawn, how):
    out = tmp_path / "w.png"
    r = cli("simulate", MOTIVATING, *how, "--plot", out, "--engine", "explicit")
    assert r.code == 0, r.err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "actual=" not in r.err
    # the wall is drawn as what it is in that world: closed (red), since the run saw it
    fig, = drawn
    assert any(line.get_marker() == "x" and line.get_color() == plot.CLOSED_C
               for line in fig.axes[0].lines), "the closed wall is not drawn as closed"
    assert "regret 2" in titles(fig)[0]


def test_an_unnamed_run_without_values_names_no_python_keyword():
    from symreg.errors import SymregError
    from symreg.result import Run
    spec = load(MOTIVATING)
    with pytest.raises(SymregError) as error:
        plot.run_figure(spec.world, Run("somewhere", ("r0",), False, 0, None))
    assert "=" not in str(error.value) and "'somewhere'" in str(error.value)


# ----- a damaged map, a strategy file's method ---------------------------------------------------
@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    from symreg.worlds.movingai import import_map, srg_text
    text = srg_text(import_map(MAPS / "room-64-64-16.map", doors=4, seed=0, task="F p1",
                               labels={"p1": (50, 50)}))
    return text


@pytest.mark.parametrize("damage", ["cut in a row", "rows missing"])
def test_a_damaged_embedded_map_is_a_warning_and_the_run_is_drawn(cli, srg_file, tmp_path,
                                                                  imported, damage):
    lines = imported.splitlines(keepends=True)
    text = (imported[:-40] if damage == "cut in a row" else "".join(lines[:-10]))
    world = srg_file(text, "room.srg")
    assert cli("check", world).code == 0
    out = tmp_path / "room.png"
    r = cli("simulate", world, "--env", "random", "--plot", out, "--quiet")
    assert r.code == 0, r.err
    assert out.exists()
    mark = next(i for i, line in enumerate(lines) if line.startswith("# grid map")) + 1
    assert r.err == (f"{world}:{mark}:1: warning: the map in its `#|` comments is damaged (rows "
                     "of unequal length, missing rows or other characters); the run is drawn "
                     "without it\n")


def test_a_strategy_file_run_names_its_method(cli, tmp_path, drawn):
    strategy = tmp_path / "s.json"
    assert cli("solve", MOTIVATING, "--method", "worst-case", "-o", strategy).code == 0
    r = cli("simulate", MOTIVATING, "--env", "wall", "--strategy", strategy, "--plot",
            tmp_path / "s.png")
    assert r.code == 0, r.err
    assert titles(drawn[0])[1].startswith("worst-case strategy, ")


def test_a_missing_world_file_has_no_position(cli, tmp_path):
    missing = tmp_path / "doesnotexist.srg"
    for command in (("check", missing), ("solve", missing), ("simulate", missing, "--env", "a")):
        r = cli(*command)
        assert r.code == 2 and r.out == ""
        assert r.err == f"{missing}: error: cannot read the file: No such file or directory\n"


# ----- a fallback's seconds are counted; the first try gives up early ----------------------------
@pytest.fixture(scope="module")
def rooms40():
    """room-64-64-8 with 40 doors: the free-space plan visits some 5000 knowledge states."""
    from symreg.worlds.movingai import import_map, srg_text
    return parse(srg_text(import_map(MAPS / "room-64-64-8.map", doors=40, seed=0, task="F p1",
                                     labels={"p1": (50, 50)})), "rooms40.srg")


def test_a_free_space_plan_too_large_to_value_one_by_one_gives_up_early(rooms40, monkeypatch):
    """Each new knowledge costs the search a whole plan; past a small budget of them it hands
    the plan to the symbolic engine, and its seconds count the try."""
    import symreg.engines.search as search
    from symreg.engines.symbolic import SymbolicEngine
    plans = []
    real = search.optimistic_plan
    monkeypatch.setattr(search, "optimistic_plan",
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


def test_the_free_space_plan_is_one_per_set_of_doors_known_closed():
    """In a door world T_opt(K) depends only on the doors K knows closed."""
    import symreg.engines.search as search
    spec = load(ROOT / "specs" / "firefighting.srg")
    plans = []
    real = search.optimistic_plan
    search.optimistic_plan = lambda world, dfa, k: plans.append(k) or real(world, dfa, k)
    try:
        solution = search.SearchEngine(spec).solve("optimistic")
    finally:
        search.optimistic_plan = real
    assert solution.engine == "search" and plans
    assert all(OPEN not in k for k in plans) and len(set(plans)) == len(plans)


# ----- an unwinnable world is decided before the layers ------------------------------------------
def test_the_symbolic_engine_decides_an_unwinnable_world_without_the_attractor(monkeypatch):
    """Every door of the room map unknown and the task owed everywhere: the world that closes
    them all defeats every strategy, one graph search says so (the attractor over every
    knowledge took 30 s)."""
    import symreg.engines.symbolic as symbolic
    from symreg.worlds.movingai import import_map, srg_text
    from symreg.engines.search import SearchEngine
    spec = parse(srg_text(import_map(MAPS / "room-64-64-8.map", doors="all", seed=0,
                                     task="F p1", labels={"p1": (50, 50)},
                                     where_possible=False)), "all.srg")
    assert not spec.world.where_possible

    def no_attractor(*args, **kwargs):
        raise AssertionError("the attractor ran")

    monkeypatch.setattr(symbolic, "attractor", no_attractor)
    solution = symbolic.SymbolicEngine(spec).solve("exact")
    searched = SearchEngine(spec).solve("exact")
    assert not solution.winnable and not searched.winnable
    assert solution.reason == searched.reason


# ----- compare reports what finished, its runs' seconds, exact means, samples said ---------------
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
    spec = load(ROOT / "specs" / "firefighting.srg")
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


# ----- doors can be found ------------------------------------------------------------------------
def test_an_imports_json_gives_each_doors_place(cli, tmp_path):
    import re
    world = tmp_path / "den.srg"
    r = cli("import", "movingai", MAPS / "den101d.map", "--doors", "3", "--task", "F p1",
            "--labels", "p1=20,20", "-o", world, "--json")
    assert r.code == 0, r.err
    data = json.loads(r.out)
    assert data["unknown_doors"] == len(data["doors"]) == 3
    assert data["labels"] == {"p1": [next(x.name for x in load(world).world.regions
                                          if "p1" in x.labels)]}
    comments = {m[0]: (m[1].split(" <-> "), m[2]) for m in re.findall(
        r"^# door (\S+) \((.*)\): cells (.*)$", world.read_text(), re.M)}
    assert set(comments) == {d["name"] for d in data["doors"]}
    for door in data["doors"]:
        joins, runs = comments[door["name"]]
        assert door["joins"] == joins and " ".join(
            f"{r}:{a}" + (f"-{b}" if b > a else "") for r, a, b in door["cells"]) == runs
        row, col = map(int, re.fullmatch(r"d_r(\d+)_c(\d+)", door["name"]).groups())
        assert any(r == row and a <= col <= b for r, a, b in door["cells"])   # named so
    refused = cli("import", "movingai", MAPS / "den101d.map", "--json")
    assert refused.code == 2 and refused.out == "" and "give -o WORLD.srg" in refused.err


def annotated_doors(fig, spec) -> set[str]:
    names = {f.name for f in spec.world.facts}
    return {t.get_text() for t in fig.axes[0].texts if t.get_text() in names}


@pytest.mark.parametrize("doors", ["4", "40"])
def test_doors_are_named_on_a_map_where_legible(cli, tmp_path, drawn, doors):
    """Every door up to 24, else the ones the run saw."""
    world = tmp_path / "room.srg"
    assert cli("import", "movingai", MAPS / "room-64-64-8.map", "--doors", doors, "--task",
               "F p1", "--labels", "p1=50,50", "-o", world).code == 0
    r = cli("simulate", world, "--env", "witness", "--plot", tmp_path / "w.png", "--quiet",
            "--json")
    assert r.code == 0, r.err
    spec = load(world)
    named = annotated_doors(drawn[0], spec)
    if doors == "4":
        assert named == {f.name for f in spec.world.facts}
    else:
        path = set(json.loads(r.out)["path"])
        seen = {f.name for f in spec.world.facts if path & set(f.revealed_at)}
        assert named == seen and 0 < len(seen) <= plot.DOOR_NAMES < len(spec.world.facts)


# ----- a run that stops ends with a mark ---------------------------------------------------------


@pytest.mark.parametrize("values, stops", [("a=closed,b=closed", True), ("a=open,b=closed", False)])
def test_a_run_that_stops_ends_with_a_stop_sign(cli, srg_file, tmp_path, drawn, values, stops):
    r = cli("simulate", srg_file(CUT_OFF, "hand.srg"), "--set", values, "--plot",
            tmp_path / "h.png", "--engine", "explicit")
    assert r.code == 0, r.err
    fig, = drawn
    signs = [line for line in fig.axes[0].lines if line.get_marker() == "8"]
    legend = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
    assert len(signs) == stops
    assert ("stopped: the task is impossible there" in legend) == stops
    assert ("stopped in r2, knowing the task impossible: cost 4, best response 0, regret 4"
            in titles(fig)[0].replace("\n", " ")) == stops

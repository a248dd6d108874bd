"""Tasks where possible: the hand-solved world of docs/design.md on every engine and the brute
force; strategy files, controllers, exports and the command line. Every engine and method
against the brute force of eq. (6) extended to stops, on random worlds whose doors cut every
way to the goal in some environments: test_differential.py."""

from __future__ import annotations

import json
import math

from bruteforce import BruteForce
from symreg.api import make_engine
from symreg.language.parser import parse
from symreg.strategy import Controller, read
from worlds import CUT_OFF

ENGINES = {"explicit": lambda spec: make_engine(spec, "explicit"),
           "symbolic": lambda spec: make_engine(spec, "symbolic"),
           "autoref": lambda spec: make_engine(spec, "symbolic", "autoref"),
           "search": lambda spec: make_engine(spec, "search")}


def test_the_hand_solved_world():
    """docs/design.md: looking at a first, regret 4 (both closed: it stops after 1 + 1 + 2),
    worst case 5 (a closed, b open), best case 2; looking at b first, regret 5."""
    spec = parse(CUT_OFF, "hand.srg")
    for name, make in ENGINES.items():
        ev = make(spec).solve("exact").evaluation
        assert (ev.regret, ev.worst_case_cost, ev.best_case_cost) == (4, 5, 2), name
        w = ev.witness     # the only world of regret 4: both closed, where the robot stops
        assert (w.stopped, w.path, w.cost, w.best_response_cost) == (
            True, ("r0", "r1", "r0", "r2"), 4, 0), name
    brute = BruteForce(spec.world, spec.automaton)
    assert brute.regret == 4

    def b_first(v):
        x, _, (a, b) = v
        return {"r0": "r2" if b is None else ("r1" if a is None else None),
                "r2": "r3" if b == 1 else "r0", "r1": "r3" if a == 1 else None}[x]
    assert brute.judge(b_first).regret == 5


def test_a_task_owed_everywhere_is_refused_where_possible_solves(cli, srg_file, tmp_path):
    must = srg_file(CUT_OFF.replace(" where possible", ""), "must.srg")
    assert cli("solve", must, "--quiet").code == 1
    result = cli("solve", must, "--quiet", "--where-possible", "--json")
    assert result.code == 0 and json.loads(result.out)["regret"] == 4
    for argv in (["simulate", must, "--env", "witness"], ["compare", must]):
        assert cli(*argv, "--quiet", "--where-possible").code == 0


def test_strategy_files_stop_where_the_task_is_impossible(cli, srg_file, tmp_path):
    path, out = srg_file(CUT_OFF, "hand.srg"), tmp_path / "s.json"
    assert cli("solve", path, "--quiet", "-o", out).code == 0
    controller = Controller(read(out))
    controller.observe("r0", {})
    assert controller.next() == "r1"
    controller.observe("r1", {"a": "closed"})
    assert controller.next() == "r0"
    controller.observe("r0", {})
    assert controller.next() == "r2"
    controller.observe("r2", {"b": "closed"})
    assert controller.next() is None and "impossible" in controller.stop_reason
    dot = cli("export", out, "--format", "dot")
    assert dot.code == 0 and "stop: the task is impossible here" in dot.out
    run = cli("simulate", path, "--set", "a=closed,b=closed", "--strategy", out)
    assert run.code == 0 and "stopped in r2 knowing a closed, b closed" in run.out
    assert "regret 4" in run.out


def test_paper_refuses_and_compare_leaves_it_out(cli, srg_file):
    path = srg_file(CUT_OFF, "hand.srg")
    result = cli("solve", path, "--method", "paper", "--quiet")
    assert result.code == 2 and "cannot solve a task where possible" in result.err
    table = cli("compare", path, "--quiet")
    assert table.code == 0 and "paper" not in table.out and "exact" in table.out


def test_unwinnable_even_where_possible_says_why():
    """A one-way passage into a room whose exit may be closed, before the robot can see it."""
    spec = parse("region s\nregion m\nregion g : goal\nregion t\nstart s\n"
                 "edge s -> m cost 1\ndoor d : m -> g cost 1\nedge s -> t cost 5\n"
                 "door e : t -> g cost 1\ntask \"F goal\" where possible\n", "trap")
    brute = BruteForce(spec.world, spec.automaton)
    for make in ENGINES.values():
        engine = make(spec)
        assert engine.winnable == brute.winnable
        if not brute.winnable:
            assert "commit" in engine.solve("exact").reason
    assert math.isfinite(brute.regret if brute.winnable else 0)

"""The objective travels with the strategy, and the engines' options with the world.

A strategy solved with the task owed where possible is refused under a spec that owes it
everywhere, by ``simulate --strategy`` and by ``view`` (and the other way round), never run
as if the task were owed; a world the search hands to the symbolic layers keeps ``--reorder``.
"""

from __future__ import annotations

import json

from symreg.worlds.generate import city
from symreg.language.printer import to_srg

# The target lies behind a door: where it is closed the task is impossible, so the task
# can be owed only where possible.
BEHIND_A_DOOR = """world behind
region a : base
region b
region c : goal
start a
edge a <-> b cost 1
door d : b -> c cost 1
task "F goal"
"""


def test_a_strategy_solved_where_possible_is_refused_under_the_plain_spec(cli, srg_file,
                                                                          tmp_path):
    spec, strategy = srg_file(BEHIND_A_DOOR), tmp_path / "wp.json"
    assert cli("solve", spec, "--where-possible", "-o", strategy).code == 0
    assert json.loads(strategy.read_text())["objective"] == "where possible"
    for argv in (("simulate", spec, "--strategy", strategy, "--set", "d=closed"),
                 ("view", strategy, "--spec", spec, "-o", tmp_path / "page.html")):
        refused = cli(*argv)
        assert refused.code == 2 and "--where-possible" in refused.err, argv
        assert "where possible" in refused.err and "Traceback" not in refused.err
    assert not (tmp_path / "page.html").exists()
    ran = cli("simulate", spec, "--where-possible", "--strategy", strategy, "--set",
              "d=closed", "--json")
    run = json.loads(ran.out)
    assert ran.code == 0 and run["stopped"] and run["regret"] == run["cost"] == 1


def test_a_strategy_solved_everywhere_is_refused_where_possible(cli, srg_file, tmp_path):
    spec = srg_file(BEHIND_A_DOOR.replace("door d : b -> c cost 1",
                                          "door d : b -> c cost 1\nedge a -> c cost 5"))
    strategy = tmp_path / "plain.json"
    assert cli("solve", spec, "-o", strategy).code == 0
    assert "objective" not in json.loads(strategy.read_text())
    refused = cli("simulate", spec, "--where-possible", "--strategy", strategy,
                  "--set", "d=open")
    assert refused.code == 2 and "leave out --where-possible" in refused.err


def test_reorder_reaches_the_symbolic_engine_the_search_gives_way_to(cli, srg_file):
    """Algorithm 1 goes to the symbolic layers: with --reorder they reorder there as they do
    when asked for by name (the BDDs' size shows it)."""
    spec = srg_file(to_srg(city(5, 6, 0)))
    nodes = {}
    for engine in ("symbolic", "search"):
        for reorder in ((), ("--reorder",)):
            out = cli("solve", spec, "--engine", engine, "--method", "paper", *reorder, "--json")
            nodes[engine, bool(reorder)] = json.loads(out.out)["bdd_nodes"]
    assert nodes["search", True] == nodes["symbolic", True]
    assert nodes["search", False] == nodes["symbolic", False]


def test_every_import_owes_the_task_where_possible_unless_told():
    """One default, stated once (``symreg.worlds.WHERE_POSSIBLE``), for every import in Python
    and on the command line (``--must`` owes the task everywhere)."""
    import inspect

    from symreg.cli.arguments import parser
    from symreg.worlds import WHERE_POSSIBLE, ctp, imports, mapworld, movingai, ros
    for function in (movingai.import_map, ros.import_ros, ctp.to_world, mapworld.to_world,
                     imports.import_ctp):
        default = inspect.signature(function).parameters["where_possible"].default
        assert default is WHERE_POSSIBLE, function.__qualname__
    for kind in ("movingai", "ros", "ctp"):
        args = parser().parse_args(["import", kind, "x"])
        assert (not args.must) is WHERE_POSSIBLE

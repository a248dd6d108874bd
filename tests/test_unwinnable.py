"""Worlds where no strategy guarantees the task: decided from the world alone, before the
symbolic layers, and said with the same reason by solve and compare (text and JSON). (The
reason's words: test_reason.py.)"""

from __future__ import annotations

import json

from helpers import MAPS
from symreg.language.parser import parse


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



IMPOSSIBLE = """
region s
region room
region goal : a
start s
edge s -> room cost 1
door d : room -> goal cost 1
task "F a"
"""



def test_compare_on_an_impossible_world_gives_solves_reason(cli, srg_file):
    spec = srg_file(IMPOSSIBLE)
    solved = cli("solve", spec)
    compared = cli("compare", spec)
    reason = "the task cannot be done at all in any environment where d is closed"
    assert solved.code == compared.code == 1
    assert solved.out.endswith(f"no strategy guarantees the task: {reason}\n")
    assert compared.out == f"world spec: no strategy guarantees the task: {reason}\n"
    as_json = cli("compare", spec, "--json")
    assert as_json.code == 1
    assert json.loads(as_json.out) == {"world": "spec", "winnable": False, "reason": reason}
    assert json.loads(cli("solve", spec, "--json").out)["reason"] == reason


"""What the commands say when there is no strategy, when a strategy gets stuck, when costs
are sampled and when the time limit stops ``compare``, and what its seconds count."""

from __future__ import annotations

import json
import time

import symreg.api
from symreg.engines.explicit import ExplicitEngine
from symreg.language.parser import parse
from symreg.worlds.generate import city
from symreg.language.printer import to_srg
from worlds import BINDING, WAREHOUSE

TRAP = BINDING["trap"] + "environment shut { d closed }\n"

IMPOSSIBLE = """
region s
region room
region goal : a
start s
edge s -> room cost 1
door d : room -> goal cost 1
task "F a"
"""


def test_stuck_optimistic_strategy_has_one_verdict(cli, srg_file, tmp_path):
    spec = srg_file(TRAP)
    solved = cli("simulate", spec, "--env", "shut", "--method", "optimistic")
    strategy = tmp_path / "optimistic.json"
    assert cli("solve", spec, "--method", "optimistic", "-o", strategy).code == 0
    saved = cli("simulate", spec, "--env", "shut", "--strategy", strategy)
    verdict = ("environment shut: path s room: the strategy is stuck in room knowing d "
               "closed: the task is not done\n")
    assert (solved.code, solved.out) == (saved.code, saved.out) == (0, verdict)
    as_json = [json.loads(cli("simulate", spec, "--env", "shut", *how, "--json").out)
               for how in (("--method", "optimistic"), ("--strategy", strategy))]
    assert as_json[0] == as_json[1] and as_json[0]["ending"] in verdict
    dot = cli("export", strategy, "--format", "dot").out
    assert "optimistic strategy, does not guarantee the task" in dot and "None" not in dot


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


def test_one_unseen_door_is_taken_at_its_best(cli, srg_file):
    out = cli("solve", srg_file(WAREHOUSE), "--engine", "explicit")
    assert "(1 other door the play does not see, taken at its best)" in out.out

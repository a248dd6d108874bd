"""Bad input and limits end cleanly: exit 0/1/2, one clear message, never a traceback, never a
half-written output file. (Parser-level fuzzing is in test_roundtrip.py; here the whole
`solve` pipeline runs on what the fuzzer makes.)"""

from __future__ import annotations

import random
import re
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from symreg.engines.base import EngineOptions
from symreg.worlds.generate import city
from symreg.language.printer import to_srg
from helpers import MOTIVATING
from worlds import shortcut_world

MESSAGE = re.compile(r"^\S+:\d+:\d+: error: .+\n    .*\n    *\^\n$|^[^\n]+\n$")


def assert_clean(result, output=None) -> None:
    """In this process an exception would propagate and fail the test by itself; whether a
    traceback reaches stderr is a question for the real process (``test_no_traceback``)."""
    assert result.code in (0, 1, 2), result
    if result.code == 2:
        assert MESSAGE.match(result.err), result.err
        if output is not None:
            assert not output.exists()


def mutate(text: str, rng: random.Random) -> str:
    lines = text.splitlines()
    for _ in range(rng.randint(1, 3)):
        i = rng.randrange(len(lines))
        choice = rng.randrange(6)
        if choice == 0:
            del lines[i]
        elif choice == 1:
            lines.insert(i, lines[rng.randrange(len(lines))])
        elif choice == 2:
            words = lines[i].split()
            if words:
                words[rng.randrange(len(words))] = rng.choice(
                    ["r9", "cost", "-1", "2.5", "{", "}", "<->", "open", "\"G a\"", "99999999999999999999"])
            lines[i] = " ".join(words)
        elif choice == 3:
            lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
        elif choice == 4:
            lines[i] += rng.choice([" seen at r0", " cost 1", " # c", ","])
        else:
            lines.insert(i, rng.choice(["task \"F a\"", "start r0", "door d9 : r0 -> r1 cost 1",
                                        "successors r0 : {r1} | {}", "environment e { d0 open }"]))
        if not lines:
            lines = [""]
    return "\n".join(lines) + "\n"


@settings(max_examples=150)
@given(st.randoms(use_true_random=False), st.sampled_from(["symbolic", "explicit"]))
def test_mutated_specs_solve_cleanly(srg_file, cli, tmp_path, rng, engine):
    text = mutate(to_srg(shortcut_world(rng)), rng)
    path = srg_file(text)
    output = tmp_path / "out.json"
    output.unlink(missing_ok=True)
    assert_clean(cli("solve", path, "--engine", engine, "--quiet", "-o", output), output)


@settings(max_examples=100)
@given(st.binary(max_size=400))
def test_random_bytes_solve_cleanly(srg_file, cli, data):
    assert_clean(cli("solve", srg_file(data), "--quiet"))


HOSTILE = [
    b"\xff\xfe region a\n",                                     # invalid UTF-8
    b"region a\x00\nstart a\ntask \"F a\"\n",                   # NUL
    b"region " + b"a" * 100_000 + b" @\n",                      # a very long line
    b"region a\n" * 120_000,                                    # more than 1 MB
    b"region a\nregion b : a\nstart a\nedge a -> b cost " + b"9" * 400 + b"\ntask \"F a\"\n",
    b"region a at (1e999, 0)\nstart a\ntask \"F a\"\n",
    b"region a\nregion b\nsuccessors a : {b}\nedge a -> b cost 1\nstart a\ntask \"F b\"\n"
    b"environment e { a = 99999999999999999999999 }\n",
]


@pytest.mark.parametrize("content", HOSTILE)
def test_hostile_files(srg_file, cli, content):
    assert_clean(cli("solve", srg_file(content), "--quiet"))


def symreg_process(*argv) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "symreg", *map(str, argv)],
                          capture_output=True, text=True, cwd=Path(__file__).parent.parent)


@pytest.mark.parametrize("content", HOSTILE[:3] + HOSTILE[4:])
def test_no_traceback(srg_file, tmp_path, content):
    """The installed command, in a process of its own: one sentence on stderr, no traceback,
    and no output file where it fails, whatever the file holds (the 1 MB file is left to
    the in-process test)."""
    output = tmp_path / "s.json"
    result = symreg_process("solve", srg_file(content), "--quiet", "-o", output)
    assert result.returncode in (0, 1, 2) and "Traceback" not in result.stderr
    if result.returncode == 2:
        assert MESSAGE.match(result.stderr), result.stderr
        assert not output.exists()


def test_huge_costs_are_exact(srg_file, cli):
    big = 10 ** 40
    text = f"region a\nregion b : t\nstart a\nedge a -> b cost {big}\ntask \"F t\"\n"
    result = cli("solve", srg_file(text), "--quiet", "--json")
    assert result.code == 0 and f'"worst_case_cost": {big}' in result.out


def test_time_limit(srg_file, cli, tmp_path):
    path = srg_file(to_srg(city(12, 30, seed=1)))
    output = tmp_path / "s.json"
    # in a process of its own: in this one, hypothesis's gc callbacks may swallow the alarm
    result = subprocess.run([sys.executable, "-m", "symreg", "solve", str(path), "--engine",
                             "symbolic", "--quiet", "--timeout", "0.05", "-o", str(output)],
                            capture_output=True, text=True, cwd=Path(__file__).parent.parent)
    assert result.returncode == 2 and "time limit" in result.stderr
    assert result.stderr.count("\n") == 1
    assert not output.exists()


def test_a_memory_limit_below_what_symreg_holds_is_refused(srg_file, tmp_path):
    output = tmp_path / "s.json"
    result = symreg_process("solve", srg_file(to_srg(city(3, 2, seed=1))), "--max-memory", "2",
                            "-o", output)
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert result.stderr.startswith("--max-memory 2 MiB is below the ")
    assert not output.exists()


@pytest.fixture(scope="module")
def city48(tmp_path_factory):
    path = tmp_path_factory.mktemp("city48") / "city48.srg"
    path.write_text(to_srg(city(48, 200, seed=0)))
    return path


@pytest.mark.parametrize("command", [["solve", "-o", "OUT"], ["compare", "--plot", "OUT"],
                                     ["simulate", "--env", "witness", "--plot", "OUT"]])
def test_the_memory_limit_holds_for_the_whole_process(city48, tmp_path, command):
    """A 48x48 city with 200 doors needs some hundred MiB: at 70 every command stops with
    one sentence, exit 2 and no output file, whichever phase reaches the limit."""
    output = tmp_path / ("s.json" if command[0] == "solve" else "p.png")
    argv = [output if a == "OUT" else a for a in command]
    result = symreg_process(argv[0], city48, *argv[1:], "--quiet", "--max-memory", "70")
    assert result.returncode == 2, result.stderr
    assert result.stderr in ("the memory limit of 70 MiB was reached; raise --max-memory or "
                             "try a smaller world\n",
                             "the BDD package reached its memory limit of 70 MiB; raise "
                             "--max-memory or try a smaller world\n")
    assert not output.exists()


def test_every_bdd_failure_under_a_memory_limit_is_the_limit():
    """Here CUDD fails inside a cofactor, which dd reports as RuntimeError, not ValueError."""
    from symreg.errors import ResourceLimit
    from symreg.language.parser import parse
    from symreg.engines.symbolic import SymbolicEngine
    from symreg.bdd.backend import bdd_limit
    spec = parse(to_srg(city(24, 100, seed=1)), "city")
    limit = 9 * 2**20
    with pytest.raises(ResourceLimit) as raised, bdd_limit(limit):
        SymbolicEngine(spec, EngineOptions(max_memory=limit)).solve("exact")
    assert str(raised.value) == ("the BDD package reached its memory limit of 9 MiB; raise "
                                 "--max-memory or try a smaller world")


def test_one_option_vocabulary():
    """An option means one thing with one spelling in every command (bench included)."""
    from symreg.cli.arguments import parser
    sub = next(a for a in parser()._actions if a.choices and "bench" in a.choices)
    spellings = {o for p in sub.choices.values() for a in p._actions for o in a.option_strings}
    assert {"--quiet", "--max-memory", "--timeout"} <= spellings
    assert not spellings & {"-q", "--memory-limit"}


def test_inputs_are_never_overwritten(srg_file, cli, tmp_path):
    path = srg_file(to_srg(city(3, 2, seed=0)))
    before = path.read_bytes()
    assert cli("solve", path, "-o", path, "--quiet").code == 2
    assert path.read_bytes() == before
    strategy = tmp_path / "s.json"
    assert cli("solve", path, "-o", strategy, "--quiet").code == 0
    saved = strategy.read_bytes()
    assert cli("export", strategy, "-o", strategy).code == 2
    assert strategy.read_bytes() == saved


@pytest.mark.parametrize("link", ["same", "symlink", "hardlink"])
@pytest.mark.parametrize("command", [
    ["simulate", "{spec}", "--env", "e", "--plot", "{out}"],
    ["compare", "{spec}", "--plot", "{out}"],
    ["solve", "{spec}", "-o", "{out}"],
    ["simulate", "{spec}", "--env", "e", "--strategy", "{strategy}", "--plot", "{strategy_out}"],
    ["export", "{strategy}", "-o", "{strategy_out}"],
    ["bench", "--from-csv", "{csv}", "--plot", "{csv_out}"],
])
def test_no_output_overwrites_an_input(srg_file, cli, tmp_path, link, command):
    """Every output option of every command goes through one check, also through links."""
    spec = srg_file("region a\nregion c\nregion b : t\nstart a\ndoor d : a -> b cost 1\n"
                    "edge a -> c cost 2\nedge c -> b cost 3\ntask \"F t\"\n"
                    "environment e { d open }\n")
    strategy, csv = tmp_path / "s.json", tmp_path / "runs.csv"
    assert cli("solve", spec, "-o", strategy, "--quiet").code == 0
    csv.write_text("family,size\n")

    def alias(target):
        if link == "same":
            return target
        alias = tmp_path / f"alias{target.suffix}"
        alias.unlink(missing_ok=True)
        (alias.symlink_to if link == "symlink" else alias.hardlink_to)(target)
        return alias

    names = {"spec": spec, "strategy": strategy, "csv": csv}
    argv = [part.format(out=alias(spec), strategy_out=alias(strategy), csv_out=alias(csv),
                        **names) for part in command]
    before = {path: path.read_bytes() for path in names.values()}
    result = cli(*argv)
    assert result.code == 2 and "refusing to write" in result.err, result
    assert {path: path.read_bytes() for path in names.values()} == before


def test_every_output_option_is_declared():
    """New commands cannot bypass the check: each option that writes a file is declared."""
    import argparse
    from symreg.cli.arguments import parser

    def parsers(p):
        yield p
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub in action.choices.values():
                    yield from parsers(sub)

    for p in parsers(parser()):
        declared = {rule.dest for rule in p.get_default("outputs") or ()}
        for action in p._actions:
            if action.dest in ("output", "plot"):
                assert action.dest in declared, (p.prog, action.dest)


def test_two_outputs_of_one_command_differ_and_plots_are_png(cli, tmp_path):
    result = cli("bench", "-o", tmp_path / "runs.md")     # the CSV and its .md table
    assert result.code == 2 and "refusing to write" in result.err
    plot = tmp_path / "run.svg"
    result = cli("simulate", MOTIVATING, "--env", "wall", "--plot", plot, "--quiet")
    assert result.code == 2 and "--plot writes .png files" in result.err
    assert not plot.exists()


def test_top_level_help_speaks_to_users(cli, capsys):
    with pytest.raises(SystemExit):
        cli("--help")
    text = capsys.readouterr().out
    description = text.split("\n\n")[1]
    assert description.startswith("Minimum-regret strategies for a robot")
    assert "argument parsing" not in text and "library call" not in text


def test_a_missing_world_file_has_no_position(cli, tmp_path):
    missing = tmp_path / "doesnotexist.srg"
    for command in (("check", missing), ("solve", missing), ("simulate", missing, "--env", "a")):
        r = cli(*command)
        assert r.code == 2 and r.out == ""
        assert r.err == f"{missing}: error: cannot read the file: No such file or directory\n"


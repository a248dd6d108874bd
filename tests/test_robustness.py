"""Bad input and limits end cleanly: exit 0/1/2, one clear message, never a traceback, never a
half-written output file. (Parser-level fuzzing is in test_roundtrip.py; here the whole
`solve` pipeline runs on what the fuzzer makes.)"""

from __future__ import annotations

import random
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from symreg.generate import city
from symreg.printer import to_srg
from worlds import shortcut_world

MESSAGE = re.compile(r"^\S+:\d+:\d+: error: .+\n    .*\n    *\^\n$|^[^\n]+\n$")
SETTINGS = dict(deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


def assert_clean(result, output=None) -> None:
    assert result.code in (0, 1, 2), result
    assert "Traceback" not in result.err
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


@settings(max_examples=150, **SETTINGS)
@given(st.randoms(use_true_random=False), st.sampled_from(["symbolic", "explicit"]))
def test_mutated_specs_solve_cleanly(srg_file, cli, tmp_path, rng, engine):
    text = mutate(to_srg(shortcut_world(rng)), rng)
    path = srg_file(text)
    output = tmp_path / "out.json"
    output.unlink(missing_ok=True)
    assert_clean(cli("solve", path, "--engine", engine, "--quiet", "-o", output), output)


@settings(max_examples=100, **SETTINGS)
@given(st.binary(max_size=400))
def test_random_bytes_solve_cleanly(srg_file, cli, data):
    assert_clean(cli("solve", srg_file(data), "--quiet"))


@pytest.mark.parametrize("content", [
    b"\xff\xfe region a\n",                                     # invalid UTF-8
    b"region a\x00\nstart a\ntask \"F a\"\n",                   # NUL
    b"region " + b"a" * 100_000 + b" @\n",                      # a very long line
    b"region a\n" * 120_000,                                    # more than 1 MB
    b"region a\nregion b : a\nstart a\nedge a -> b cost " + b"9" * 400 + b"\ntask \"F a\"\n",
    b"region a at (1e999, 0)\nstart a\ntask \"F a\"\n",
    b"region a\nregion b\nsuccessors a : {b}\nedge a -> b cost 1\nstart a\ntask \"F b\"\n"
    b"environment e { a = 99999999999999999999999 }\n",
])
def test_hostile_files(srg_file, cli, content):
    assert_clean(cli("solve", srg_file(content), "--quiet"))


def test_huge_costs_are_exact(srg_file, cli):
    big = 10 ** 40
    text = f"region a\nregion b : t\nstart a\nedge a -> b cost {big}\ntask \"F t\"\n"
    result = cli("solve", srg_file(text), "--quiet", "--json")
    assert result.code == 0 and f'"worst_case_cost": {big}' in result.out


def test_time_limit(srg_file, cli, tmp_path):
    path = srg_file(to_srg(city(12, 30, seed=1)))
    output = tmp_path / "s.json"
    result = cli("solve", path, "--quiet", "--timeout", "0.05", "-o", output)
    assert result.code == 2 and "time limit" in result.err and result.err.count("\n") == 1
    assert not output.exists()


def test_memory_limit(srg_file, cli, tmp_path):
    path = srg_file(to_srg(city(12, 30, seed=1)))
    output = tmp_path / "s.json"
    result = cli("solve", path, "--quiet", "--max-memory", "2", "-o", output)
    assert result.code == 2 and "memory limit" in result.err and result.err.count("\n") == 1
    assert not output.exists()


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

"""The same input gives the same answer: byte-identical strategy files and JSON (apart from
timings and the BDD package's own statistics) across runs, hash seeds, BDD backends and CUDD's
dynamic reordering. The backend and the reordering matter to the symbolic engine only (``auto``
gives these worlds' exact and optimistic methods to the search, which uses neither), so they
are varied under ``--engine symbolic``; ``auto`` is run under two hash seeds."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import pytest

from helpers import SPECS

MEASUREMENTS = {"seconds", "phases", "bdd_nodes", "backend", "simulate_seconds", "run_seconds"}


def run(args: list[str], hash_seed: str) -> str:
    env = dict(os.environ, PYTHONHASHSEED=hash_seed)
    result = subprocess.run([sys.executable, "-m", "symreg", *args], capture_output=True,
                            text=True, env=env, timeout=600)
    assert result.returncode in (0, 1), result.stderr
    return result.stdout


def without_measurements(text: str):
    data = json.loads(text)
    rows = data if isinstance(data, list) else [data]
    for row in rows:
        for key in MEASUREMENTS:
            row.pop(key, None)
    return data


CASES = [(spec, "exact") for spec in SPECS] + [(SPECS[-1], "paper"), (SPECS[-1], "optimistic")]


@pytest.mark.parametrize("spec, method", CASES, ids=[f"{s.stem}-{m}" for s, m in CASES])
def test_solve_is_deterministic(spec, method, tmp_path):
    def solved(runs) -> list:
        outputs, files = [], []
        for i, (seed, options) in enumerate(runs):
            strategy = tmp_path / f"s{i}.json"
            outputs.append(without_measurements(run(
                ["solve", str(spec), "--method", method, *options, "--json",
                 "-o", str(strategy)], seed)))
            files.append(strategy.read_bytes())
        assert all(o == outputs[0] for o in outputs)
        assert all(f == files[0] for f in files)
        return outputs[0]

    symbolic = ["--engine", "symbolic"]
    layers = solved([("0", [*symbolic, "--backend", "cudd"]),
                     ("1", [*symbolic, "--backend", "autoref"]),
                     ("random", [*symbolic, "--backend", "cudd", "--reorder"])])
    auto = solved([("1", [])])
    if auto["engine"] == "symbolic":     # auto picked the layers: the same answer
        assert auto == layers
    else:                                # the search: under another hash seed too
        assert auto == solved([("random", [])])


def test_compare_is_deterministic():
    """Every method named: without --methods the paper's row is left out by the clock."""
    spec, every = str(SPECS[0]), ["--methods", "exact,worst-case,optimistic,paper"]
    first = without_measurements(run(["compare", spec, *every, "--json", "--engine", "symbolic"],
                                     "0"))
    again = without_measurements(run(["compare", spec, *every, "--json", "--engine", "symbolic",
                                      "--backend", "autoref"], "7"))
    assert first == again

"""The benchmark harness (symreg.bench): configurations, child runs, time limits, CSV, tables, plot.
No assertion here is about how fast anything is."""

from __future__ import annotations

import csv
import math
import sys

import pytest

from symreg.bench import (COLUMNS, BenchConfig, markdown, read_csv, run_bench, run_one, summarize,
                          to_csv, write_csv)
from symreg.cli import main
from symreg.errors import SymregError
from symreg.outputs.plot import plot_bench

TINY = {"family": "city", "size": 3, "doors": 2, "scale": 1, "seed": 0, "engine": "symbolic",
        "backend": "cudd", "method": "exact"}


def test_tiny_bench_through_the_cli(tmp_path, capsys):
    out = tmp_path / "bench.csv"
    png = tmp_path / "bench.png"
    code = main(["bench", "--sizes", "3", "--doors", "2", "--seeds", "0",
                 "--engines", "symbolic", "explicit", "--timeout", "60",
                 "-o", str(out), "--plot", str(png)])
    assert code == 0
    captured = capsys.readouterr()
    assert "| city | 3 | 2 | x1 | symbolic/cudd | exact, ties worst-case | 1/1 |" in captured.out
    assert "| city | 3 | 2 | x1 | explicit | exact, ties worst-case | 1/1 |" in captured.out
    assert "same regrets" in captured.out
    assert len([l for l in captured.err.splitlines() if l.startswith("[")]) == 2  # progress
    with open(out) as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0])
    assert header[:len(COLUMNS)] == list(COLUMNS)
    for column in ("phase_encode", "phase_winning", "phase_best_response", "phase_synthesis",
                   "phase_evaluation", "phase_arena", "phase_solve"):
        assert column in header
    assert [r["engine"] for r in rows] == ["symbolic", "explicit"]
    assert all(r["status"] == "ok" for r in rows)
    assert rows[0]["regret"] == rows[1]["regret"] != ""
    assert rows[0]["b_method"] == "completions" and int(rows[0]["bdd_nodes"]) > 0
    assert int(rows[0]["layers"]) > 0
    assert all(float(r["peak_rss_mb"]) > 0 and float(r["seconds"]) >= 0 for r in rows)
    assert (tmp_path / "bench.md").read_text() == captured.out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench.csv", "bench.md", "bench.png"]

    # Re-reading the CSV gives the same table without running anything.
    assert main(["bench", "--from-csv", str(out), "--quiet"]) == 0
    assert capsys.readouterr().out == captured.out


def test_timeout_is_reported_not_raised():
    row = run_one(dict(TINY, size=6, doors=10, engine="explicit", backend="-"), timeout=0.05)
    assert row["status"] == "timeout"
    assert row.get("seconds") is None
    assert row["time_limit"] == 0.05
    table = markdown([row])
    assert "0/1 (timeout)" in table and ">0" in table
    assert math.isinf(summarize([row])[0]["median_seconds"])


def test_a_memory_kill_is_a_lower_bound():
    row = dict(_row(0, "explicit", 0, status="memory"), wall_seconds=684.2)
    assert "| 0/1 (memory) | >684 |" in markdown([row])


def test_errors_in_the_child_become_rows():
    row = run_one(dict(TINY, method="no-such-method"), timeout=60)
    assert row["status"] == "error"
    assert "no-such-method" in row["error"]
    assert "failed" in markdown([row])


def test_run_bench_rows_and_progress(capsys):
    rows = run_bench(BenchConfig(sizes=[3], doors=[1], seeds=[0, 1], timeout=60))
    assert [r["seed"] for r in rows] == [0, 1]
    assert all(r["status"] == "ok" for r in rows)
    assert capsys.readouterr().err.count("city size=3 doors=1") == 2


def test_configurations():
    config = BenchConfig(sizes=[2, 3], doors=[1, 4, 5], seeds=[0, 1],
                         engines=["symbolic", "explicit"], backends=["cudd", "autoref"])
    runs = config.runs()
    # 2x2 holds 1 door, 3x3 holds 4: (2,1), (3,1), (3,4); 3 engine/backend pairs; 2 seeds.
    assert len(runs) == 3 * 3 * 2
    assert {(r["size"], r["doors"]) for r in runs} == {(2, 1), (3, 1), (3, 4)}
    assert {(r["engine"], r["backend"]) for r in runs} == {
        ("symbolic", "cudd"), ("symbolic", "autoref"), ("explicit", "-")}
    paired = BenchConfig(sizes=[2, 3], doors=[1, 4], paired=True).runs()
    assert [(r["size"], r["doors"]) for r in paired] == [(2, 1), (3, 4)]
    rooms = BenchConfig(family="rooms", sizes=[2], doors=[6, 7]).runs()
    assert [(r["size"], r["doors"]) for r in rooms] == [(2, 6)]
    with pytest.raises(SymregError, match="as many sizes"):
        BenchConfig(sizes=[2, 3], doors=[1], paired=True).runs()
    with pytest.raises(SymregError, match="unknown world family"):
        BenchConfig(family="maze").runs()
    with pytest.raises(SymregError, match="timeout"):
        BenchConfig(timeout=0).runs()


def _row(seed, engine, seconds, status="ok", regret=1, **phases):
    row = dict(TINY, seed=seed, engine=engine, backend="-" if engine == "explicit" else "cudd",
               status=status, seconds=seconds if status == "ok" else None, wall_seconds=1.0,
               time_limit=10.0, peak_rss_mb=50.0, regret=regret if status == "ok" else None)
    row.update({f"phase_{k}": v for k, v in phases.items()})
    return row


def test_summary_medians_and_versus_table(tmp_path):
    rows = [_row(0, "symbolic", 0.1, encode=0.05, synthesis=0.05),
            _row(1, "symbolic", 0.3, encode=0.1, synthesis=0.2),
            _row(2, "symbolic", 0.2, encode=0.05, synthesis=0.15),
            _row(0, "explicit", 5.0, arena=4.0, solve=1.0),
            _row(1, "explicit", 0, status="timeout"),
            _row(2, "explicit", 30.0, arena=20.0, solve=10.0)]
    summary = {s["engine"]: s for s in summarize(rows)}
    assert summary["symbolic"]["median_seconds"] == 0.2
    assert summary["symbolic"]["dominant_phase"] == "synthesis"
    assert summary["explicit"]["median_seconds"] == 30.0   # the timeout counts as slowest
    assert summary["explicit"]["regrets"] == [1, None, 1]
    table = markdown(rows)
    assert "| city | 3 | 2 | x1 | exact | 0.20 | 30.00 | n/a |" in table
    path = tmp_path / "rows.csv"
    write_csv(rows, path)
    again = read_csv([path])
    assert markdown(again) == table
    assert to_csv(again) == to_csv(rows)
    plot_bench(summarize(rows), tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 0
    newer = tmp_path / "newer.csv"
    write_csv([dict(rows[4], status="ok", seconds=50.0, regret=1)], newer)
    merged = read_csv([path, newer])   # the same run in a later file replaces the earlier one
    assert len(merged) == len(rows) and merged[-1]["seconds"] == 50.0
    assert {s["engine"]: s for s in summarize(merged)}["explicit"]["median_seconds"] == 30.0
    with pytest.raises(SymregError, match="cannot read"):
        read_csv([tmp_path / "missing.csv"])


def test_engines_that_applied_different_tie_breaks_share_a_versus_row():
    """The search may leave ties it cannot afford to break: its runs then say "none", and the
    side-by-side table still compares it with the layers, naming each one's tie-breaks."""
    rows = [dict(_row(seed, engine, 0.1 * (seed + 1)), ties=ties)
            for seed in range(2) for engine, ties in
            (("symbolic", "worst-case"), ("search", "none" if seed else "worst-case"))]
    table = markdown(rows)
    assert ("| city | 3 | 2 | x1 | exact, ties symbolic/cudd worst-case; search none,worst-case "
            "| 0.15 | 0.15 | yes |") in table


def test_engines_run_on_different_seeds_compare_the_seeds_they_share():
    """One engine run on seed 0 only (a slow one), another on seeds 0-2: their regrets are
    compared on seed 0, where a disagreement still shows."""
    rows = [_row(seed, "symbolic", 0.1, regret=7 if seed < 2 else 1) for seed in range(3)]
    assert "| 0.10 | 0.10 | yes |" in markdown(rows + [_row(0, "search", 0.1, regret=7)])
    assert "| 0.10 | 0.10 | NO |" in markdown(rows + [_row(0, "search", 0.1, regret=6)])
    assert "| 0.10 | >10 | n/a |" in markdown(rows + [_row(0, "search", 0, status="timeout")])


def test_run_lines_read_as_english():
    from symreg.bench import describe
    row = {"family": "city", "size": 2, "doors": 1, "seed": 0, "engine": "symbolic",
           "backend": "cudd", "method": "exact", "status": "ok", "seconds": 0.5,
           "peak_rss_mb": 80, "phase_encode": 0.1}
    assert describe(dict(row, regret=2, b_method="fact3")).endswith("80 MiB, regret 2, B by fact3")
    assert describe(dict(row, regret=None, b_method=None)).endswith("80 MiB, regret -")


@pytest.mark.parametrize("edit, message", [
    (lambda lines: lines[:2] + [lines[1] + ",surplus"], r"bench\.csv:3: the row has more fields"),
    (lambda lines: [lines[0], lines[1].replace(",1,", ",one,", 1)], r"bench\.csv:2: \w+ is 'one'"),
], ids=["joined files", "not a number"])
def test_a_broken_csv_is_an_error_with_its_line(tmp_path, edit, message):
    """--from-csv on a CSV that is not one run's (e.g. files with different columns joined by
    hand) says where, instead of a traceback."""
    out = tmp_path / "bench.csv"
    write_csv([run_one(TINY, timeout=60)], out)
    broken = tmp_path / "broken" / "bench.csv"
    broken.parent.mkdir()
    broken.write_text("\n".join(edit(out.read_text().splitlines())) + "\n")
    with pytest.raises(SymregError, match=message):
        read_csv([broken])


# ----- a sweep past one process: --jobs and --dask give the serial CSV ---------------------------
SWEEP = ["bench", "--sizes", "2", "--doors", "1", "--seeds", "0", "1", "--timeout", "60", "--quiet"]
TIMING = {"seconds", "wall_seconds", "peak_rss_mb", "load_avg"}   # the machine's, not the run's


def runs_of(path) -> list[dict]:
    """A CSV's rows less the columns that time or weigh a run."""
    with open(path) as f:
        return [{k: v for k, v in row.items() if k not in TIMING and not k.startswith("phase_")}
                for row in csv.DictReader(f)]


@pytest.fixture(scope="module")
def serial_csv(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial") / "bench.csv"
    assert main(SWEEP + ["-o", str(out)]) == 0
    return out


def test_jobs_give_the_serial_csv_row_for_row(serial_csv, tmp_path, capsys):
    out = tmp_path / "bench.csv"
    assert main(SWEEP + ["--jobs", "2", "-o", str(out)]) == 0
    serial = runs_of(serial_csv)
    assert [r["seed"] for r in serial] == ["0", "1"] and {r["status"] for r in serial} == {"ok"}
    assert runs_of(out) == serial
    assert list(csv.reader(open(out)))[0] == list(csv.reader(open(serial_csv)))[0]  # header
    assert (tmp_path / "bench.md").read_text() == capsys.readouterr().out


@pytest.mark.slow
def test_dask_gives_the_serial_csv_row_for_row(serial_csv, tmp_path):
    """A local cluster of two worker processes (each run still its own child process)."""
    pytest.importorskip("distributed", reason="needs symreg[dask]")
    out = tmp_path / "bench.csv"
    assert main(SWEEP + ["--dask", "--jobs", "2", "-o", str(out)]) == 0
    assert runs_of(out) == runs_of(serial_csv)


@pytest.mark.slow
def test_a_dask_worker_that_dies_is_a_failed_row():
    """Two workers: the one running the large world is killed while its child solves; that run
    is a row with the reason, the other worker's run is done (Dask told not to retry a task
    whose worker died, so that one death is enough)."""
    distributed = pytest.importorskip("distributed", reason="needs symreg[dask]")
    import threading
    import time

    import dask
    import psutil

    done = threading.Event()

    def kill_the_worker_of_the_large_run():
        while not done.is_set():
            for p in psutil.Process().children(recursive=True):
                try:
                    if "--child" in p.cmdline() and '"size": 6' in p.cmdline()[-1]:
                        p.parent().kill()
                        p.kill()
                        return
                except psutil.Error:   # gone meanwhile
                    pass
            time.sleep(0.05)

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1,
                                     dashboard_address=None) as cluster:
        killer = threading.Thread(target=kill_the_worker_of_the_large_run)
        killer.start()
        config = BenchConfig(sizes=[6, 2], doors=[10, 1], paired=True, engines=["explicit"],
                             timeout=60)
        rows = run_bench(config, progress=False, dask=cluster.scheduler_address)
        done.set()
        killer.join()
    assert [r["size"] for r in rows] == [6, 2]
    assert rows[0]["status"] == "error" and "KilledWorker" in rows[0]["error"]
    assert rows[1]["status"] == "ok", rows[1]["error"]


@pytest.mark.slow
def test_an_unreachable_scheduler_is_an_error(capsys):
    pytest.importorskip("distributed", reason="needs symreg[dask]")
    import dask
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        assert main(SWEEP + ["--dask", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cannot reach the Dask scheduler at tcp://127.0.0.1:9: ")
    assert len(err.splitlines()) == 1


def test_dask_missing_is_an_error_that_says_what_to_install(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)   # as if not installed
    assert main(SWEEP + ["--dask"]) == 2
    assert capsys.readouterr().err == "--dask needs Dask: pip install 'symreg[dask]'\n"


def test_a_child_whose_supervisor_is_gone_stops_at_its_cpu_limit():
    """The supervisor caps its child's CPU time just past the time limit, so that a child left
    behind (its Dask worker killed) does not solve forever: the kernel stops it."""
    import json
    import subprocess
    params = dict(TINY, size=6, doors=10, engine="explicit", backend="-", cpu_limit=1)
    child = subprocess.run([sys.executable, "-m", "symreg.bench", "--child", json.dumps(params)],
                           capture_output=True, text=True, timeout=60)
    assert child.returncode < 0 and "SYMREG-BENCH-RESULT" not in child.stdout


def test_delaunay_graphs_and_tasks_where_possible_are_benched():
    """A Canadian Traveller graph is owed where possible, and so is a city with
    --where-possible: each row has the regret a solve of the same world gives."""
    from symreg.api import make_engine, solve
    from symreg.worlds.generate import as_spec, generate

    cases = [("delaunay", 6, 100, False), ("city", 3, 4, True)]
    for family, size, doors, where_possible in cases:
        config = BenchConfig(family, [size], [doors], [0], ["search"],
                             where_possible=where_possible)
        [row] = run_bench(config, progress=False)
        spec = as_spec(generate(family, size, doors, 0))
        spec = spec.where_possible() if where_possible else spec
        assert spec.world.where_possible
        assert row["status"] == "ok" and row["where_possible"] == where_possible
        assert row["regret"] == solve(spec, engine=make_engine(spec, "search")).regret


def test_scaled_costs_keep_the_world_otherwise():
    from symreg.worlds.generate import generate, scale_costs

    world = generate("delaunay", 6, 100, 0)
    scaled = scale_costs(world, 3)
    assert scaled.where_possible and scaled.doors == world.doors
    assert [e.cost for e in scaled.edges] == [3 * e.cost for e in world.edges]

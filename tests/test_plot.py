"""symreg.outputs.plot: PNGs of the expected size, with or without coordinates, written atomically."""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import pytest

from symreg.outputs import plot
from symreg.outputs.plot import runs
from symreg.errors import SymregError
from symreg.language.parser import load, parse
from symreg.result import Run
from symreg.api import assigned_environment, compare, simulate

from helpers import FIREFIGHTING, MOTIVATING

# the motivating example has no coordinates: its layout is computed
NO_COORDINATES = MOTIVATING.read_text(encoding="utf-8")


def png_size(path: Path) -> tuple[int, int]:
    """Width and height from the PNG signature and its IHDR chunk."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13
    return struct.unpack(">II", data[16:24])


def expected(figsize, dpi=plot.DPI) -> tuple[int, int]:
    return round(figsize[0] * dpi), round(figsize[1] * dpi)


def leftovers(directory: Path, keep: set[str]) -> list[str]:
    return sorted(p.name for p in directory.iterdir() if p.name not in keep)


@pytest.fixture(scope="module")
def firefighting():
    spec = load(FIREFIGHTING)
    _, run = simulate(spec, "T2", engine="explicit")
    return spec, run


def test_run_with_coordinates(tmp_path, firefighting):
    spec, run = firefighting
    out = tmp_path / "t2.png"
    assert plot.plot_run(spec.world, run, out) == out
    assert out.stat().st_size > 10_000
    assert png_size(out) == expected(plot.RUN_SIZE)
    assert leftovers(tmp_path, {"t2.png"}) == []


def test_run_size_and_known_argument(tmp_path, firefighting):
    spec, run = firefighting
    out = tmp_path / "small.png"
    plot.plot_run(spec.world, run, out, known=["door_b3_square2"], figsize=(4, 3), dpi=50)
    assert png_size(out) == (200, 150)
    with pytest.raises(SymregError, match="unknown facts"):
        plot.plot_run(spec.world, run, tmp_path / "bad.png", known=["no_such_door"])
    assert not (tmp_path / "bad.png").exists()


@pytest.mark.parametrize("networkx", [True, False], ids=["spring", "circle"])
def test_run_without_coordinates(tmp_path, monkeypatch, networkx):
    if networkx:
        pytest.importorskip("networkx")
    else:
        monkeypatch.setitem(sys.modules, "networkx", None)  # import networkx -> ImportError
    spec = parse(NO_COORDINATES, "plain.srg")
    assert all(r.at is None for r in spec.world.regions)
    pos = plot.layout(spec.world)
    assert set(pos) == set(spec.world.region_names)
    assert len(set(pos.values())) == len(pos)  # no two regions on one spot
    for env in ("wall", "no_wall"):
        _, run = simulate(spec, env, engine="explicit")
        out = tmp_path / f"{env}.png"
        plot.plot_run(spec.world, run, out)
        assert out.stat().st_size > 5_000
        assert png_size(out) == expected(plot.RUN_SIZE)


def test_run_that_fails_the_task(tmp_path):
    """A run that does not reach the goal is drawn too (the title says so)."""
    spec = parse(NO_COORDINATES, "plain.srg")
    run = Run("wall", ("r0", "r2"), False, 1, None)
    out = tmp_path / "fail.png"
    plot.plot_run(spec.world, run, out)
    assert png_size(out) == expected(plot.RUN_SIZE)


def test_unnamed_environment_needs_values(tmp_path):
    spec = parse(NO_COORDINATES, "plain.srg")
    run = Run("", ("r0", "r2", "r5"), True, 3, 3)
    with pytest.raises(SymregError, match="no environment named ''"):
        plot.plot_run(spec.world, run, tmp_path / "x.png")
    plot.plot_run(spec.world, run, tmp_path / "x.png", actual=(1,))
    assert png_size(tmp_path / "x.png") == expected(plot.RUN_SIZE)


def test_comparison(tmp_path):
    spec = parse(NO_COORDINATES, "plain.srg")
    rows = compare(spec, engine="explicit")
    out = tmp_path / "compare.png"
    plot.plot_comparison(rows, out)
    assert out.stat().st_size > 5_000
    assert png_size(out) == expected(plot.COMPARISON_SIZE)
    # The JSON rows work as well.
    plot.plot_comparison([r.to_json() for r in rows], out, figsize=(6, 4), dpi=80)
    assert png_size(out) == (480, 320)
    assert leftovers(tmp_path, {"compare.png"}) == []


def test_unwritable_target_leaves_nothing(tmp_path, firefighting):
    spec, run = firefighting
    missing = tmp_path / "no" / "such" / "dir" / "t2.png"
    with pytest.raises(SymregError, match="cannot write .*png"):
        plot.plot_run(spec.world, run, missing)
    assert not (tmp_path / "no").exists()
    # A directory in the way: the temporary file is made, then cannot replace the target.
    blocked = tmp_path / "blocked.png"
    blocked.mkdir()
    with pytest.raises(SymregError, match="cannot write .*png"):
        plot.plot_run(spec.world, run, blocked)
    assert blocked.is_dir() and list(blocked.iterdir()) == []
    assert leftovers(tmp_path, {"blocked.png"}) == []


def test_failure_while_rendering_keeps_the_old_file(tmp_path, monkeypatch, firefighting):
    spec, run = firefighting
    out = tmp_path / "t2.png"
    out.write_bytes(b"old")
    from matplotlib.figure import Figure

    def broken(self, fname, **kwargs):
        fname.write(b"\x89PNG half a picture")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", broken)
    with pytest.raises(SymregError, match="No space left"):
        plot.plot_run(spec.world, run, out)
    with pytest.raises(SymregError, match="No space left"):
        plot.plot_comparison([{"method": "exact", "regret": 1, "worst_case_cost": 2,
                               "mean_cost": 1.5}], out)
    assert out.read_bytes() == b"old"
    assert leftovers(tmp_path, {"t2.png"}) == []


def test_cli_plots(cli, tmp_path):
    out = tmp_path / "t1.png"
    r = cli("simulate", FIREFIGHTING, "--env", "T1", "--engine", "explicit", "--plot", out)
    assert r.code == 0, r.err
    assert "building3 park3 square4" in r.out
    assert png_size(out) == expected(plot.RUN_SIZE)
    out = tmp_path / "compare.png"
    r = cli("compare", FIREFIGHTING, "--engine", "explicit", "--plot", out)
    assert r.code == 0, r.err
    assert png_size(out) == expected(plot.COMPARISON_SIZE)
    r = cli("simulate", FIREFIGHTING, "--env", "T1", "--plot", tmp_path / "nope" / "x.png")
    assert r.code == 2 and "cannot write" in r.err


# ----- plots that scale --------------------------------------------------------------------------
MAPS = Path(__file__).resolve().parent.parent / "maps"


@pytest.fixture
def drawn(monkeypatch):
    """The figures plot_run renders, kept instead of written."""
    figures = []

    def keep(fig, path):
        figures.append(fig)
        return Path(path)

    monkeypatch.setattr(runs, "save_atomic", keep)   # where plot_run looks it up
    return figures


def texts(fig) -> list[str]:
    return [t.get_text() for ax in fig.axes for t in ax.texts]


def test_small_world_names_regions_and_costs(drawn, firefighting):
    spec, run = firefighting
    plot.plot_run(spec.world, run, "x.png")
    shown = texts(drawn[0])
    assert set(spec.world.region_names) <= set(shown)
    assert {str(e.cost) for e in spec.world.edges} <= set(shown)


def test_large_world_drops_names_costs_and_step_numbers(drawn):
    from symreg.worlds.generate import as_spec, city
    spec = as_spec(city(8, 10, 0))
    assert len(spec.world.regions) > plot.LARGE
    _, run = simulate(spec, "random")
    plot.plot_run(spec.world, run, "x.png")
    shown = texts(drawn[0])
    labelled = [r for r in spec.world.regions if r.labels]
    doors = [f.name for f in spec.world.facts]   # at most 24: every door is named
    assert sorted(shown) == sorted([", ".join(sorted(r.labels)) for r in labelled] + doors)
    subtitle = next(t.get_text() for t in drawn[0].texts if "steps:" in t.get_text())
    # the path, shortened to fit in three lines
    assert subtitle.count("\n") <= 2 and ("more" in subtitle) == (len(run.path) > 12)


def test_imported_map_is_drawn_underneath(drawn, tmp_path):
    from symreg.worlds.mapworld import embedded_map
    from symreg.worlds.movingai import import_map, srg_text
    imported = import_map(MAPS / "den101d.map", doors=4, seed=1, task="F exit")
    path = tmp_path / "den.srg"
    path.write_text(srg_text(imported))
    spec = load(path)
    _, run = simulate(spec, "all_closed")
    backdrop = embedded_map(path)
    plot.plot_run(spec.world, run, "x.png", backdrop=backdrop)
    ax = drawn[0].axes[0]
    assert len(ax.images) == 1
    shading = ax.images[0].get_array()
    visited = {cell for name in run.path for cell in backdrop.cells[name]}
    assert {(r, c) for r, c in zip(*(shading == 2).nonzero())} == visited
    # each move follows free cells of its two regions, one step (at most diagonal) at a time
    for u, v in zip(run.path, run.path[1:]):
        cells = backdrop.route(u, v, imported.decomposition.areas[
            spec.world.region_index[u]].anchor, imported.decomposition.areas[
            spec.world.region_index[v]].anchor)
        assert set(cells) <= backdrop.cells[u] | backdrop.cells[v]
        assert all(max(abs(a - c), abs(b - d)) == 1 for (a, b), (c, d) in zip(cells, cells[1:]))
    # one marker per door, none per known passage
    markers = [line for line in ax.lines if line.get_marker() in ("s", "x")]
    assert len(markers) == len(spec.world.doors)


def test_cli_plots_an_imported_map(cli, tmp_path):
    world = tmp_path / "room.srg"
    r = cli("import", "movingai", MAPS / "room-64-64-16.map", "--doors", "6", "--task", "F p1",
            "--labels", "p1=50,50", "-o", world)
    assert r.code == 0, r.err
    out = tmp_path / "room.png"
    r = cli("simulate", world, "--env", "random", "--plot", out, "--quiet")
    assert r.code == 0, r.err
    assert png_size(out) == expected(plot.RUN_SIZE)


def test_one_step_is_one_step(drawn):
    """Counted nouns agree with their number (never "1 steps")."""
    spec = parse("region s\nregion t : a\nstart s\nedge s -> t cost 1\ntask \"F a\"\n")
    _, run = simulate(spec, assigned_environment(spec, {}), engine="explicit")
    plot.plot_run(spec.world, run, "x.png")
    subtitle = next(t.get_text() for t in drawn[0].texts if "step" in t.get_text())
    assert "1 step: s → t" in subtitle and "steps" not in subtitle


def test_figures_leave_the_callers_backend_alone(tmp_path):
    """A notebook's backend stays what it was and pyplot is never imported, whichever picture
    is drawn (the benchmark's plot used to switch the backend to Agg through pyplot)."""
    import subprocess
    script = f"""
import sys, matplotlib
matplotlib.use("svg")
from symreg.outputs import plot
from symreg.bench import summarize
from symreg.language.parser import load
from symreg.api import compare, simulate
spec = load({str(FIREFIGHTING)!r})
_, run = simulate(spec, "T2", engine="explicit")
assert plot.run_figure(spec.world, run).axes
assert plot.comparison_figure(compare(spec, ["exact"], engine="explicit")).axes
row = dict(family="city", size=3, doors=2, scale=1, seed=0, engine="symbolic", backend="cudd",
           method="exact", tie_break=None, status="ok", seconds=0.5, peak_rss_mb=50.0)
plot.plot_bench(summarize([row]), {str(tmp_path / "bench.png")!r})
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules)
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["svg", "False"]
    assert png_size(tmp_path / "bench.png") == expected(plot.BENCH_SIZE, 120)

"""Runs drawn over their maps from the command line: the witness and an ad-hoc world, a
damaged embedded map (a warning, the run drawn without it), a strategy file's method in the
title, doors named where legible, a stop sign where a run stops knowing the task impossible."""

from __future__ import annotations

import json

import pytest

from helpers import MAPS, MOTIVATING
from symreg.language.parser import load
from symreg.outputs import plot
from symreg.outputs.plot import runs
from worlds import CUT_OFF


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


# ----- doors named on the map --------------------------------------------------------------------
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

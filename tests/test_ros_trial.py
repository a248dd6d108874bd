"""What a user trial with real ROS SLAM maps found: the viewer's marks sized from the known
area, a run's plot and the notebook's picture cropped to it and drawn alike, compare's default
leaving out a paper's row that would take far longer than the rest, and smaller wordings."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import pytest

from symreg.runtime import deadline

ROOT = Path(__file__).resolve().parent.parent
MOTIVATING = ROOT / "specs" / "motivating.srg"


# ----- compare: the paper's row within a budget by default -----------------------------------
@pytest.fixture
def slow_paper(monkeypatch):
    """``compare`` as if the paper's method took 3 s (in steps a signal can interrupt), with a
    budget of 0.05 s for it."""
    import symreg.api
    import symreg.cli.compare
    solve = symreg.api.solve

    def paper_takes_long(spec, method, engine, **options):
        if method == "paper":
            for _ in range(30):
                time.sleep(0.1)
        return solve(spec, method, engine, **options)

    monkeypatch.setattr(symreg.api, "solve", paper_takes_long)
    monkeypatch.setattr(symreg.cli.compare, "PAPER_FLOOR", 0.05)
    monkeypatch.setattr(symreg.cli.compare, "PAPER_FACTOR", 0.0)


def test_compare_leaves_out_a_paper_row_that_would_dominate_and_says_so(cli, slow_paper):
    r = cli("compare", MOTIVATING)
    assert r.code == 0, r.err
    assert [line.split()[1] for line in r.out.splitlines()[2:5]] == \
        ["exact", "worst-case", "optimistic"]
    assert "paper" not in r.out
    assert r.err.startswith("paper left out: Algorithm 1 had not finished after 0.05 s")
    assert r.err.rstrip().endswith("--methods exact,worst-case,optimistic,paper waits for it")


def test_compare_waits_for_the_paper_where_the_methods_name_it(cli, slow_paper):
    r = cli("compare", MOTIVATING, "--methods", "exact,paper")
    assert r.code == 0 and r.err == ""
    assert "| paper " in r.out


def test_a_budget_inside_the_timeout_leaves_the_timeout_running():
    with deadline.alarm(60, "outer"):
        with pytest.raises(deadline.OverBudget):
            with deadline.budget(0.01):
                for _ in range(100):
                    time.sleep(0.1)
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 0
        with deadline.budget(120):      # the outer alarm comes first: no budget of its own
            assert signal.getitimer(signal.ITIMER_REAL)[0] <= 60


# ----- smaller: wordings -----------------------------------------------------------------------
def test_benchs_help_says_its_engine_is_not_solves(cli, capsys):
    from symreg.cli.arguments import parser
    bench = parser()._subparsers._group_actions[0].choices["bench"]
    engines = next(a for a in bench._actions if a.dest == "engines")
    assert engines.default == ["symbolic"]
    assert "default symbolic, unlike solve's auto" in engines.help


def test_the_readme_says_what_the_trial_missed():
    text = (ROOT / "README.md").read_text()
    assert "skipped" in text and "Chromium" in text
    assert "symreg.import_ros(" in text.split("## From Python")[1].split("## ")[0]
    assert "ROS" in text.split("## Documentation")[1]


# ----- the import's picture: a figure, and names that do not cover each other --------------------
def test_the_decomposition_is_a_figure_whose_names_do_not_overlap(tmp_path):
    from itertools import combinations

    from matplotlib.figure import Figure

    import symreg
    from symreg.outputs.plot import decomposition_figure, plot_decomposition
    dec = symreg.import_ros(ROOT / "maps/ros/bookstore/map.yaml").decomposition
    fig = decomposition_figure(dec)
    assert isinstance(fig, Figure)
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_bbox_patch().get_window_extent(renderer) for t in fig.axes[0].texts]
    assert boxes and not any(a.overlaps(b) for a, b in combinations(boxes, 2))
    largest = max(dec.areas, key=lambda a: len(a.cells)).name
    assert largest in [t.get_text() for t in fig.axes[0].texts]
    assert plot_decomposition(dec, tmp_path / "d.png").read_bytes()[:4] == b"\x89PNG"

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

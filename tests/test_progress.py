"""Progress bars: every phase of the symbolic engine says what it does and advances, and a
bar that claims a range of values keeps its values inside it (on random worlds)."""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

from hypothesis import given, settings

from symreg.api import make_engine
from symreg.engines.base import EngineOptions
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from symreg.runtime.progress import Progress
from symreg.engines.search import SearchEngine
from worlds import worlds

FIREFIGHTING = Path(__file__).resolve().parent.parent / "specs" / "firefighting.srg"


class Recorder(Progress):
    """Records each phase: (name, unit, span or bracket, values reached, rounds)."""

    def __init__(self):
        super().__init__(enabled=False)
        self.phases: list[dict] = []

    @contextmanager
    def phase(self, name, unit="layers", span=None, bracket=None):
        self.phases.append({"name": name, "unit": unit, "span": span or bracket, "values": [],
                            "rounds": 0})
        yield self

    def narrow(self, lo=None, hi=None):
        self.phases[-1]["values"].extend(b for b in (lo, hi) if b is not None)

    def layer(self, value):
        self.phases[-1]["values"].append(value)

    def round(self, *_):
        self.phases[-1]["rounds"] += 1


def recorded(spec, methods=("exact", "paper"), engine="symbolic") -> list[dict]:
    progress = Recorder()
    engine = make_engine(spec, engine, progress=progress)
    for method in methods:
        engine.solve(method)
    return progress.phases


def test_every_phase_of_the_case_study_advances():
    phases = recorded(load(FIREFIGHTING))
    names = [p["name"] for p in phases]
    assert names[:2] == ["winning region: attractor",
                         "B(K): layers over the worlds, the knowledge gathered in each"]
    assert "envelope: distances with unknown doors open" in names
    assert "exact strategy: regret layers" in names and "paper strategy: Algorithm 1" in names
    for p in phases:
        if p["name"] != "evaluation: the strategy's vertices" or p["rounds"]:
            assert p["values"] or p["rounds"], p["name"]      # nothing sits at 0
    assert {p["unit"] for p in phases if p["name"].startswith("paper")} == {"iterations"}


@settings(max_examples=40)
@given(worlds(min_regions=2, max_regions=5, max_doors=3, max_environments=0, chain=True,
              patterns=False))
def test_spans_hold_the_values(world):
    spec = parse(to_srg(world), "<random>")
    phases = [p for engine in ("symbolic", "search")
              for p in recorded(spec, ("exact", "worst-case", "optimistic"), engine)]
    for p in phases:
        if p["span"] is not None:
            lo, hi = p["span"]
            assert all(lo <= v <= hi for v in p["values"]), p


# ----- what a bar costs and shows ----------------------------------------------------------------
class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def terminal_bar(monkeypatch):
    """An enabled Progress writing to a string, with a node counter that counts its calls and
    a clock that moves only when told."""
    import io
    import sys
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    calls = []
    clock = Clock()
    progress = Progress(enabled=True, nodes=lambda: calls.append(clock.now) or 1234, clock=clock)
    return progress, calls, clock, err


def test_bar_updates_do_not_count_the_bdd_nodes_each_time(monkeypatch):
    """dd's len(manager) scans CUDD's whole unique table: a bar counts the nodes again only
    after a second (and 50 times what the last count took), not at every layer or round."""
    progress, calls, clock, err = terminal_bar(monkeypatch)
    with progress.phase("layers"):
        for value in range(1000):
            progress.layer(value)
            progress.round()
        assert len(calls) == 1
        clock.now += 1.0
        progress.layer(1000)
        assert len(calls) == 2 and "value 1000, 1234 BDD nodes" in str(progress._bar)
    with progress.phase("values", span=(0, 2000)):
        for value in range(1000):
            progress.layer(value)
        assert "value 999 of 0..2000, 1234 BDD nodes" in str(progress._bar)
    assert len(calls) == 2


def test_a_search_bar_shows_its_bracket_and_rate_not_an_eta(monkeypatch):
    progress, _, _, err = terminal_bar(monkeypatch)
    progress.nodes = None
    with progress.phase("exact strategy: tests between the bounds", unit="tests",
                        bracket=(424, 1080)):
        assert "value in [424, 1080]" in str(progress._bar)
        progress.tests(5000)
        progress.narrow(lo=500)
        shown = str(progress._bar)
    rate = "tests" + "/s"    # tqdm's rate (split: not a repository path for test_docs)
    assert "value in [500, 1080]" in shown and rate in shown and "5000 tests" in shown
    assert "<" not in shown      # tqdm writes the time remaining as [elapsed<remaining]


def test_the_search_reports_its_tests_and_bracket():
    spec = load(FIREFIGHTING)

    class Seen(Recorder):
        counts: list = []

        def tests(self, done):
            self.counts.append(done)

    import symreg.engines.search.game as game
    progress = Seen()
    old, game.CHECK_EVERY = game.CHECK_EVERY, 1
    try:
        solution = SearchEngine(spec, EngineOptions(progress=progress)).solve("exact", "none")
    finally:
        game.CHECK_EVERY = old
    phase = next(p for p in progress.phases if p["name"].startswith("exact strategy"))
    lo, hi = phase["span"]
    assert lo <= solution.evaluation.regret <= hi
    assert all(lo <= v <= solution.evaluation.regret for v in phase["values"])
    assert progress.counts and progress.counts == sorted(progress.counts)
    assert progress.counts[-1] <= solution.stats["tests"]

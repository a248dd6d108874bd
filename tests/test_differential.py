"""Every engine against the explicit reference engine and against the brute force of eq. (6):
one differential suite, written once and run for every engine and BDD backend.

``DifferentialTests`` holds the checks (``helpers.check_against_explicit`` and
``helpers.check_against_bruteforce``) and the families of worlds; each subclass names an
engine, a backend and how many worlds of each family it can afford (the explicit engine is
the cheapest by far), so pytest shows ``TestExplicit``, ``TestSymbolicCudd``,
``TestSymbolicAutoref`` and ``TestSearch`` for every test. Every method is solved through the
pipeline (``make_engine``), as a user's is; its strategy is evaluated again on the explicit
arena and compared, values, witnesses, runs and best responses, with the explicit engine's,
and judged by the brute force in every world, for tasks owed everywhere and where possible.

The explicit and symbolic engines break ties by the same canonical rule, so they must return
the same strategy, move for move. The search is compared with its own strategy (tie-break
"none"; its tie-breaks: test_tie_break.py): strategies of the same value may differ there, so
its method's own value must be the optimum and its reported values must be its strategy's.
The explicit engine itself is checked against the brute force only. Adding an engine is one
subclass::

    class TestOther(DifferentialTests):
        ENGINE = "other"

The explicit engine's answers and the brute force are computed once per world, whichever
class asks first (``reference``). Hand-derived values on named worlds: test_engine_suite.py.
"""

from __future__ import annotations

import functools
import random
from collections import Counter
from dataclasses import replace

import pytest
from hypothesis import assume, event, given, note, settings
from hypothesis import strategies as st

from bruteforce import BruteForce
from helpers import (SPECS, bruteforce_applies, check_against_bruteforce,
                     check_against_explicit)
from symreg.api import comparable, make_engine
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from symreg.worlds.generate import patterns
from worlds import (BINDING, CUT_OFF, SECOND_ROUTE, SHORTCUT_TASKS, TRAP, TWO_DOORS, WAREHOUSE,
                    shortcut_world, worlds)

NAMED = {**{f"binding_{name}": text for name, text in BINDING.items()},
         "second_route": SECOND_ROUTE, "two_doors": TWO_DOORS, "trap": TRAP,
         "warehouse": WAREHOUSE, "cut_off": CUT_OFF}

# ----- families of worlds -------------------------------------------------------------------------
# half of the worlds get a known two-way chain through all regions, so that many are winnable
RANDOM = st.booleans().flatmap(lambda chain: worlds(max_regions=5, max_doors=3,
                                                    max_environments=1, chain=chain))
BIGGER_RANDOM = st.booleans().flatmap(lambda chain: worlds(max_regions=6, max_doors=4,
                                                           max_environments=1, chain=chain))
BROAD = worlds(min_regions=2, max_regions=5, max_doors=3, max_environments=0,
               tasks=SHORTCUT_TASKS, coordinates=False, name="broad")
SHORTCUT = st.randoms(use_true_random=False).map(shortcut_world)
WHERE_POSSIBLE_SHORTCUT = st.randoms(use_true_random=False).map(
    lambda rng: shortcut_world(rng, max_doors=3))
WHERE_POSSIBLE_BROAD = worlds(min_regions=2, max_regions=5, max_doors=3, max_environments=0,
                              coordinates=False)
MANY_WHERE_POSSIBLE = st.one_of(SHORTCUT, worlds(min_regions=2, max_regions=6, max_doors=4,
                                                 max_environments=0, coordinates=False))


def spec_of(world, where_possible: bool = False):
    if where_possible:
        world = replace(world, where_possible=True)
    return parse(to_srg(world), "<random>")


class Solved:
    """A solver whose solutions are kept: both checks ask for the same ones."""

    def __init__(self, solver):
        self.solver, self.solutions = solver, {}

    def solve(self, method, tie_break=None):
        if (method, tie_break) not in self.solutions:
            self.solutions[method, tie_break] = self.solver.solve(method, tie_break)
        return self.solutions[method, tie_break]

    def __getattr__(self, name):
        return getattr(self.solver, name)


@functools.lru_cache(maxsize=4096)
def reference(text: str):
    """(spec, the explicit engine's solver, the brute force or None) for a world's text, made
    once for every class."""
    spec = parse(text, "<random>")
    brute = BruteForce(spec.world, spec.automaton) if bruteforce_applies(spec) else None
    return spec, Solved(make_engine(spec, "explicit")), brute


class DifferentialTests:
    """The suite; a subclass sets ENGINE (a name for ``make_engine``), for BDD engines
    BACKEND, and the sizes of the families."""

    ENGINE: str = None
    BACKEND: str = None
    TIE_BREAK = None          # the tie-break it is compared under (None: the default one)
    SAME_STRATEGY = True      # the explicit engine's strategy, move for move
    METHODS = ("exact", "worst-case", "optimistic", "paper")
    RANDOM_EXAMPLES = 200     # RANDOM worlds, against the explicit engine and the brute force
    SHORTCUT_SEEDS = range(100)                    # seeded shortcut worlds ...
    SHORTCUT_SIZES: dict = {}                      # ... of these sizes (``shortcut_world``)
    SHORTCUT_EVENTS = {"regret > 0": 4, "regret 0": 10}   # ... that must happen at least so often
    MORE_SHORTCUT_SEEDS = range(100, 600)          # with -m slow, at least 20 of regret > 0
    WHERE_POSSIBLE_EXAMPLES = 120                  # per family of worlds owed where possible

    # ----- the checks -------------------------------------------------------------------------
    def solver(self, spec):
        backend = {} if self.BACKEND is None else {"backend": self.BACKEND}
        return make_engine(spec, self.ENGINE, **backend)

    def check(self, spec, bruteforce: bool = True) -> list[str]:
        """Every check on one spec; returns what happened (for statistics)."""
        text = to_srg(spec.world)
        spec, explicit, brute = reference(text)
        engine = Solved(self.solver(spec))
        methods = [m for m in self.METHODS if m in comparable(spec)]
        bruteforce = bruteforce and brute is not None
        if self.ENGINE != "explicit":
            try:   # (the brute force checks every world's best response, through the runs)
                check_against_explicit(engine, explicit, methods, self.TIE_BREAK,
                                       self.SAME_STRATEGY, environments=0 if bruteforce else 16)
            except AssertionError as error:
                raise AssertionError(f"against the explicit engine:\n{text}") from error
        if not bruteforce:
            return []
        try:
            return check_against_bruteforce(engine, methods, brute)
        except AssertionError as error:
            raise AssertionError(f"against the brute force:\n{text}") from error

    def sample(self, family, examples: int, check) -> None:
        """``check(world)`` on ``examples`` worlds drawn from ``family`` (Hypothesis; the same
        worlds for every class)."""
        settings(max_examples=examples)(given(family)(check))()

    def check_seeds(self, seeds, sizes: dict, at_least: dict) -> None:
        seen: Counter[str] = Counter()
        for seed in seeds:
            world = shortcut_world(random.Random(seed), **sizes)
            try:
                seen.update(self.check(spec_of(world)))
            except AssertionError as error:
                raise AssertionError(f"seed {seed}:\n{to_srg(world)}") from error
        assert all(seen[e] >= n for e, n in at_least.items()), seen

    # ----- spec files and named worlds ----------------------------------------------------------
    @pytest.mark.parametrize("path", SPECS, ids=[p.stem for p in SPECS])
    def test_specs(self, path):
        self.check(load(path))

    @pytest.mark.parametrize("name", sorted(NAMED))
    def test_named_worlds(self, name):
        """The hand-solved worlds of tests/worlds.py (their values: test_engine_suite.py)."""
        self.check(parse(NAMED[name], f"{name}.srg"))

    # ----- random worlds ------------------------------------------------------------------------
    def test_random_worlds(self):
        def random_world(world):
            note(to_srg(world))
            event("patterns" if world.patterns else "doors only")
            for e in self.check(spec_of(world)):
                event(e)
        self.sample(RANDOM, self.RANDOM_EXAMPLES, random_world)

    @pytest.mark.slow
    def test_more_random_worlds(self):
        def bigger_world(world):
            note(to_srg(world))
            self.check(spec_of(world))
        self.sample(BIGGER_RANDOM, 3000, bigger_world)

    def test_shortcut_worlds(self):
        """Seeded shortcut worlds (cheap uncertain doors beside an expensive known route):
        unlike the broad worlds, many of them have a positive regret and a binding
        restriction."""
        self.check_seeds(self.SHORTCUT_SEEDS, self.SHORTCUT_SIZES, self.SHORTCUT_EVENTS)

    @pytest.mark.slow
    def test_more_shortcut_worlds(self):
        self.check_seeds(self.MORE_SHORTCUT_SEEDS, self.SHORTCUT_SIZES, {"regret > 0": 20})

    # ----- tasks where possible -----------------------------------------------------------------
    # doors cut every way to the goal in some environments, unwinnable worlds included
    def where_possible(self, world) -> None:
        spec = spec_of(world, where_possible=True)
        note(to_srg(spec.world))
        for e in self.check(spec):
            event(e)

    def test_shortcut_worlds_where_possible(self):
        self.sample(WHERE_POSSIBLE_SHORTCUT, self.WHERE_POSSIBLE_EXAMPLES, self.where_possible)

    def test_broad_worlds_where_possible(self):
        self.sample(WHERE_POSSIBLE_BROAD, self.WHERE_POSSIBLE_EXAMPLES, self.where_possible)

    @pytest.mark.slow
    def test_many_worlds_where_possible(self):
        self.sample(MANY_WHERE_POSSIBLE, 2000, self.where_possible)


class TestExplicit(DifferentialTests):
    """The reference itself, against the brute force only: more worlds (it is cheap), and a
    sweep that guards the generator too (it must keep producing worlds where uncertainty
    matters)."""

    ENGINE = "explicit"
    # 1500 seeds, outside Hypothesis: its draws favour simple values, and this gives several
    # times more positive-regret worlds than its examples
    SHORTCUT_SEEDS = range(1500)
    MORE_SHORTCUT_SEEDS = range(1500, 3000)
    SHORTCUT_EVENTS = {"regret > 0": 60, "unwinnable": 100, "best response restricted": 10,
                       "paper worse than exact": 1}

    def broad(self, world):
        assume(world.environment_count <= 64)
        note(to_srg(world))
        for e in self.check(spec_of(world)):
            event(e)

    def test_broad_worlds(self):
        self.sample(BROAD, 300, self.broad)

    def test_drawn_shortcut_worlds(self):
        self.sample(SHORTCUT, 300, self.broad)

    @pytest.mark.slow
    def test_broad_worlds_slow(self):
        self.sample(BROAD, 3000, self.broad)

    @pytest.mark.slow
    def test_drawn_shortcut_worlds_slow(self):
        self.sample(SHORTCUT, 3000, self.broad)


class TestSymbolicCudd(DifferentialTests):
    ENGINE, BACKEND = "symbolic", "cudd"


class TestSymbolicAutoref(DifferentialTests):
    ENGINE, BACKEND = "symbolic", "autoref"


class TestSearch(DifferentialTests):
    """Random door worlds (dense doors, metric costs, zero-cost edges (cycles), binding
    winning-move restrictions, unwinnable worlds) and worlds with successor patterns (random
    ones, and the pattern grids of ``generate patterns``). Algorithm 1 is the symbolic
    engine's (the pipeline hands it over): not asked here."""

    ENGINE = "search"
    TIE_BREAK, SAME_STRATEGY = "none", False
    METHODS = ("exact", "worst-case", "optimistic")
    SHORTCUT_SIZES = {"max_regions": 6, "max_doors": 4}
    SHORTCUT_EVENTS = {"regret > 0": 4, "regret 0": 10}

    def against_explicit(self, world) -> None:
        note(to_srg(world))
        self.check(spec_of(world), bruteforce=False)

    def test_small_costs_and_zero_cost_cycles(self):
        self.sample(worlds(max_regions=6, max_doors=4, patterns=False, max_cost=5), 150,
                    self.against_explicit)

    def test_metric_costs_dense_doors(self):
        self.sample(worlds(max_regions=6, max_doors=5, patterns=False, max_cost=60, chain=True),
                    100, self.against_explicit)

    @pytest.mark.parametrize("setting", [("WHOLE_GRAPH", 0), ("ROWS", 2), ("ROW_ENTRIES", 1)])
    def test_distances_by_astar_and_with_few_rows_kept(self, setting):
        """Large product graphs get d_pess by an A* per state, small ones rows; d_opt is rows
        everywhere, the oldest dropped past ``ROWS`` rows or ``ROW_ENTRIES`` states. Forced on
        small worlds, each gives the explicit engine's answers."""
        import symreg.engines.search.rows as rows
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(rows, *setting)
            self.sample(worlds(max_regions=6, max_doors=5, patterns=False, max_cost=30,
                               chain=True), 60, self.against_explicit)

    def test_pattern_worlds(self):
        """Successor patterns, with doors or without: where winning cannot bind B is a path in
        one completion of K; where it may, W comes from the symbolic attractor and B is a
        cooperative play through moves whose every answer stays in W."""
        self.sample(worlds(max_regions=6, max_doors=3, patterns=True, max_cost=8, chain=True),
                    200, self.against_explicit)

    @pytest.mark.parametrize("size,k,seed", [(3, 2, seed) for seed in range(6)]
                             + [(4, k, seed) for k in (3, 4) for seed in range(6)])
    def test_pattern_grids(self, size, k, seed):
        """The paper's own model: every cell's streets known, k cells with three successor
        patterns. Their options share the cell's tree streets, so winning cannot bind."""
        world = patterns(size, k, seed)
        got = make_engine(spec_of(world), "search").solve("exact", "none")
        assert got.engine == "search" and got.stats["b_method"] == "completion-paths"
        self.check(spec_of(world), bruteforce=False)

    @pytest.mark.slow
    def test_many_random_worlds(self):
        self.sample(worlds(max_regions=7, max_doors=5, patterns=False, max_cost=30), 3000,
                    self.against_explicit)

    @pytest.mark.slow
    def test_many_random_pattern_worlds(self):
        self.sample(worlds(max_regions=7, max_doors=4, patterns=True, max_cost=30, chain=True),
                    2000, self.against_explicit)

"""One engine suite, written once and run for every engine and BDD backend.

``EngineTests`` holds the named worlds and their hand-derived values; each subclass names an
engine and a backend, so pytest shows ``TestExplicit``, ``TestSymbolicCudd`` and
``TestSymbolicAutoref`` for every test. Adding an engine is one subclass:

    class TestSearch(EngineTests):
        ENGINE = "search"

Only the public interface is used: ``make_engine``, ``engine.solve``, ``engine.run``,
``engine.best_response_cost`` and ``solution.to_json``. The differential tests on random worlds
(every engine against the explicit one and the brute force) are in test_differential.py.

How the values below are derived (docs/design.md): B(t), the best response in a world t, is
the least cost in t of a strategy that wins in *every* world (eq. 6: min over Stra_phi), and a
strategy's regret is the maximum over worlds t of its cost in t minus B(t). Facts are ordered
as in the spec, environments as tuples of their values (0 closed, 1 open).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from symreg.language.parser import load, parse
from symreg.api import METHODS, make_engine
from helpers import FIREFIGHTING, MOTIVATING
from worlds import BINDING, SECOND_ROUTE, TRAP, TWO_DOORS

FIREFIGHTING_SPEC = FIREFIGHTING
CLOSED, OPEN = 0, 1

# Not winnable: the only way to the target is a door, so in the world where it is closed no
# strategy can do the task; every method says so and returns no strategy.
DOOR_ONLY = """\
world door_only
region s
region t : a
start s
door d : s -> t cost 1
task "F a"
"""

# Not winnable in any world: nothing is hidden and t cannot be reached.
NO_WAY = """\
world no_way
region s
region t : a
start s
edge t -> s cost 1
task "F a"
"""


def values(world, **facts) -> tuple[int, ...]:
    """An environment as the tuple of its facts' values, from ``name=value`` keywords."""
    return tuple(facts[f.name] for f in world.facts)


class EngineTests:
    """The suite; a subclass sets ENGINE (a name for ``make_engine``) and, for BDD engines,
    BACKEND."""

    ENGINE = None
    BACKEND = None

    # ----- helpers ---------------------------------------------------------------------------
    @pytest.fixture(scope="class")
    def engines(self):
        """``engines(source)`` is (spec, engine) for a spec file or text, made once per class:
        building the engine is the expensive part."""
        made = {}

        def get(source):
            if source not in made:
                spec = load(source) if isinstance(source, Path) else parse(source)
                backend = {} if self.BACKEND is None else {"backend": self.BACKEND}
                made[source] = spec, make_engine(spec, self.ENGINE, **backend)
            return made[source]
        yield get
        made.clear()

    def run(self, engine, solution, spec, name):
        return engine.run(solution.strategy, spec.world.environment(name).values, name)

    def check_solution(self, solution, method, regret, worst, best):
        """The values, and the same values in the JSON every engine writes."""
        assert solution.winnable and solution.evaluation.winning
        ev = solution.evaluation
        assert (ev.regret, ev.worst_case_cost, ev.best_case_cost) == (regret, worst, best)
        doc = solution.to_json()
        assert (doc["method"], doc["winnable"], doc["guarantees_task"]) == (method, True, True)
        assert (doc["regret"], doc["worst_case_cost"], doc["best_case_cost"]) == (
            regret, worst, best)
        w = doc["witness"]
        assert w["cost"] - w["best_response_cost"] == regret

    # ----- the paper's motivating example (specs/motivating.srg) -----------------------------
    # From r0, the long way r0 r1 r3 r4 r5 costs 3 + 3 + 2 + 2 = 10 in every world; the short
    # way r0 r2 r5 costs 1 + 2 = 3 and needs the wall (seen from r2) open. B: 3 without the
    # wall, 10 with it (nothing is trapped: every move can be undone). Looking first costs 3
    # (regret 0) or r0 r2 r0 then the long way, 1 + 1 + 10 = 12 (regret 12 - 10 = 2); the
    # long way regrets 10 - 3 = 7 where there is no wall. So the minimum regret is 2 (worst
    # case 12, best case 3), and the min-max planner walks around: 10 everywhere, regret 7.
    def test_motivating_exact(self, engines):
        spec, engine = engines(MOTIVATING)
        solution = engine.solve("exact")
        self.check_solution(solution, "exact", 2, 12, 3)
        witness = solution.to_json()["witness"]
        assert {k: witness[k] for k in ("environment", "revealed", "path", "cost",
                                        "best_response_cost")} == {
            "environment": {"wall": "closed"}, "revealed": {"wall": "closed"},
            "path": ["r0", "r2", "r0", "r1", "r3", "r4", "r5"], "cost": 12, "best_response_cost": 10}
        no_wall = self.run(engine, solution, spec, "no_wall")
        assert (no_wall.path, no_wall.cost, no_wall.best_response_cost) == (("r0", "r2", "r5"), 3, 3)
        wall = self.run(engine, solution, spec, "wall")
        assert wall.path == ("r0", "r2", "r0", "r1", "r3", "r4", "r5")
        assert (wall.reached, wall.cost, wall.best_response_cost, wall.regret) == (True, 12, 10, 2)

    def test_motivating_worst_case(self, engines):
        spec, engine = engines(MOTIVATING)
        solution = engine.solve("worst-case")
        self.check_solution(solution, "worst-case", 7, 10, 10)
        assert solution.to_json()["witness"]["environment"] == {"wall": "open"}

    # Algorithm 1 and the optimistic planner both look at the wall first, like the exact
    # method (the optimistic one assumes the wall open and replans when it is not).
    @pytest.mark.parametrize("method", ["paper", "optimistic"])
    def test_motivating_other_methods(self, engines, method):
        _, engine = engines(MOTIVATING)
        self.check_solution(engine.solve(method), method, 2, 12, 3)

    def test_motivating_best_response(self, engines):
        spec, engine = engines(MOTIVATING)
        world = spec.world
        assert engine.best_response_cost(values(world, wall=OPEN)) == 3
        assert engine.best_response_cost(values(world, wall=CLOSED)) == 10

    # ----- Algorithm 1 fooled by a second route (tests/worlds.py, derivation there) ---------
    # B: d0 open 7 (r0 r3 r2: 6 + 1), closed 12 (b first: r0 r2 r0 r3, 3 + 3 + 6). a-first
    # regrets 15 - 12 = 3, b-first 12 - 7 = 5; Algorithm 1 goes for b (r0 r2) and claims 5.
    def test_second_route(self, engines):
        spec, engine = engines(SECOND_ROUTE)
        assert engine.best_response_cost(values(spec.world, d0=OPEN)) == 7
        assert engine.best_response_cost(values(spec.world, d0=CLOSED)) == 12
        exact = engine.solve("exact")
        assert exact.evaluation.regret == 3
        paper = engine.solve("paper")
        assert paper.evaluation.regret == 5 and paper.claimed_regret == 5
        assert self.run(engine, paper, spec, "open").path[:2] == ("r0", "r2")

    # Without the second route r0 <-> r3, Algorithm 1's only alternative to r1 is b-first,
    # scored 15 - 12 = 3, and it chooses right: both methods regret 3.
    def test_second_route_removed(self, engines):
        _, engine = engines(SECOND_ROUTE.replace("edge r0 <-> r3 cost 6\n", ""))
        assert engine.solve("exact").evaluation.regret == 3
        assert engine.solve("paper").evaluation.regret == 3

    # ----- Algorithm 1's claim is not its regret (tests/worlds.py, derivation there) --------
    # B per (d0, d1): closed/closed 11 (r0 r1 r3: 5 + 6), closed/open 10 (r0 r2 r1 r3:
    # 3 + 1 + 6), d0 open 3 (r0 r2 r3: 3 + 0). Going to r2 first pays 3, 3, 10 or, with both
    # closed, r0 r2 r0 r1 r3 = 17: regret 6, the minimum. Algorithm 1 goes to r1, claims 10,
    # and really regrets 8: r0 r1 r3 = 11 where d0 is open and d1 closed, against 3.
    def test_two_doors(self, engines):
        spec, engine = engines(TWO_DOORS)
        world = spec.world
        for (d0, d1), b in {(CLOSED, CLOSED): 11, (CLOSED, OPEN): 10, (OPEN, CLOSED): 3,
                            (OPEN, OPEN): 3}.items():
            assert engine.best_response_cost(values(world, d0=d0, d1=d1)) == b
        assert engine.solve("exact").evaluation.regret == 6
        paper = engine.solve("paper")
        assert paper.claimed_regret == 10 and paper.evaluation.regret == 8
        witness = paper.to_json()["witness"]
        assert witness["environment"] == {"d0": "open", "d1": "closed"}
        assert witness["path"] == ["r0", "r1", "r3"]

    # ----- the best response wins everywhere (TRAP, tests/worlds.py) ------------------------
    # With e and d open the cheapest path s r t costs 2, but entering r without having seen d
    # (from p) traps the robot where d is closed, so B = 8 (s p s r t: 3 + 3 + 1 + 1) and 10
    # in the other worlds. Straight to t (10) regrets 2; looking from p regrets 6 (s p s t =
    # 16 where e is closed). The optimistic planner enters r and can be stuck there.
    def test_trap(self, engines):
        spec, engine = engines(TRAP)
        world = spec.world
        assert engine.best_response_cost(values(world, e=OPEN, d=OPEN)) == 8
        for e, d in [(CLOSED, CLOSED), (CLOSED, OPEN), (OPEN, CLOSED)]:
            assert engine.best_response_cost(values(world, e=e, d=d)) == 10
        exact = engine.solve("exact")
        self.check_solution(exact, "exact", 2, 10, 10)
        run = engine.run(exact.strategy, values(world, e=OPEN, d=OPEN))
        assert (run.path, run.cost, run.best_response_cost) == (("s", "t"), 10, 8)
        optimistic = engine.solve("optimistic")
        assert optimistic.winnable and not optimistic.evaluation.winning
        assert optimistic.evaluation.failure and optimistic.evaluation.witness is None
        assert optimistic.to_json()["guarantees_task"] is False

    # ----- one-way rooms (BINDING, tests/worlds.py) -----------------------------------------
    # trap: the room's exit d is seen only inside it, so no strategy that wins everywhere
    # enters: B = 10 in both worlds, the safe s -> goal regrets 0 (an optimistic B of 2 would
    # make it 8).
    def test_room_trap(self, engines):
        spec, engine = engines(BINDING["trap"])
        for d in (CLOSED, OPEN):
            assert engine.best_response_cost(values(spec.world, d=d)) == 10
        self.check_solution(engine.solve("exact"), "exact", 0, 10, 10)

    # trap_with_look: d is seen from hall, one step from s and from the room. Looking costs
    # s hall (1), then room goal (2) when d is open: 3; else hall s goal (1 + 9): 11. B: 3 with
    # d open (the look is part of a strategy that wins everywhere), 9 with d closed (s goal).
    # Looking regrets 11 - 9 = 2, going straight 9 - 3 = 6: the minimum is 2.
    def test_room_with_a_look(self, engines):
        spec, engine = engines(BINDING["trap_with_look"])
        assert engine.best_response_cost(values(spec.world, d=OPEN)) == 3
        assert engine.best_response_cost(values(spec.world, d=CLOSED)) == 9
        self.check_solution(engine.solve("exact"), "exact", 2, 11, 3)

    # ----- the firefighting case study (specs/firefighting.srg, paper Sec. V) ----------------
    # Every street block and door costs 1, every bridge leg 4. The known detour base square3
    # park1 (extinguisher) bridge1 park2 bridge2 square4 costs 1 + 1 + 4 * 4 = 18 in every
    # world; the shortest door routes are west, base square3 park1 building2 square4 (4, both
    # doors of building2 open), and east, base square1 square2 building3 park3 square4 (5,
    # both doors of building3 open). B is 4, 5 or 18 accordingly.
    #
    # exact, 8: going east first, the robot sees building3's square2 door at 2. Open: it
    # enters (3) and sees the park3 door; open, it finishes at 5 (regret 0, T1); closed, back
    # to park1 (8), where it must try building2 (skipping it pays 24 against B = 4): in (9),
    # and with the square4 door closed back out and over the bridges: 10 + 16 = 26 against
    # B = 18, regret 8 (the witness). Closed at square2: back to park1 (6) and building2: 8
    # against 4 (T2, regret 4) or over the bridges, 6 + 16 = 22 against 18. Going west first
    # regrets at least 12 (building2 half open, then east and both of building3's doors
    # tried: 30 against 18, or giving up for the bridges: 20 against B = 5), never looking 14.
    # worst-case, 14: the bridges (18) everywhere, against B = 4 where building2 is open.
    # optimistic, 12: all doors assumed open, it heads west (4 < 5), and in the witness world
    # tries building2 (in and out: 4), then building3 (park1 to square2 4, in and out 2), then
    # back to park1 (4) and the bridges (16): 30 against 18; its best case is T2's 4.
    # paper, 15: Algorithm 1's local regrets at the base are west 20 - 6 = 14 (its claim) and
    # east 22 - 4 = 18, so it goes west; where building2 is half open and building3 open it
    # pays 20 (building2 in and out, then the bridges) against B = 5.
    FIREFIGHTING = {"exact": (8, 26, 5), "worst-case": (14, 18, 18), "optimistic": (12, 30, 4),
                    "paper": (15, 20, 4)}

    @pytest.mark.parametrize("method", METHODS)
    def test_firefighting(self, engines, method):
        _, engine = engines(FIREFIGHTING_SPEC)
        solution = engine.solve(method)
        self.check_solution(solution, method, *self.FIREFIGHTING[method])
        if method == "paper":
            assert solution.claimed_regret == 14

    def test_firefighting_runs(self, engines):
        spec, engine = engines(FIREFIGHTING_SPEC)
        solution = engine.solve("exact")
        t1 = self.run(engine, solution, spec, "T1")
        assert t1.path == ("base", "square1", "square2", "building3", "park3", "square4")
        assert (t1.cost, t1.best_response_cost, t1.regret) == (5, 5, 0)
        t2 = self.run(engine, solution, spec, "T2")
        assert t2.path == ("base", "square1", "square2", "square1", "base", "square3", "park1",
                           "building2", "square4")
        assert (t2.cost, t2.best_response_cost, t2.regret) == (8, 4, 4)
        witness = solution.to_json()["witness"]
        assert (witness["cost"], witness["best_response_cost"]) == (26, 18)
        assert witness["environment"]["door_b3_square2"] == "open"
        assert witness["environment"]["door_b3_park3"] == "closed"

    # ----- worlds where no strategy guarantees the task -------------------------------------
    # The reason is the same sentence from every engine: where the door is closed nothing
    # reaches t; in no_way no passage leaves s at all.
    @pytest.mark.parametrize("text, reason", [
        (DOOR_ONLY, "the task cannot be done at all in any environment where d is closed"),
        (NO_WAY, "the task cannot be done in any environment: no path from s does it, "
                 "whatever is hidden")], ids=["door_only", "no_way"])
    @pytest.mark.parametrize("method", METHODS)
    def test_unwinnable(self, engines, text, reason, method):
        _, engine = engines(text)
        solution = engine.solve(method)
        assert not solution.winnable and solution.evaluation is None
        assert solution.strategy is None and solution.reason == reason
        doc = solution.to_json()
        assert (doc["winnable"], doc["guarantees_task"], doc["regret"], doc["witness"]) == (
            False, False, None, None)
        assert doc["reason"] == solution.reason


class TestExplicit(EngineTests):
    ENGINE = "explicit"


class TestSymbolicCudd(EngineTests):
    ENGINE, BACKEND = "symbolic", "cudd"


class TestSymbolicAutoref(EngineTests):
    ENGINE, BACKEND = "symbolic", "autoref"


class TestSearch(EngineTests):
    ENGINE = "search"

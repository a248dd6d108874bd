"""What the test modules share (fixtures stay in conftest.py, random worlds in worlds.py, the
oracle of eq. (6) in bruteforce.py): the spec files, the views of solutions the cross-checks
compare, and the two checks every engine's answers go through -- against the explicit
reference engine and against the brute force. Test modules import from here, never from each
other.
"""

from __future__ import annotations

import itertools
import random
from pathlib import Path
from typing import Optional

from bruteforce import BruteForce
from symreg.engines.explicit.evaluate import evaluate
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.model import World
from symreg.worlds.ctp import Graph, GraphEdge

ROOT = Path(__file__).resolve().parent.parent
SPEC_DIR = ROOT / "specs"
SPECS = sorted(SPEC_DIR.glob("*.srg"))
"""Every spec file of specs/, in name order."""
MOTIVATING = SPEC_DIR / "motivating.srg"
"""The paper's motivating example (Fig. 1): read it from here, never inline it."""
FIREFIGHTING = SPEC_DIR / "firefighting.srg"
MAPS = ROOT / "maps"


# ----- views of solutions ------------------------------------------------------------------------
def outcome(solution) -> tuple:
    """What two engines giving the same strategy agree on: winnable, and the evaluation."""
    ev = solution.evaluation
    if ev is None:
        return (solution.winnable,)
    return (solution.winnable, ev.winning, ev.regret, ev.worst_case_cost, ev.best_case_cost)


def values(ev) -> tuple:
    """An evaluation's values: winning, regret, worst and best case."""
    return (ev.winning, ev.regret, ev.worst_case_cost, ev.best_case_cost)


def reached(engine, choose) -> set:
    """The arena vertices a strategy visits in some world (``engine``: the explicit engine,
    whose ``arena`` is enumerated)."""
    arena = engine.arena
    seen, todo = set(), list(arena.initial)
    while todo:
        v = todo.pop()
        if v in seen or arena.accepting(v):
            continue
        seen.add(v)
        m = next((m for m in arena.moves[v] if m.target == choose(v)), None)
        if m is not None:
            todo.extend(m.outcomes)
    return seen


def binds(engine) -> bool:
    """The winning-move restriction binds (``engine``: a ``SymbolicEngine``): B(K) is above
    the distance from the start over the passages some completion of K has, for some K."""
    enc, bdd = engine.enc, engine.bdd
    xq = list(enc.layout.x + enc.layout.q)
    start = engine.start_vertex()
    return any(engine.best.at(c) != bdd.exist(xq, engine.optimistic.at(c) & start)
               & enc.invariant_knowledge
               for c in set(engine.best.values) | set(engine.optimistic.values))


# ----- worlds ------------------------------------------------------------------------------------
def first_drawn(seed: int, make, accept):
    """The first (world, spec) that ``make(rng)`` draws and ``accept(spec)`` takes, from seeds
    derived from ``seed``: every parametrized case then checks something."""
    for attempt in itertools.count():
        world = make(random.Random(seed * 7919 + attempt))
        spec = parse(to_srg(world), "<random>")
        if accept(spec):
            return world, spec


def random_graph(rng: random.Random, nodes: int) -> Graph:
    """A small random Canadian Traveller graph: a few more edges than nodes, each closed with
    probability 0, 0.2, 0.5 or 0.9, costs 1 to 9."""
    pairs = [(u, v) for u in range(1, nodes + 1) for v in range(u + 1, nodes + 1)]
    chosen = sorted(rng.sample(pairs, min(len(pairs), rng.randint(nodes, nodes + 2))))
    return Graph("g", nodes, tuple(GraphEdge(u, v, rng.choice((0.0, 0.2, 0.5, 0.9)),
                                             rng.randint(1, 9)) for u, v in chosen))


def values_of(world: World, description: dict[str, str]) -> tuple[int, ...]:
    """An environment as a tuple of fact values, from a witness's ``{fact: value}``."""
    return tuple(f.domain.index(description[f.name]) for f in world.facts)


# ----- the two cross-checks ------------------------------------------------------------------------
def check_witness(engine, solution) -> None:
    """The witness is a play of the strategy, in a world where it attains the regret."""
    w, world = solution.evaluation.witness, engine.world
    actual = values_of(world, w.environment)
    run = engine.run(solution.strategy, actual)
    assert (run.path, run.cost, run.best_response_cost) == (w.path, w.cost, w.best_response_cost)
    assert w.cost - w.best_response_cost == solution.evaluation.regret
    assert set(w.seen) == {f.name for f in world.facts if f.revealed_at & set(w.path)}


def check_against_explicit(engine, explicit, methods, tie_break: Optional[str] = None,
                           same_strategy: bool = True, environments: int = 16) -> None:
    """``engine`` (a solver, ``make_engine``) against ``explicit`` (the explicit engine's
    solver) on every method of ``methods``, ``engine`` solving under ``tie_break`` and the
    reference under the default one: the same winnability and reasons; the strategy evaluated
    again on the explicit arena gives the values ``engine`` reports; the method's own value
    (regret, worst case) is the reference's, and every value where the method's strategy is
    canonical (optimistic, paper, and ``same_strategy``); with ``same_strategy`` the same
    moves wherever the strategy goes, the same witness and the same runs in the named
    environments; the witness is a play attaining the regret; the best responses agree."""
    spec = engine.spec
    text = to_srg(spec.world)
    assert engine.winnable == explicit.winnable, text
    for method in methods:
        ref, got = explicit.solve(method), engine.solve(method, tie_break)
        if ref.evaluation is None:
            assert outcome(got) == outcome(ref), (method, text)
            assert got.evaluation is None and got.strategy is None
            assert got.reason == ref.reason, (method, text)
            continue
        if got.engine == "symbolic":
            assert got.stats["b_method"] == "completions"
        # the evaluation is that of the strategy it returns, valued again on the arena
        again = evaluate(explicit.engine.arena, explicit.engine.best, got.strategy.choose)
        assert values(again) == values(got.evaluation), (method, text)
        own = {"exact": "regret", "worst-case": "worst_case_cost"}.get(method)
        if own:
            assert getattr(got.evaluation, own) == getattr(ref.evaluation, own), (method, text)
        if same_strategy or own is None:   # optimistic: the same canonical free-space plan
            assert outcome(got) == outcome(ref), (method, text)
        if method == "paper":
            assert got.claimed_regret == ref.claimed_regret, text
            assert got.stats["iterations"] == ref.stats["iterations"]
        if same_strategy:
            for v in reached(explicit.engine, ref.strategy.choose):
                assert got.strategy.choose(v) == ref.strategy.choose(v), (method, v, text)
            for env in spec.world.environments:
                assert (engine.run(got.strategy, env.values, env.name)
                        == explicit.run(ref.strategy, env.values, env.name)), (method, text)
        if got.evaluation.winning:
            check_witness(engine, got)
            if same_strategy:   # one rule picks it
                assert got.evaluation.witness == ref.evaluation.witness, (method, text)
    for actual in itertools.islice(spec.world.all_environments(), environments):
        assert engine.best_response_cost(actual) == explicit.best_response_cost(actual), actual


def bruteforce_applies(spec, environments: int = 64) -> bool:
    """Whether the brute force is cheap on ``spec``: at most ``environments`` worlds."""
    return spec.world.environment_count <= environments


def check_against_bruteforce(engine, methods, brute: Optional[BruteForce] = None,
                             tie_break: Optional[str] = None) -> list[str]:
    """``engine`` (a solver) against the brute force of eq. (6) (tests/bruteforce.py), on a
    task owed everywhere or where possible: the same winnability; ``exact`` attains the least
    regret, ``worst-case`` the min-max cost, no method beats the regret; every evaluation is
    what simulating the strategy in every world gives; only the optimistic planner may fail to
    guarantee the task; the witness world attains the regret, its play is the strategy's, it
    lists the facts its play sees and the others do not change the play (Fact 1); the runs in
    every world are the simulated plays, stop exactly where the task is impossible, and have
    the right cost in hindsight. Returns what happened, for statistics."""
    spec = engine.spec
    world = spec.world
    brute = brute or BruteForce(world, spec.automaton)
    events = []
    if brute.possible is not None:
        impossible = sum(not p for p in brute.possible)
        events.append(f"{'some' if impossible else 'no'} impossible environments")
    assert engine.winnable == brute.winnable
    solutions = {m: engine.solve(m, tie_break) for m in methods}
    if not brute.winnable:
        assert brute.regret is None and brute.opt is None
        for s in solutions.values():
            assert not s.winnable and s.evaluation is None and s.strategy is None and s.reason
        return events + ["unwinnable"]
    regret, opt = brute.regret, brute.opt
    events.append("regret > 0" if regret > 0 else "regret 0")
    if opt != brute.unrestricted_opt():
        events.append("best response restricted")  # the winning-move restriction binds
    if "exact" in solutions:
        assert solutions["exact"].evaluation.regret == regret
    if "worst-case" in solutions:
        assert solutions["worst-case"].evaluation.worst_case_cost == brute.min_max_cost
    for method, s in solutions.items():
        ev = s.evaluation
        verdict = brute.judge(s.strategy.choose)
        # the evaluation is what simulating the strategy in every world gives
        assert values(ev) == (verdict.winning, verdict.regret, verdict.worst_case_cost,
                              verdict.best_case_cost), method
        if not ev.winning:
            assert method == "optimistic", f"{method} does not guarantee the task: {ev.failure}"
            assert ev.failure and ev.witness is None
            events.append("optimistic fails")
            continue
        assert ev.regret >= regret
        if ev.regret > regret:
            events.append(f"{method} worse than exact")
        # the witness world attains the regret
        w = ev.witness
        t = values_of(world, w.environment)
        play = brute.play(s.strategy.choose, t)
        assert (play.path, play.cost) == (w.path, w.cost)
        assert w.best_response_cost == opt[brute.index[t]]
        assert w.cost - w.best_response_cost == ev.regret
        # it lists the facts its play sees; the others do not change the play (Fact 1)
        seen = {f.name for f in world.facts if f.revealed_at & set(w.path)}
        assert set(w.seen) == seen and w.revealed == {n: w.environment[n] for n in seen}
        assert w.unseen_doors + w.unseen_patterns == len(world.facts) - len(seen)
        for other in brute.environments:
            if all(other[i] == t[i] for i, f in enumerate(world.facts) if f.name in seen):
                assert brute.play(s.strategy.choose, other).path == w.path
        # runs in every world: the simulated plays, stops where the task is impossible, and
        # the right cost in hindsight
        for t, p in zip(brute.environments, verdict.plays):
            run = engine.run(s.strategy, t)
            assert (run.finished, run.path, run.cost) == (True, p.path, p.cost), (method, t)
            possible = brute.possible is None or brute.possible[brute.index[t]]
            assert run.stopped == (not possible) and run.reached == possible, (method, t)
            assert run.best_response_cost == opt[brute.index[t]], (method, t)
    return events

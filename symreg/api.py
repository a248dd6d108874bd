"""The library's front door: solve a spec with a method and an engine, run, compare.

The command line is a thin layer over these functions; a Python user calls them directly.
"""

from __future__ import annotations

import difflib
import random
import time
from dataclasses import dataclass, replace
from typing import Iterable, Iterator, NamedTuple, Optional

from symreg.engines.base import Delegated, EngineOptions, Limits
from symreg.engines.explicit.methods import free_space
from symreg.pipeline import expected
from symreg.pipeline.checks import check_tie_break
from symreg.pipeline.pick import ENGINES
from symreg.pipeline.solver import Solver
from symreg.vocabulary import METHODS, TIED_METHODS
from symreg.errors import SymregError
from symreg.language.facts import DoorValue, Values, read_value
from symreg.model import Environment, Fact, Spec
from symreg.outputs.notebook import comparison_html   # and how solutions and runs show themselves
from symreg.play import every_play, run as play_in
from symreg.runtime.progress import SILENT, Progress
from symreg.reason import run_ending
from symreg.result import Evaluation, Run, Solution
from symreg.worlds.mapworld import embedded_map, remember_map

def make_engine(spec: Spec, engine: str = "auto", backend: str = "cudd",
                progress: Progress = SILENT, max_memory: Optional[int] = None,
                reorder: bool = False) -> Solver:
    """The solver of a spec with the engine ``engine`` names (``pick.ENGINES``): ``auto``
    is the engine ``pick`` picks, the symbolic one or the search. ``max_memory`` is in bytes
    (CUDD's limit for the symbolic engine, the process's resident size for the search);
    ``backend`` and ``reorder`` concern BDDs only."""
    return Solver(spec, engine, EngineOptions(backend, reorder, max_memory, progress))


def _engine(spec: Spec, engine, backend: str) -> Solver:
    """A solver as given, or made from an engine's name."""
    return make_engine(spec, engine, backend) if isinstance(engine, str) else engine


def solve(spec: Spec, method: str = "exact", engine="auto", backend: str = "cudd",
          tie_break: Optional[str] = None, time_limit: Optional[float] = None,
          gap: Optional[float] = None) -> Solution:
    """``engine`` is one of ``ENGINES`` or a solver made by ``make_engine``; ``tie_break``
    (``vocabulary.TieBreak``) picks among the strategies attaining the method's value, by
    default the least worst case (``pipeline.checks.check_tie_break``). With ``time_limit``
    (seconds) or ``gap`` (a fraction, 0.05) the exact method may stop early with the best
    strategy found and what is proven of it (``Solution.certificate``; docs/usage.md,
    "Anytime answers")."""
    return _engine(spec, engine, backend).solve(method, tie_break, Limits(time_limit, gap))


WITNESS = "witness"   # --env witness: the world where the strategy's regret is attained


def environment_values(spec: Spec, name: str) -> tuple[int, ...]:
    try:
        return spec.world.environment(name).values
    except Exception as error:  # ModelError: unknown name
        raise SymregError(str(error)) from None


def assigned_environment(spec: Spec, assignments: dict[str, str],
                         default: Optional[str] = None) -> Environment:
    """An ad-hoc environment: door -> "open"/"closed", pattern region -> its 1-based index or
    its set ("{a, b}"); ``default`` ("open"/"closed") fills the doors not given, as an
    environment's ``default`` does in a spec. Named by its assignments."""
    world = spec.world
    fill = None if default is None else read_value(default)
    if default is not None and not isinstance(fill, DoorValue):
        raise SymregError(f"the default must be open or closed, not {default!r}")
    values = Values(world.facts, fill)
    for name, text in assignments.items():
        if name not in world.fact_index:
            close = difflib.get_close_matches(name, list(world.fact_index), n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise SymregError(f"{name!r} is not a door or pattern region of {world.name!r}{hint}")
        i = world.fact_index[name]
        value = read_value(text.strip())
        if value is None or not values.give(i, value):
            raise _misfit(world.facts[i], text.strip())
    missing = values.unset()
    if missing:
        more = " or give --default open|closed" if default is None and any(
            world.facts[world.fact_index[m]].kind == "door" for m in missing) else ""
        raise SymregError(f"the environment leaves {', '.join(missing)} unset; set "
                          f"{'it' if len(missing) == 1 else 'them'}{more}")
    name = ",".join(f"{k}={v.strip()}" for k, v in assignments.items())
    if default is not None:
        name += f"{',' if name else ''}others {default}"
    return values.environment(name)


def _misfit(fact: Fact, text: str) -> SymregError:
    if fact.kind == "door":
        return SymregError(f"door {fact.name!r} is open or closed, not {text!r}")
    return SymregError(f"{fact.name!r} has the successor sets {' | '.join(fact.domain)}; give "
                       f"one of them or its number (1 to {len(fact.domain)}), not {text!r}")


def _actual(spec: Spec, env: "str | Environment", evaluation: Optional[Evaluation],
            method: str) -> Environment:
    """A named environment, an ad-hoc one, or (``witness``, unless the spec names one so)
    the world where the strategy's regret is attained (``evaluation``'s witness)."""
    if isinstance(env, Environment):
        return env
    if wants_witness(spec, env):
        witness = evaluation.witness
        if witness is None:
            why = (evaluation.failure if not evaluation.winning else "its plays were too many to "
                   "value in the time it had, so no world was found")
            raise SymregError(f"the {method} strategy has no witness: {why}")
        facts = spec.world.facts
        return Environment(WITNESS, tuple(f.domain.index(witness.environment[f.name])
                                          for f in facts))
    return Environment(env, environment_values(spec, env))


def wants_witness(spec: Spec, env: "str | Environment") -> bool:
    """``--env witness``, where the spec has no environment of that name."""
    return env == WITNESS and WITNESS not in {e.name for e in spec.world.environments}


def sample_environments(spec: Spec, limit: int = 1000,
                        seed: int = 0) -> tuple[list[tuple[int, ...]], Optional[int]]:
    """Every environment when there are at most ``limit``, else a seeded sample of ``limit``;
    with the seed when it is a sample (None when every environment is there)."""
    world = spec.world
    if world.environment_count <= limit:
        return list(world.all_environments()), None
    rng = random.Random(seed)
    return [tuple(rng.randrange(len(f.domain)) for f in world.facts) for _ in range(limit)], seed


PLAYS = 20_000
"""Vertices of a strategy's plays that ``compare`` walks to take its mean cost and failures
over every environment exactly, before it samples environments instead."""

SAMPLE_SHARE = 0.5
MIN_SAMPLE = 100
"""A sample stops once its runs took ``SAMPLE_SHARE`` of the solve's seconds, after at least
``MIN_SAMPLE`` runs (or at ``limit``): the mean cost is an estimate that need not cost more
than the strategy."""


@dataclass
class Comparison:
    """One row of ``symreg compare``; ``sample_seed`` is None when mean cost and failures are
    over every environment, else the seed of the sample they are over."""

    method: str
    solution: Solution
    mean_cost: Optional[float]
    failures: int
    environments: int
    failed_named: list[str]
    sample_seed: Optional[int] = None
    seconds: float = 0.0       # the solution's, and the runs in the environments
    run_seconds: float = 0.0   # the runs (or the walk over every play) alone
    regret_seen: Optional[int] = None   # where the regret was not evaluated: its runs' largest

    def to_json(self) -> dict:
        s = self.solution.to_json()
        estimated = ("expected_cost_ci95", "expected_cost_samples", "expected_cost_seed")
        return {"method": self.method, "world": s["world"], "tie_break": s["tie_break"],
                "regret": s["regret"], "worst_case_cost": s["worst_case_cost"],
                "best_case_cost": s["best_case_cost"], "mean_cost": self.mean_cost,
                "failures": self.failures, "environments": self.environments,
                "sample_seed": self.sample_seed,
                "failed_named_environments": self.failed_named,
                "claimed_regret": s.get("claimed_regret"),
                **({"regret_seen": self.regret_seen} if self.regret_seen is not None else {}),
                **{k: s[k] for k in ("expected_cost", *estimated) if k in s},
                **{k: s[k] for k in ("optimal", "lower_bound", "gap") if k in s},
                "seconds": round(self.seconds, 4), "run_seconds": round(self.run_seconds, 4)}


def comparable(spec: Spec) -> tuple[str, ...]:
    """The methods ``compare`` runs by default: all, the paper's last (it may take long where
    the others are quick, and a time limit then stops it alone), and not where the task is
    owed only where possible (Algorithm 1 cannot stop)."""
    return tuple(m for m in METHODS if m != "paper") + (
        () if spec.world.where_possible else ("paper",))


class Comparisons(list):
    """What ``compare`` returns: its rows, one ``Comparison`` per method; in a notebook, the
    table of ``symreg compare`` and the methods' bars."""

    def _repr_html_(self) -> str:
        return comparison_html(self)


def compare(spec: Spec, methods: Optional[Iterable[str]] = None, engine="auto",
            backend: str = "cudd", limit: int = 1000, seed: int = 0,
            tie_break: Optional[str] = None, time_limit: Optional[float] = None,
            gap: Optional[float] = None) -> Comparisons:
    """Every method on one spec: exact regret, costs over every environment or a seeded
    sample of ``limit`` of them; ``tie_break`` for the methods it applies to
    (``vocabulary.TIED_METHODS``); ``time_limit`` and ``gap`` for the exact method's solve
    (``solve``)."""
    return Comparisons(compare_rows(spec, methods, engine, backend, limit, seed, tie_break,
                                    time_limit, gap))


def compare_rows(spec: Spec, methods: Optional[Iterable[str]] = None, engine="auto",
                 backend: str = "cudd", limit: int = 1000, seed: int = 0,
                 tie_break: Optional[str] = None, time_limit: Optional[float] = None,
                 gap: Optional[float] = None) -> Iterator[Comparison]:
    """``compare`` one row at a time, so that a caller stopped by a time limit keeps the
    rows that finished. A row's seconds count its runs in the environments too."""
    check_tie_break("exact", tie_break)   # a bad value is an error before any work
    eng = _engine(spec, engine, backend)
    for method in comparable(spec) if methods is None else methods:
        start = time.perf_counter()
        try:
            if method == "optimistic" and time_limit is not None:   # never to the BDDs
                solution = eng.solve(method, hand_back=False)
            else:
                solution = solve(spec, method, eng,
                                 tie_break=tie_break if method in TIED_METHODS else None,
                                 time_limit=time_limit, gap=gap)
        except Delegated:
            yield free_space_row(spec, eng, seconds=time.perf_counter() - start, limit=limit,
                                 seed=seed, budget=time_limit)
            continue
        if solution.strategy is None:
            yield Comparison(method, solution, None, 0, spec.world.environment_count, [],
                             None, solution.seconds)
            continue
        yield _row(spec, eng, solution, solution.strategy.choose, limit, seed)


def free_space_row(spec: Spec, engine="auto", backend: str = "cudd", seconds: float = 0.0,
                   limit: int = 1000, seed: int = 0,
                   budget: Optional[float] = None) -> Comparison:
    """The optimistic method's row where its exact evaluation did not finish within a time
    limit (or would need the BDDs, which no limit stops): its plan needs no solve, a robot
    computes it online at any size (``free_space``), so the row has its mean and expected
    cost over samples, and, for its regret, the largest its sampled runs showed (a lower
    bound). ``seconds``: what the try took; its samples take a share of ``budget`` (the
    time limit it had), as a solved row's take of its seconds."""
    eng = _engine(spec, engine, backend)
    solution = Solution(world=spec.world.name, method="optimistic", engine=eng.name,
                        winnable=eng.winnable, seconds=seconds,
                        reason="its regret was not evaluated within the time limit")
    return _row(spec, eng, solution, free_space(spec.world, spec.automaton), limit, seed,
                seconds if budget is None else budget)


def _row(spec: Spec, eng: Solver, solution: Solution, choose, limit: int, seed: int,
         budget: Optional[float] = None) -> Comparison:
    """A row: the solution with its strategy's mean cost and failures (``_costs``), its runs
    in the named environments, and its expected cost estimated where the walk was too large;
    the largest regret of its runs where its regret was not evaluated. Its samples take a
    share of ``budget``, by default the solve's seconds."""
    start = time.perf_counter()
    budget = solution.seconds if budget is None else budget
    costs = _costs(spec, choose, limit, seed, budget,
                   eng if solution.evaluation is None else None)
    world, dfa = spec.world, spec.automaton
    named = [eng.run(solution.strategy, e.values, e.name) if solution.strategy else
             play_in(world, dfa, choose, e.values, e.name, eng.best_response_cost(e.values))
             for e in world.environments]
    if (solution.expected is None or solution.expected.value is None) and \
            expected.applies(world):      # (estimate says why where it cannot)
        solution = replace(solution, expected=expected.estimate(
            world, dfa, choose, SAMPLE_SHARE * budget, seed))
    runs = time.perf_counter() - start
    return Comparison(solution.method, solution, costs.mean, costs.failures,
                      costs.environments, [r.environment for r in named if not r.finished],
                      costs.sample_seed, solution.seconds + runs, runs, costs.regret_seen)


class Costs(NamedTuple):
    mean: Optional[float | int]
    failures: int
    environments: int
    sample_seed: Optional[int]
    regret_seen: Optional[int]


def _costs(spec: Spec, choose, limit: int, seed: int, solve_seconds: float,
           regrets: Optional[Solver] = None) -> Costs:
    """The mean cost where the task is done or stopped as it must, the failures, and the
    largest regret of a run where ``regrets`` gives each run's best response: over every
    play where they are few (``play.every_play``; not for regrets), else over every
    environment where there are at most ``limit``, else over a seeded sample of at most
    ``limit``, cut at ``SAMPLE_SHARE`` of the solve's seconds (after ``MIN_SAMPLE`` runs)."""
    world, dfa = spec.world, spec.automaton
    plays = every_play(world, dfa, choose, PLAYS) if regrets is None else None
    if plays is not None:
        done = [(r.cost, n) for r, n in plays if r.finished]
        count = sum(n for _, n in done)
        return Costs(_mean(sum(c * n for c, n in done), count),
                     sum(n for r, n in plays if not r.finished), world.environment_count,
                     None, None)
    worlds, sample_seed = sample_environments(spec, limit, seed)
    start, runs, seen = time.perf_counter(), [], None
    for w in worlds:
        if sample_seed is not None and len(runs) >= MIN_SAMPLE and \
                time.perf_counter() - start > SAMPLE_SHARE * solve_seconds:
            break
        runs.append(play_in(world, dfa, choose, w, "", None if regrets is None
                            else regrets.best_response_cost(w)))
        if regrets is not None and runs[-1].finished:
            seen = runs[-1].regret if seen is None else max(seen, runs[-1].regret)
    costs = [r.cost for r in runs if r.finished]
    return Costs(_mean(sum(costs), len(costs)), sum(not r.finished for r in runs), len(runs),
                 sample_seed, seen)


def _mean(total: int, count: int) -> Optional[float | int]:
    """total / count to 3 decimals (an integer where it is one), None for no count."""
    if not count:
        return None
    value = round(total / count, 3)
    return int(value) if value == int(value) else value


def simulate(spec: Spec, env: "str | Environment", method: str = "exact", engine="auto",
             backend: str = "cudd", tie_break: Optional[str] = None,
             time_limit: Optional[float] = None, gap: Optional[float] = None,
             solution: Optional[Solution] = None) -> tuple[Solution, Optional[Run]]:
    """Run the method's strategy in ``env``: a named environment, ``witness`` or an
    ``Environment`` (e.g. from ``assigned_environment``); ``time_limit`` and ``gap`` as
    ``solve`` reads them. ``solution`` (a ``solve`` of this spec) is run as it is, without
    solving again: one solve, many worlds."""
    eng = _engine(spec, engine, backend)
    if solution is None:
        solution = solve(spec, method, eng, tie_break=tie_break, time_limit=time_limit, gap=gap)
    elif solution.world != spec.world.name:
        raise SymregError(f"the solution is of the world {solution.world!r}, not of "
                          f"{spec.world.name!r}")
    if solution.strategy is None:
        return solution, None
    actual = _actual(spec, env, solution.evaluation, solution.method)
    return solution, _ended(spec, eng.run(solution.strategy, actual.values, actual.name),
                            actual.values)


def simulate_strategy_file(spec: Spec, env: "str | Environment", path: str, engine="auto",
                           backend: str = "cudd") -> Run:
    """Execute a saved strategy (not the solver) in a named or ad-hoc environment, or in the
    witness of its regret, which an exact evaluation of the file's strategy finds (so that a
    strategy's certificate can be checked where the evaluation fits)."""
    from symreg.strategy import Controller, execute, read
    file = read(path)
    file.check_world(spec.world)
    solver = _engine(spec, engine, backend)
    controller = Controller(file, backend)
    evaluation = solver.evaluate(controller) if wants_witness(spec, env) else None
    actual = _actual(spec, env, evaluation, file.method)
    controller = Controller(file, backend)
    trail, done, cost = execute(controller, spec.world, actual.values)
    best = solver.best_response_cost(actual.values)
    stopped = controller.stop_reason is not None and not done
    return _ended(spec, Run(actual.name, tuple(trail), done, cost, best, stopped=stopped),
                  actual.values)


def _ended(spec: Spec, run: Run, actual: tuple[int, ...]) -> Run:
    """The run, with its world (to draw it, on the map its file carries) and how it ended when
    the task is not done (one verdict for a solved and a saved strategy)."""
    remember_map(spec.world, lambda: embedded_map(spec.path))
    run = replace(run, world=spec.world, actual=actual)
    if run.reached:
        return run
    return replace(run, ending=run_ending(spec.world, spec.automaton, run.path, actual,
                                          run.stopped))

"""The symbolic engine: every method on value-layered BDD sets, never enumerating the arena or
the environments (where ``--engine auto`` runs it: ``pipeline/pick.py``)."""

from __future__ import annotations

import time
from functools import cached_property
from typing import Optional

from symreg.engines.base import Capabilities, Limits, EngineOptions, relation_by_play
from symreg.vocabulary import DEFAULT_TIE_BREAK, Method, TieBreak
from symreg.model import Spec
from symreg.play import run
from symreg.reason import lost_at_once, unwinnable_reason
from symreg.result import Evaluation, Run, Solution, Stats
from symreg.engines.symbolic.arena import SymbolicArena
from symreg.bdd.backend import Backend
from symreg.engines.symbolic.best import best_response
from symreg.bdd.encoding import Encoding
from symreg.engines.symbolic.envelope import envelope, optimistic_distances
from symreg.engines.symbolic.evaluate import evaluate
from symreg.engines.symbolic.layers import Layers, attaining, attractor, extract, value_layers
from symreg.engines.symbolic.paper import algorithm1


class SymbolicStrategy:
    """A positional strategy as a BDD S(x, q, K, x') (``moves``); it stops at accepting vertices."""

    rule = None

    def __init__(self, enc: Encoding, moves):
        self.encoding, self.moves = enc, moves

    def choose(self, v) -> Optional[str]:
        enc = self.encoding
        u = enc.bdd.let(enc.assignment(*v), self.moves)
        if u == enc.bdd.false:
            return None
        return enc.decode_next_region(enc.bdd.pick(u, care_vars=list(enc.layout.xp)))

    def relation(self, enc: Encoding):
        if enc is self.encoding:
            return self.moves
        return relation_by_play(self, enc.world, enc.automaton, enc)


SYNTHESIS = {"exact": "regret layers", "worst-case": "cost layers",
             "optimistic": "cost layers with unknown doors open", "paper": "Algorithm 1"}


class SymbolicEngine:
    name = "symbolic"
    capabilities = Capabilities()

    def __init__(self, spec: Spec, options: EngineOptions = EngineOptions(), *,
                 envelope: bool = True):
        """``envelope``: restrict the regret and cost layers to the vertices an optimal
        strategy may visit (``symbolic.envelope``) where the bounds hold; off, they span the
        whole arena (the tests compare both)."""
        t0 = time.perf_counter()
        self.use_envelope, self.options = envelope, options
        self.spec, self.world, self.dfa = spec, spec.world, spec.automaton
        self.bdd = Backend(options.backend, max_memory=options.max_memory,
                           reorder=options.reorder)
        self.progress = progress = options.progress
        if progress.enabled:
            progress.nodes = self.bdd.node_count
        with self.bdd.guard():
            self.enc = Encoding(self.world, self.dfa, self.bdd)
            self.arena = SymbolicArena(self.enc)
            world, enc = self.world, self.enc
            self.q0 = self.dfa.step(self.dfa.initial, world.labels(world.start))
            self.initial = enc.initial
            t1 = time.perf_counter()
            self.winnable = not lost_at_once(world, self.dfa)
            if self.winnable:
                with progress.phase("winning region: attractor", unit="rounds"):
                    winning = attractor(self.arena, self.arena.terminal,
                                        progress=progress.round)
                self.winnable = (self.initial & ~winning) == self.bdd.false
            t2 = time.perf_counter()
            self.best = None
            if self.winnable:
                self.best = best_response(self.arena, winning, self.start_vertex(), progress)
            t3 = time.perf_counter()
        self.phases = {"encode": t1 - t0, "winning": t2 - t1, "best_response": t3 - t2}

    # ----- terminal payoffs ------------------------------------------------------------------
    def regret_terminal(self):
        """Payoff -B(K) at accepting vertices: Term_c = accepting & not Bset_{-c-1}; 0 at
        hopeless ones (a task where possible: the clairvoyant pays nothing there)."""
        acc, best = self.enc.accepting, self.best
        hopeless = self.arena.terminal & ~acc
        if hopeless == self.bdd.false:
            return (lambda c: acc & ~best.at(-c - 1)), [-b for b in best.values]
        return ((lambda c: (acc & ~best.at(-c - 1)) | (hopeless if c >= 0 else self.bdd.false)),
                sorted({0, *(-b for b in best.values)}))

    def _cost_terminal(self):
        terminal = self.arena.terminal
        return (lambda c: terminal), [0]

    # ----- methods ---------------------------------------------------------------------------
    def solve(self, method: Method, tie_break: Optional[TieBreak] = None,
              limits: Optional[Limits] = None) -> Solution:
        """(``limits`` aside: it solves to the end, ``capabilities.anytime`` is False.)"""
        tie_break = DEFAULT_TIE_BREAK.get(method) if tie_break is None else tie_break
        with self.bdd.guard():
            return self._solve(method, tie_break)

    def alternative(self, solution: Solution) -> Solution:
        return self.solve("worst-case", "worst-case")

    def _solve(self, method: str, tie_break: Optional[str]) -> Solution:
        start = time.perf_counter()
        if not self.winnable:
            return Solution(world=self.world.name, method=method, engine=self.name,
                            tie_break=tie_break, winnable=False, reason=self.unwinnable_reason(),
                            seconds=sum(self.phases.values()), stats=self._stats())
        relation, claimed, extra = self._synthesize(method, tie_break)
        t1 = time.perf_counter()
        strategy = SymbolicStrategy(self.enc, relation)
        evaluation = self.evaluate(strategy)
        t2 = time.perf_counter()
        phases = dict(self.phases, synthesis=t1 - start, evaluation=t2 - t1)
        return Solution(world=self.world.name, method=method, engine=self.name, winnable=True,
                        tie_break=tie_break, evaluation=evaluation, strategy=strategy,
                        claimed_regret=claimed, seconds=sum(phases.values()),
                        stats=self._stats(phases=phases, **extra))

    def _synthesize(self, method: str, tie_break: Optional[str]) -> tuple:
        """(strategy relation, the paper's claimed regret or None, statistics)."""
        layer = self.progress.layer
        phase = self.progress.phase(f"{method} strategy: {SYNTHESIS[method]}",
                                    unit="iterations" if method == "paper" else "layers")
        if method in ("exact", "worst-case"):
            terminal, values = (self.regret_terminal() if method == "exact"
                                else self._cost_terminal())
            # the envelope's bounds are those of a task owed everywhere (docs/design.md)
            bounded = self.use_envelope and not self.world.where_possible
            inside = (envelope(self.arena, self.best, lambda: self.optimistic,
                               regret=method == "exact") if bounded else None)
            with phase:
                if inside is None:
                    moves, within = self.arena.moves, terminal
                else:
                    moves = {w: m & inside for w, m in self.arena.moves.items()}
                    within = lambda c: terminal(c) & inside  # noqa: E731
                layers = value_layers(self.arena, within, values, moves=moves,
                                      stop=self.initial, progress=layer)
            # the worst-case method's value is the worst case: its least worst-case attaining
            # strategy has the same layers and ranks, so it is the canonical one (the explicit
            # engine computes it in full, and the tests compare)
            canonical = tie_break == "none" or tie_break == method == "worst-case"
            relation = (extract(self.arena, layers) if canonical
                        else self._tie_broken(layers, tie_break))
            return relation, None, {"layers": len(layers.values), "envelope": inside is not None}
        if method == "optimistic":
            terminal, values = self._cost_terminal()
            moves = self.arena.optimistic_moves
            with phase:
                layers = value_layers(self.arena, terminal, values, reveal="none", moves=moves,
                                      progress=layer)
            relation = extract(self.arena, layers, reveal="none", moves=moves)
            relation &= self.bdd.exist(list(self.enc.layout.qp), self.arena.every_move)
            return relation, None, {"layers": len(layers.values)}
        if method == "paper":
            with phase:
                result = algorithm1(self.arena, self.initial, progress=self.progress.round)
            return result.relation, result.claimed_regret, {
                "iterations": result.iterations, "converged": result.converged,
                "layers": result.layers}
        raise AssertionError(method)  # checked by solve

    @cached_property
    def optimistic(self) -> Layers:
        """d_opt, for the envelope: computed once, where it is asked for."""
        with self.progress.phase("envelope: distances with unknown doors open"):
            return optimistic_distances(self.arena, self.progress.layer)

    def _tie_broken(self, layers, tie_break: str):
        """Among the strategies that take a move attaining the layers' value at every vertex
        and win, the one least in worst-case ("worst-case": the min-max cost layers over the
        attaining moves) or best-case cost ("best-case": the cooperative cost layers, every
        one of them: a play may leave the best outcome's value for a larger one), extracted
        like any layers (docs/design.md, "Tie-break"; ``explicit.Arena.strategy``)."""
        reveal = "all" if tie_break == "worst-case" else "some"
        moves = attaining(self.arena, layers, self.initial)
        terminal = self.arena.terminal
        with self.progress.phase(f"tie-break: {tie_break} cost layers"):
            costs = value_layers(self.arena, lambda c: terminal, [0], reveal=reveal, moves=moves,
                                 stop=self.initial if reveal == "all" else None,
                                 progress=self.progress.layer)
        return extract(self.arena, costs, reveal=reveal, moves=moves)

    def _stats(self, **extra) -> Stats:
        return Stats(b_method=self.best.method if self.best else None,
                     bdd_nodes=self.bdd.reported_nodes(), backend=self.bdd.name, **extra)

    def table_strategy(self, moves) -> SymbolicStrategy:
        """A strategy given as moves (region index, stage, knowledge tuple, next region index)
        on the vertices it proved, and elsewhere the canonical sure-edge plan (any shortest
        sure-edge plan keeps the bounds U): how a search strategy too large to value vertex by
        vertex is valued on BDDs."""
        enc, bdd = self.enc, self.bdd
        with bdd.guard():
            table = bdd.false
            for x, q, k, t in moves:
                table |= bdd.cube(enc.layout.move(x, q, k, t))
            sure = value_layers(self.arena, lambda c: enc.accepting, [0], reveal="none")
            plan = extract(self.arena, sure, reveal="none")
            return SymbolicStrategy(enc, table | (plan & ~bdd.exist(list(enc.layout.xp), table)))

    def evaluate(self, strategy) -> Evaluation:
        """Any strategy, on BDDs: one of another encoding (or a table, a controller) is
        encoded first, on the vertices it visits from the start."""
        if not isinstance(strategy, SymbolicStrategy) or strategy.encoding is not self.enc:
            with self.bdd.guard():
                strategy = SymbolicStrategy(self.enc, relation_by_play(
                    strategy, self.world, self.dfa, self.enc))
        return evaluate(self, strategy)

    def start_vertex(self):
        """The start region and task stage, whatever the start reveals."""
        return self.enc.region(self.world.start) & self.enc.stage(self.q0)

    # ----- execution in one world ---------------------------------------------------------
    def run(self, strategy: SymbolicStrategy, actual: tuple[int, ...], name: str = "") -> Run:
        return run(self.world, self.dfa, strategy.choose, actual, name,
                   self.best_response_cost(actual))

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        """B of complete knowledge: the best winning strategy's cost in this very world."""
        if self.best is None:
            return None
        k = self.enc.knowledge(actual)
        if (k & self.arena.stopping) != self.bdd.false:
            return 0     # a task where possible, impossible in this world
        return self.best.value_of(k)

    def unwinnable_reason(self) -> str:
        return unwinnable_reason(self.world, self.dfa)

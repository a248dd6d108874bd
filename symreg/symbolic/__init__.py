"""The symbolic engine (the default): every method on value-layered BDD sets, never
enumerating the arena or the environments."""

from __future__ import annotations

import time
from itertools import islice
from typing import Optional

from ..model import CLOSED, Knowledge
from ..parser import Spec
from ..progress import SILENT, Progress
from ..result import Evaluation, Run, Solution, Witness
from .arena import SymbolicArena
from .backend import Backend
from .best import best_response
from .encoding import Encoding
from .layers import Layers, attractor, extract, value_layers
from .paper import algorithm1


class SymbolicStrategy:
    """A positional strategy as a BDD S(x, q, K, x'); it stops at accepting vertices."""

    def __init__(self, enc: Encoding, relation):
        self.enc, self.relation = enc, relation

    def choose(self, v) -> Optional[str]:
        u = self.enc.bdd.let(self.enc.assignment(*v), self.relation)
        if u == self.enc.bdd.false:
            return None
        return self.enc.decode_next_region(self.enc.bdd.pick(u, care_vars=list(self.enc.layout.xp)))


class SymbolicEngine:
    name = "symbolic"

    def __init__(self, spec: Spec, backend: str = "cudd", progress: Progress = SILENT,
                 max_memory: Optional[int] = None):
        t0 = time.perf_counter()
        self.spec, self.world, self.dfa = spec, spec.world, spec.automaton
        self.bdd = Backend(backend, max_memory=max_memory)
        self.progress = progress
        with self.bdd.guard():
            self.enc = Encoding(self.world, self.dfa, self.bdd)
            self.arena = SymbolicArena(self.enc)
            world, enc = self.world, self.enc
            self.q0 = self.dfa.step(self.dfa.initial, world.labels(world.start))
            self.initial = self.bdd.false
            for k in world.reveal(world.no_knowledge, world.start):
                self.initial |= enc.vertex(world.start, self.q0, k)
            t1 = time.perf_counter()
            with progress.phase("winning region"):
                self.winning = attractor(self.arena, enc.accepting)
            self.winnable = (self.initial & ~self.winning) == self.bdd.false
            t2 = time.perf_counter()
            self.best = None
            if self.winnable:
                with progress.phase("best response B(K)"):
                    self.best = best_response(self.arena, self.winning, self.initial)
            t3 = time.perf_counter()
        self.phases = {"encode": t1 - t0, "winning": t2 - t1, "best_response": t3 - t2}

    # ----- terminal payoffs ------------------------------------------------------------------
    def _regret_terminal(self):
        """Payoff -B(K) at accepting vertices: Term_c = accepting & not Bset_{-c-1}."""
        acc, best = self.enc.accepting, self.best
        return (lambda c: acc & ~best.at(-c - 1)), [-b for b in best.values]

    def _cost_terminal(self):
        acc = self.enc.accepting
        return (lambda c: acc), [0]

    # ----- methods ---------------------------------------------------------------------------
    def solve(self, method: str) -> Solution:
        with self.bdd.guard():
            return self._solve(method)

    def _solve(self, method: str) -> Solution:
        start = time.perf_counter()
        if not self.winnable:
            return Solution(self.world.name, method, self.name, False, None, None,
                            reason=self.unwinnable_reason(), seconds=sum(self.phases.values()),
                            stats=self._stats({}))
        with self.progress.phase(f"{method} strategy"):
            relation, claimed, extra = self._synthesize(method)
        t1 = time.perf_counter()
        strategy = SymbolicStrategy(self.enc, relation)
        with self.progress.phase("exact evaluation"):
            evaluation = self.evaluate(strategy)
        t2 = time.perf_counter()
        phases = dict(self.phases, synthesis=t1 - start, evaluation=t2 - t1)
        return Solution(self.world.name, method, self.name, True, evaluation, strategy, claimed,
                        None, sum(phases.values()), self._stats(dict(extra, phases=phases)))

    def _synthesize(self, method: str) -> tuple:
        """(strategy relation, the paper's claimed regret or None, statistics)."""
        layer = self.progress.layer
        if method in ("exact", "worst-case"):
            terminal, values = (self._regret_terminal() if method == "exact"
                                else self._cost_terminal())
            layers = value_layers(self.arena, terminal, values, stop=self.initial, progress=layer)
            return extract(self.arena, layers), None, {"layers": len(layers.values)}
        if method == "optimistic":
            terminal, values = self._cost_terminal()
            moves = self.arena.optimistic_moves
            layers = value_layers(self.arena, terminal, values, reveal="none", moves=moves,
                                  progress=layer)
            relation = extract(self.arena, layers, reveal="none", moves=moves)
            relation &= self.bdd.exist(list(self.enc.layout.qp), self.arena.every_move)
            return relation, None, {"layers": len(layers.values)}
        if method == "paper":
            result = algorithm1(self.arena, self.initial)
            return result.relation, result.claimed_regret, {
                "iterations": result.iterations, "converged": result.converged,
                "layers": result.layers}
        raise ValueError(f"unknown method {method!r}")

    def _stats(self, extra: dict) -> dict:
        stats = {"b_method": self.best.method if self.best else None,
                 "bdd_nodes": self.bdd.peak_nodes(), "backend": self.bdd.name}
        stats.update(extra)
        if "phases" in stats:
            stats["phases"] = {k: round(v, 4) for k, v in stats["phases"].items()}
        return stats

    # ----- exact evaluation of a positional strategy -------------------------------------------
    def evaluate(self, strategy: SymbolicStrategy) -> Evaluation:
        """Regret, worst- and best-case cost of a strategy: the games where the agent has no
        choice, on the vertices the strategy visits (their values only depend on each other)."""
        visited = self.arena.reachable(self.initial, strategy.relation)
        moves = {w: m & strategy.relation & visited for w, m in self.arena.moves.items()}
        terminal, values = self._regret_terminal()
        regret = value_layers(self.arena, lambda c: terminal(c) & visited, values, moves=moves,
                              stop=self.initial)
        if (self.initial & ~regret.final) != self.bdd.false:
            return Evaluation(False, None, None, None, None, self._failure(strategy, regret.final))
        accepting = self.enc.accepting & visited
        worst = value_layers(self.arena, lambda c: accepting, [0], moves=moves, stop=self.initial)
        best = value_layers(self.arena, lambda c: accepting, [0], reveal="some", moves=moves,
                            stop=self.initial)
        best_case = min(best.value_of(self.enc.knowledge(k) & self._start_vertex())
                        for k in self._initial_knowledges())
        return Evaluation(True, regret.values[-1], worst.values[-1], best_case,
                          self._witness(strategy, regret))

    def _start_vertex(self):
        return self.enc.region(self.world.start) & self.enc.stage(self.q0)

    def _initial_knowledges(self) -> list[Knowledge]:
        return list(self.world.reveal(self.world.no_knowledge, self.world.start))

    def _value(self, layers: Layers, x: str, q: int, k: Knowledge):
        return layers.value_of(self.enc.vertex(x, q, k))

    def _witness(self, strategy: SymbolicStrategy, regret: Layers) -> Witness:
        """A play attaining the regret: the environment keeps the value at each reveal."""
        world = self.world
        v = max(((world.start, self.q0, k) for k in self._initial_knowledges()),
                key=lambda u: self._value(regret, *u))
        path, cost = [v[0]], 0
        while v[1] not in self.dfa.accepting:
            target = strategy.choose(v)
            edge = next(e for e in world.out_edges[v[0]] if e.target == target)
            q2 = self.dfa.step(v[1], world.labels(target))
            v = max(((target, q2, k) for k in world.reveal(v[2], target)),
                    key=lambda u: self._value(regret, *u))
            path.append(target)
            cost += edge.cost
        b = self.best.value_of(self.enc.knowledge(v[2]))
        environment = self._completion(v[2])
        return Witness(world.describe(environment), tuple(path), cost, b)

    def _completion(self, k: Knowledge) -> tuple[int, ...]:
        """A world compatible with k attaining B(k): for door worlds T_opt(k) (Fact 3), else
        the first world compatible with k whose best response costs B(k)."""
        world = self.world
        b = self.best.value_of(self.enc.knowledge(k))
        candidates = ([tuple(v if v is not None else len(f.domain) - 1
                             for f, v in zip(world.facts, k))]
                      if self.best.method == "fact3" else
                      (t for t in world.all_environments()
                       if all(a is None or a == c for a, c in zip(k, t))))
        for t in candidates:
            if self.best.value_of(self.enc.knowledge(t)) == b:
                return t
        raise AssertionError("B(k) is attained by a compatible world")

    def _failure(self, strategy: SymbolicStrategy, safe) -> str:
        """Follow the strategy where the environment keeps it outside the set where it surely
        succeeds, until it stops or repeats a vertex."""
        world = self.world
        v = next((world.start, self.q0, k) for k in self._initial_knowledges()
                 if (self.enc.vertex(world.start, self.q0, k) & ~safe) != self.bdd.false)
        seen, path = {v}, [v[0]]
        while True:
            target = strategy.choose(v)
            if target is None:
                where = self._where(v[2])
                return f"the strategy stops in {v[0]} before the task is done ({where})"
            q2 = self.dfa.step(v[1], world.labels(target))
            v = next((target, q2, k) for k in world.reveal(v[2], target)
                     if (self.enc.vertex(target, q2, k) & ~safe) != self.bdd.false)
            path.append(target)
            if v in seen:
                return f"the strategy loops: {' '.join(path)} ({self._where(v[2])})"
            seen.add(v)

    def _where(self, k: Knowledge) -> str:
        facts = ", ".join(f"{a} {b}" for a, b in self.world.describe(k).items())
        return f"when {facts}" if facts else "with nothing revealed"

    # ----- execution in one world ---------------------------------------------------------
    def run(self, strategy: SymbolicStrategy, actual: tuple[int, ...], name: str = "") -> Run:
        world = self.world
        k = next(world.reveal_in(world.no_knowledge, world.start, actual))
        v = (world.start, self.q0, k)
        path, cost, seen = [world.start], 0, {v}
        while v[1] not in self.dfa.accepting:
            target = strategy.choose(v)
            edge = next((e for e in world.out_edges[v[0]] if e.target == target
                         and world.exists(e, v[2])), None)
            if edge is None:
                break
            v = (target, self.dfa.step(v[1], world.labels(target)),
                 next(world.reveal_in(v[2], target, actual)))
            path.append(target)
            cost += edge.cost
            if v in seen:
                break
            seen.add(v)
        return Run(name, tuple(path), v[1] in self.dfa.accepting, cost,
                   self.best_response_cost(actual))

    def best_response_cost(self, actual: tuple[int, ...]) -> Optional[int]:
        """B of complete knowledge: the best winning strategy's cost in this very world."""
        if self.best is None:
            return None
        return self.best.value_of(self.enc.knowledge(actual))

    def unwinnable_reason(self) -> str:
        """An environment where the task cannot be done at all (all doors closed, first), else
        how the environment defeats the start."""
        world = self.world
        closed = tuple(CLOSED if f.kind == "door" else 0 for f in world.facts)
        reach = value_layers(self.arena, lambda c: self.enc.accepting, [0], reveal="none")
        for actual in [closed, *islice(world.all_environments(), 256)]:
            point = self._start_vertex() & self.enc.knowledge(actual)
            if (point & reach.final) == self.bdd.false:
                where = ", ".join(f"{a} {b}" for a, b in world.describe(actual).items())
                return ("the task cannot be done at all in the environment where "
                        f"{where or 'nothing is hidden'}")
        return ("the environment can defeat every strategy from the start: some world keeps "
                "every first move outside the winning region")

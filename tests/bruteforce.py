"""A brute-force regret oracle, straight from the paper's eq. (6), for tiny worlds.

It does not use ``symreg.engines.explicit`` (no arena, no best-response tables, no positional-strategy
argument): only the world model (facts, which regions reveal them, which edges they gate), the
task automaton's ``step`` and the list of every actual environment.

Formulation. An *information state* is (x, q, B): the robot in region x, the automaton in state
q, and B the set of environments still consistent with everything the robot has observed (the
values of the facts revealed at the regions it visited). Every environment in B has the same
passages out of x (rule A3), so the robot's choices at (x, q, B) are those passages (and `stop`
when q accepts); moving to x' splits B into the classes that agree on the facts revealed at x'.
A history-dependent strategy is a finite tree over information states whose root is the start's
class and whose leaves stop; one branch per environment class. For such a tree the objectives
decompose over the branches:

    regret(tree)          = max over T of [cost_T(tree) - opt(T)]                   (eq. 6)
    worst-case(tree)      = max over T of cost_T(tree)
    cost in one world T   = cost_T(tree), the tree being winning in every world

so the optimum over all trees of depth at most k is the k-th Jacobi iterate of the min-max
Bellman operator started from +inf (min over the choices, max over the classes, each class
getting its own subtree, which is what makes it history-dependent). The iterates only decrease,
values are integers bounded below, so the iteration reaches a fixpoint, after which every further
iterate is equal: the fixpoint is the optimum over all finite trees, i.e. over all strategies
that win in every world (each of the finitely many worlds has a finite play). Zero-cost cycles
need no special care: a depth-indexed iterate never loops.

``opt(T)``, the cost in hindsight, is computed the same way with the constraint of eq. (6): the
best response must itself win in every world, so at every node all the other classes must be
winnable too (their subtrees are independent of T's branch).

A task where possible: an environment is *possible* when some path does the task in it (the
map known); an information state is *hopeless* when none of its environments is. There the
tree must stop (a leaf, its cost counted), and opt(T) = 0 for every impossible T.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

from symreg.automaton import TaskAutomaton
from symreg.model import World

INF = float("inf")
State = tuple[str, int, frozenset[int]]  # (region, automaton state, indices of the consistent environments)


@dataclass(frozen=True)
class Play:
    """One strategy in one environment: the path, its cost, or why it fails."""

    path: tuple[str, ...]
    cost: Optional[int]          # None when the strategy fails in this environment
    failure: Optional[str] = None


@dataclass(frozen=True)
class Verdict:
    """A strategy judged over every environment by simulation."""

    winning: bool
    regret: Optional[int]
    worst_case_cost: Optional[int]
    best_case_cost: Optional[int]
    plays: tuple[Play, ...]      # one per environment, in ``BruteForce.environments`` order


class BruteForce:
    def __init__(self, world: World, automaton: TaskAutomaton, max_states: int = 200_000):
        self.world, self.automaton = world, automaton
        self.environments: list[tuple[int, ...]] = list(world.all_environments())
        self.index = {t: i for i, t in enumerate(self.environments)}
        q0 = automaton.step(automaton.initial, world.labels(world.start))
        everything = frozenset(range(len(self.environments)))
        self.roots: tuple[State, ...] = tuple(
            (world.start, q0, b) for b in self._split(everything, world.start))
        self.possible = ([c < INF for c in self._best_responses(False, roots=self.roots)]
                         if world.where_possible else None)
        # the reachable information states and their choices: (target, cost, child classes)
        self.choices: dict[State, tuple[tuple[str, int, tuple[State, ...]], ...]] = {}
        todo = list(self.roots)
        while todo:
            s = todo.pop()
            if s in self.choices:
                continue
            if len(self.choices) >= max_states:
                raise ValueError("too many information states for the brute force")
            self.choices[s] = self._choices(s)
            todo.extend(c for _, _, cs in self.choices[s] for c in cs)
        self._worst = self._iterate(lambda s: 0)
        self.winning_states = frozenset(s for s, v in self._worst.items() if v < INF)
        self.winnable = all(r in self.winning_states for r in self.roots)
        self._opt: Optional[list[float]] = None
        self._regret: Optional[float] = None

    # ----- the information-state graph ------------------------------------------------------
    def _split(self, b: frozenset[int], region: str) -> list[frozenset[int]]:
        """The classes of ``b`` that the facts revealed at ``region`` tell apart."""
        seen = self.world.revealed_at[region]
        classes: dict[tuple[int, ...], set[int]] = {}
        for t in sorted(b):
            classes.setdefault(tuple(self.environments[t][i] for i in seen), set()).add(t)
        return [frozenset(c) for _, c in sorted(classes.items())]

    def _choices(self, s: State):
        x, q, b = s
        world, out = self.world, []
        if self.hopeless(s):
            return ()
        for e in world.out_edges[x]:
            exists = {world.exists(e, self.environments[t]) for t in b}
            assert len(exists) == 1, "rule A3: the consistent worlds disagree on a passage"
            if exists.pop():
                q2 = self.automaton.step(q, world.labels(e.target))
                out.append((e.target, e.cost,
                            tuple((e.target, q2, c) for c in self._split(b, e.target))))
        return tuple(out)

    def accepting(self, s: State) -> bool:
        return s[1] in self.automaton.accepting

    def hopeless(self, s: State) -> bool:
        return self.possible is not None and not any(self.possible[t] for t in s[2])

    def terminal(self, s: State) -> bool:
        return self.accepting(s) or self.hopeless(s)

    # ----- optima by value iteration over trees of growing depth ------------------------------
    def _iterate(self, stop: Callable[[State], float]) -> dict[State, float]:
        """min over finite strategy trees of max over their branches; ``stop`` pays at a leaf.

        Continuing after acceptance is allowed (a general strategy may do it); it never helps,
        as costs are non-negative and acceptance is absorbing.
        """
        value = {s: INF for s in self.choices}
        while True:
            new = {}
            for s, choices in self.choices.items():
                best = stop(s) if self.terminal(s) else INF
                for _, w, children in choices:
                    best = min(best, w + max(value[c] for c in children))
                new[s] = best
            if new == value:
                return value
            value = new

    @property
    def min_max_cost(self) -> Optional[int]:
        """min over winning strategies of max over worlds of the cost (None: no winning one)."""
        return int(max(self._worst[r] for r in self.roots)) if self.winnable else None

    @property
    def opt(self) -> Optional[list[int]]:
        """opt(T) for every environment T: least cost in T of a strategy winning in every world."""
        if not self.winnable:
            return None
        if self._opt is None:
            self._opt = self._best_responses(restricted=True)
            if self.possible is not None:
                self._opt = [o if p else 0 for o, p in zip(self._opt, self.possible)]
        return [int(v) for v in self._opt]

    def unrestricted_opt(self) -> list[float]:
        """The least cost in each world T of any path doing the task there (no guarantee
        elsewhere): what opt(T) would be without eq. (6)'s Stra_phi; inf when T has none."""
        return self._best_responses(restricted=False)

    def _best_responses(self, restricted: bool, roots=None) -> list[float]:
        # value[s][t]: least cost in world t (t in s's class) of a tree winning for all of s's
        # class (restricted), or of any path in t (not restricted: over every information
        # state from ``roots``, stops where hopeless or not)
        states = self.choices if roots is None else self._every_state(roots)
        value = {s: {t: INF for t in s[2]} for s in states}
        while True:
            new = {}
            for s, choices in states.items():
                row = {t: (0 if self.accepting(s) else INF) for t in s[2]}
                for _, w, children in choices:
                    if restricted and not all(c in self.winning_states for c in children):
                        continue  # the best response must win in every world
                    for c in children:
                        for t in c[2]:
                            row[t] = min(row[t], w + value[c][t])
                new[s] = row
            if new == value:
                break
            value = new
        root_of = {t: r for r in (self.roots if roots is None else roots) for t in r[2]}
        return [value[root_of[t]][t] for t in range(len(self.environments))]

    def _every_state(self, roots) -> dict:
        """Every information state from ``roots``, with its choices, none cut short."""
        states: dict = {}
        todo = list(roots)
        while todo:
            s = todo.pop()
            if s not in states:
                x, q, b = s
                world, some = self.world, self.environments[min(b)]   # (rule A3)
                states[s] = tuple(
                    (e.target, e.cost, tuple((e.target, self.automaton.step(q, world.labels(
                        e.target)), c) for c in self._split(b, e.target)))
                    for e in world.out_edges[x] if world.exists(e, some))
                todo.extend(c for _, _, cs in states[s] for c in cs)
        return states

    @property
    def regret(self) -> Optional[int]:
        """min over all winning history-dependent strategies of eq. (6); None if none wins."""
        if not self.winnable:
            return None
        if self._regret is None:
            self._regret = self.regret_against(self.opt)
        return int(self._regret)

    def regret_against(self, opt: list[float]) -> float:
        """min over winning strategies of max over T of [cost_T - opt[T]], for any baseline."""
        value = self._iterate(lambda s: max(-opt[t] for t in s[2]))
        return max(value[r] for r in self.roots)

    # ----- judging a given strategy by simulating it in every world -------------------------
    def play(self, choose: Callable, actual: tuple[int, ...]) -> Play:
        """Run a positional strategy ``choose((x, q, K)) -> region | None`` in one world.

        K is built here: the actual value of every fact revealed at a region visited so far,
        None for the others. The robot stops at the first accepting automaton state.
        """
        world = self.world
        known: set[int] = set(world.revealed_at[world.start])
        x = world.start
        q = self.automaton.step(self.automaton.initial, world.labels(x))
        path, cost, seen = [x], 0, set()
        while q not in self.automaton.accepting:
            consistent = frozenset(t for t, env in enumerate(self.environments)
                                   if all(env[i] == actual[i] for i in known))
            if self.hopeless((x, q, consistent)):
                return Play(tuple(path), cost)          # stops, as it must
            k = tuple(actual[i] if i in known else None for i in range(len(world.facts)))
            if (x, q, k) in seen:
                return Play(tuple(path), None, f"loops at {x}")
            seen.add((x, q, k))
            target = choose((x, q, k))
            if target is None:
                return Play(tuple(path), None, f"stops at {x} before the task is done")
            edge = next((e for e in world.out_edges[x]
                         if e.target == target and world.exists(e, actual)), None)
            if edge is None:
                return Play(tuple(path), None, f"moves {x} -> {target}, which is not passable")
            x, cost = target, cost + edge.cost
            q = self.automaton.step(q, world.labels(x))
            known.update(world.revealed_at[x])
            path.append(x)
        return Play(tuple(path), cost)

    def judge(self, choose: Callable) -> Verdict:
        """Regret (eq. 6), worst- and best-case cost of a strategy, by simulation in every world."""
        plays = tuple(self.play(choose, t) for t in self.environments)
        if any(p.cost is None for p in plays) or not self.winnable:
            return Verdict(False, None, None, None, plays)
        opt = self.opt
        costs = [p.cost for p in plays]
        return Verdict(True, max(c - o for c, o in zip(costs, opt)), max(costs), min(costs), plays)

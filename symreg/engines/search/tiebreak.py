"""The tie-break among the strategies that attain the value at every vertex, by search.

The set S* and the two orders are defined in ``docs/design.md`` ("Tie-break"). Here, over the
vertices S* can reach from the start, by leaps as in the game (``Arena.leaps``: a strategy of
S* takes a shortest path to where it next learns something), or by single moves where a sure
plan exists (the game's bounds there settle single moves at once, and leaps would only add far
alternatives to score): the exact value V(v) from the game's memo of proven bounds (mostly one
test just below the proven upper bound), the attaining leaps by one null-window test per
outcome (V(u) <= V(v) - w), asked only of leaps whose bound could still beat the best score
found, and the tie-break's score by a depth-first recursion over attaining leaps only:

- worst case: W(v) = min over attaining leaps of w + max W(outcomes); no strategy's worst case
  is below d_pess in a door world (the world closing every unknown door), nor below d_opt,
  which prunes leaps;
- best case: C(v) = min over attaining leaps of w + min C(outcomes), pruned by d_opt.

In the cost game (the worst-case method) W = V, so every attaining leap scores V: the recursion
takes the first attaining leap with the smallest first region and scores only its outcomes.

Remaining ties go to the smallest first region, as in the other engines. With every edge cost
positive an attaining single move lowers V, and a leap that does not end the play refines K,
so the recursion cannot revisit a vertex; worlds with zero-cost edges go to the symbolic
engine. The work grows with the part of the arena where many leaps attain the value; past a
budget of vertices the engine says it did not break ties.
"""

from __future__ import annotations

from typing import Literal

from symreg.engines.search.arena import Key
from symreg.engines.search.game import Game, OverBudget
from symreg.engines.search.rows import INF

Order = Literal["worst-case", "best-case"]


class TieBreak:
    def __init__(self, game: Game, order: Order, budget: int):
        self.game, self.dist, self.best = game, game.dist, game.arena.best
        self.graph, self.monotone = game.arena.graph, game.arena.atoms.monotone
        self.worst = order == "worst-case"
        self.left = budget
        self.value: dict[Key, float] = {}
        self.score: dict[Key, float] = {}
        self.choice: dict[Key, int] = {}

    def choose(self, key: Key) -> int:
        """The tie-broken move where the recursion chose one, else the game's."""
        t = self.choice.get(key)
        return self.game.choose(key) if t is None else t

    def solve(self, roots: list[Key]) -> float:
        """The tie-break's score at the start: the max over ``roots`` (worst case) or the min
        (best case); raises OverBudget."""
        scores = [self._score(v) for v in roots]
        return max(scores) if self.worst else min(scores)

    def _exact(self, key: Key) -> float:
        """V(key). Here the proven upper bound is mostly the value (the parent's attaining
        test proved it): one test below it, and the threshold walk (``Game.value``) only where
        that succeeds (docs/bench/decisions.md, "The tie-break's exact values")."""
        v = self.value.get(key)
        if v is None:
            lo, hi = self.game.bounds(key)
            if lo < hi < INF and self.game.test(key, hi - 1)[0] > hi - 1:
                lo = hi
            v = self.value[key] = hi if lo == hi else self.game.value([key])
        return v

    def _bound(self, key: Key, outs: list[Key]) -> float:
        """No strategy's score after a move from ``key`` to ``outs`` is below this. In a door
        world it comes from the outcomes with every new door open (key's atoms known false:
        d_opt) or every one closed (key's atoms known true: d_pess), so the recursion asks no
        new distances for moves it never takes. Where possible a hopeless outcome ends at no
        further cost: for the best case the outcome closing every new door is the first to be
        hopeless, and for the worst case d_pess counts only where it is finite (the world
        closing every unknown door allows the task). With patterns, key's own d_opt: every
        outcome's is at least that, and a row per outcome cost more than the leaps it pruned
        (docs/bench/decisions.md, "The tie-break's bounds without new rows")."""
        d, s, (_, known, opened) = self.dist, outs[0][0], key
        closed = known & ~opened
        if not self.monotone:
            return d.optimistic(closed, s)
        if not self.best.where_possible:
            return d.pessimistic(opened, s) if self.worst else d.optimistic(closed, s)
        if self.worst:
            sure = d.pessimistic(opened, s)
            return max(d.optimistic(closed, s), sure if sure < INF else 0)
        return 0 if self.best.hopeless(outs[0][1] & ~opened) else d.optimistic(closed, s)

    def _score(self, key: Key) -> float:
        score = self.score.get(key)
        if score is not None:
            return score
        if key[0] % self.graph.nq in self.graph.accepting or self.best.hopeless(key[1] & ~key[2]):
            self.score[key] = 0
            return 0
        self.left -= 1
        if self.left < 0:
            raise OverBudget
        value, game = self._exact(key), self.game
        arena, nq = game.arena, self.graph.nq
        leaps = []
        for w, path, new in (arena.moves(key) if self._planned(key) else arena.leaps(key)):
            outs = arena.outcomes(key, path[-1], new)
            leaps.append((w + self._bound(key, outs), path[0] // nq, w, path, outs))
        leaps.sort(key=lambda m: m[:2])
        tied = self.worst and game.cost_game    # W = V: every attaining leap scores V
        best, first, choice = INF, -1, None
        for bound, t, w, path, outs in leaps:
            if bound > best or (bound == best and t > first):
                break
            if tied and 0 <= first <= t:
                continue        # it could only tie with the leap chosen
            if not all(game.test(u, value - w)[0] <= value - w for u in outs):
                continue        # does not attain the value (tested only where it could win)
            score = value if tied else self._leap(w, outs, best, t < first)
            if score < best or (score == best and t < first):
                best, first, choice, chosen = score, t, path, outs
        if tied and choice is not None:
            for u in chosen:        # the leap's outcomes get their choices
                self._score(u)
        self.score[key] = best
        if choice is not None:
            self._choose(key, choice)
        return best

    def _leap(self, w: float, outs: list[Key], best: float, wins_tie: bool) -> float:
        """A leap's score, w + the pick over its outcomes'; for the worst case INF as soon as
        the outcomes scored so far rule it out (its score would be above ``best``, or equal
        without winning the tie): the rest need no score, as in alpha-beta."""
        if not self.worst:
            return w + min(self._score(u) for u in outs)
        worst = -INF
        for u in outs:
            worst = max(worst, self._score(u))
            if w + worst > best or w + worst == best and not wins_tie:
                return INF
        return w + worst

    def _planned(self, key: Key) -> bool:
        """Whether a sure plan exists at key: there the game's bounds near the plan settle
        single moves at once, and leaps would add far alternatives to score."""
        return self.dist.pessimistic(key[2], key[0]) < INF

    def _choose(self, key: Key, path: list[int]) -> None:
        """The chosen leap's first step at key, and its next step at each state on its path
        (the same K) that has none yet. Another leap chosen through such a state is as good
        from there: both attain the value and least score at their start, a shortest path on,
        so the state's least score is what remains of either."""
        _, known, opened = key
        self.choice[key] = path[0] // self.graph.nq
        for s, nxt in zip(path, path[1:]):
            self.choice.setdefault((s, known, opened), nxt // self.graph.nq)

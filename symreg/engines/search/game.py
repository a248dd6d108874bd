"""The regret game on knowledge vertices, solved by null-window tests with memoised bounds.

A vertex is a key ``(s, known, opened)`` (``arena.py``). Its value V is the min-max cost-to-go
with a terminal payoff: -B(K) for the regret game, 0 for the cost game of the worst-case
planner. Each vertex keeps a proven interval lo <= V <= hi, first [d_opt - B, d_pess - B].
``test(v, b)`` decides V(v) <= b and is fail-soft: a result r <= b proves V(v) <= r (the move
that proves it is remembered), r > b proves V(v) >= r. The root's threshold walks up from its
lower bound until a test succeeds (MTD(f), from below), galloping and then bisecting once the
walk is long (``value``); where the proven bounds meet is the value.

Cycles. With positive costs a revisit has a smaller threshold, so the recursion ends. A
zero-cost cycle is cut: the revisited vertex fails. Such a failure depends on the path, so it
is returned but never memoised; it is still sound at the root, because an optimal positional
strategy exists whose plays never repeat a vertex (along its plays the value, then the rank in
its layer's zero-cost attractor, strictly decreases), and the search over repetition-free
strategy trees finds it. Proven upper bounds never depend on the path.
"""

from __future__ import annotations

from typing import Callable, Literal, Optional

from symreg.engines.search.arena import Arena, Key
from symreg.engines.search.interval import Interval
from symreg.engines.search.rows import INF

Payoff = Literal["regret", "cost"]
CHECK_EVERY = 1 << 10   # tests between checkpoints (memory limit, progress)
STOP_EVERY = 1 << 3     # tests between looks at an anytime search's clock and memory (a
#                         test's bounds may take a megabyte at 20 CTP nodes; a look, 2 us)
WALK = 32
"""Thresholds walked up one proven step at a time before the walk gallops and bisects."""


class OverBudget(Exception):
    """A bounded piece of work (tests, or an evaluation's vertices) ran past its budget."""


class Stopped(Exception):
    """An anytime search stopped inside a test: ``reason`` (the time limit, the test budget).
    Nothing a stopped test was proving is memoised, so every bound kept is proven."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


ANYTIME_WALK = 4
"""Thresholds an anytime search walks up from below before, where no root has a proven upper
bound yet, it tests the ``ceiling`` once (an incumbent); then it walks on from below."""


class Game(Interval):
    """The regret (or cost) game solved by null-window tests over the proven intervals."""

    def __init__(self, arena: Arena, payoff: Payoff, checkpoint: Callable[[], None],
                 budget: Optional[int] = None):
        super().__init__(arena, payoff == "cost")
        self.move: dict[Key, int] = {}     # the move proving ``hi``, where it beats the plan
        self.path: dict[Key, float] = {}   # the vertices being tested, with their thresholds
        self.checkpoint, self.budget = checkpoint, budget
        self.tests = 0
        self.stop: Optional[Callable[[], Optional[str]]] = None   # anytime: why to stop now
        self.test_limit: Optional[int] = None                      # anytime: tests at most
        self.stopped: Optional[str] = None                          # why the walk stopped

    # ----- the search --------------------------------------------------------------------
    def value(self, roots: list[Key], progress=None, gap: Optional[float] = None) -> float:
        """max over ``roots`` of V, with every root's proving moves remembered. The threshold
        walks up from the lower bound while its steps are few; a long walk (the regret far
        above L, as where no passage is sure) gallops, then bisects between the proven bounds
        (docs/bench/decisions.md, "Thresholds that gallop"). An anytime search (``stop``,
        ``test_limit`` or ``gap`` set) only walks up from below: a refuted threshold raises L
        cheaply, while a test far above the value must prove a whole strategy against loose
        bounds and rarely ends in time ("An anytime search walks from below"). Its upper bound
        is the roots' proven one (finite at once with the exploration rule's bounds; where it
        is not, the ``ceiling`` is tested once after a few steps, for an incumbent). It may end
        early with the proven lower bound, ``stopped`` saying why (``root_upper`` is then what
        the remembered moves prove)."""
        anytime = self.stop is not None or self.test_limit is not None or gap is not None
        lo = max(self.lower(v) for v in roots)
        hi = self.root_upper(roots) if anytime else INF  # (the rule's bound: an incumbent)
        walked, step = 0, 1
        while lo < hi:
            if anytime and self._close_enough(roots, lo, min(hi, self.root_upper(roots)), gap):
                break
            if anytime:
                b = self.ceiling() if walked == ANYTIME_WALK and \
                    self.root_upper(roots) == INF else lo
            elif walked < WALK:
                b = lo
            elif hi == INF:
                b, step = lo + step, 2 * step
            else:
                b = (lo + hi) // 2
            try:
                failed = self._test_roots(roots, b)
            except Stopped as stopped:
                self.stopped = stopped.reason
                break
            if failed is None:              # every root within b: its proof is remembered
                hi = max(self.hi[v] for v in roots)
                if progress:
                    progress(hi=hi)
            else:
                lo = failed
                if progress:
                    progress(lo=lo)
            walked += 1
        return lo

    def _close_enough(self, roots: list[Key], lo: float, upper: float,
                      gap: Optional[float]) -> bool:
        """Whether an anytime search may stop at ``lo``: its time is up, or the best proven
        regret U is within ``gap`` of it, (U - lo) / U <= gap."""
        reason = self.stop() if self.stop is not None else None
        if reason:
            self.stopped = reason
            return True
        if gap is not None and upper < INF and upper - lo <= gap * upper:
            self.stopped = "gap"
            return True
        return False

    def ceiling(self) -> float:
        """A threshold above the value of every winning vertex: an optimal strategy's plays
        repeat no vertex, and knowledge grows at most once per atom, so a play makes at most
        states x (atoms + 1) steps, none dearer than the dearest passage."""
        g = self.arena.graph
        dearest = max((w for out in g.out for _, w, _ in out), default=0)
        return dearest * g.states * (self.arena.atoms.all.bit_count() + 1) + 1

    def root_upper(self, roots: list[Key]) -> float:
        """The proven upper bound at the roots: the regret of ``choose``'s strategy is at
        most this (every remembered move was proven, and bounds only fall)."""
        return max(self.upper(v) for v in roots)

    def _test_roots(self, roots: list[Key], b: float) -> Optional[float]:
        """None if V <= b at every root, else the proven lower bound r > b of one that fails."""
        for v in sorted(roots, key=lambda u: -self.lower(u)):
            r, _ = self.test(v, b)
            if r > b:
                return r
        return None

    def test(self, key: Key, b: float) -> tuple[float, bool]:
        """(r, clean): fail-soft answer to V(key) <= b; ``clean`` when no cycle cut decided it.
        A proven upper bound that answers it first: it needs no distance (the tie-break asks
        again of vertices the search proved)."""
        hi = self.hi.get(key)
        if hi is not None and hi <= b:
            return hi, True
        lo = self.lower(key)
        if lo > b:
            return lo, True
        hi = self.upper(key)
        if hi <= b:
            return hi, True
        lo = self.lo[key]               # (INF if U found the vertex losing)
        if lo > b:
            return lo, True
        if self.probe and self.probed.get(key, 0) >= 0:
            lo = self.lo[key] = max(lo, self._closing(key, b))
            if lo > b:
                return lo, True
        outer = self.path.get(key)
        if outer is not None and outer <= b:    # back on a zero-cost cycle
            return b + 1, False
        self.tests += 1
        if self.test_limit is not None and self.tests > self.test_limit:
            raise Stopped("test budget")
        if self.tests % CHECK_EVERY == 0:
            self.checkpoint()
        if self.stop is not None and self.tests % STOP_EVERY == 0:
            reason = self.stop()
            if reason:
                raise Stopped(reason)
        if self.budget is not None and self.tests > self.budget:
            raise OverBudget
        self.path[key] = b
        try:
            return self._expand(key, b)
        finally:
            if outer is None:
                del self.path[key]
            else:
                self.path[key] = outer

    def _expand(self, key: Key, b: float) -> tuple[float, bool]:
        """Tries the leaps from key in the order of a bound that needs no new distance row:
        L where its end with everything newly seen open (K's closed atoms) was memoised, else
        d_opt - B at its end under K. The outcomes' own bounds, asked only of a leap that is
        tried, mostly need new rows."""
        _, known, opened = key
        closed, lo, monotone = known & ~opened, self.lo.get, self.arena.atoms.monotone
        ordered = []
        for w, path, new in self.arena.leaps(key):
            memo = lo((path[-1], known | new, opened | new)) if monotone else None
            ordered.append((w + (self.refined(closed, path[-1]) if memo is None else memo),
                            path, w, new))
        ordered.sort(key=lambda m: m[:2])
        failed, clean = INF, True
        for first, path, w, new in ordered:
            if first > b:
                failed = min(failed, first)
                continue
            outs = sorted(((self.lower(u), u) for u in self.arena.outcomes(key, path[-1], new)),
                          reverse=True)
            if w + outs[0][0] > b:
                failed = min(failed, w + outs[0][0])
                continue
            worst, refuted = -INF, None
            for _, u in outs:
                r, c = self.test(u, b - w)
                if r > b - w:
                    refuted = (w + r, c)
                    break
                worst = max(worst, r)
            if refuted is None:
                self._remember(key, path, w + worst)
                return w + worst, True
            failed = min(failed, refuted[0])
            clean = clean and refuted[1]
        if clean and failed > self.lo[key]:
            self.lo[key] = failed
        return failed, clean

    def _remember(self, key: Key, path: list[int], val: float) -> None:
        """A proven leap: the bound and first step at key, and at each state on its path (same
        K) what remains of it, where that beats what it has. A state's remembered bound is at
        least its step's cost plus the next state's, and bounds only fall, so the remembered
        steps lead to the leap's end or to a better one, never round a loop."""
        s, known, opened = key
        nq, out = self.arena.graph.nq, self.arena.graph.out
        for nxt in path:
            if val < self.upper(key):   # (a revisit on a cycle may have lowered it)
                self.hi[key], self.move[key] = val, nxt // nq
            elif key[0] != s:
                break
            t = nxt // nq
            val -= next(w for u, w, _ in out[key[0] // nq] if u == t)
            key = (nxt, known, opened)

    # ----- the strategy ------------------------------------------------------------------
    def table(self, roots: list[Key]) -> dict[Key, int]:
        """The remembered moves the strategy follows from ``roots`` until a vertex has none:
        with the exploration rule elsewhere, a strategy no worse than every bound proven
        (a remembered bound is at most the rule's; docs/design.md, "The exploration rule")."""
        table: dict[Key, int] = {}
        todo = list(roots)
        while todo:
            key = todo.pop()
            t = self.move.get(key)
            if t is None or key in table:
                continue
            table[key] = t
            todo.extend(self.arena.after(key, t))
        return table

    def choose(self, key: Key, moves: Optional[dict] = None) -> int:
        """The remembered move (in ``moves``, a copy of ``move`` taken earlier, if given), else
        the exploration rule's where an anytime search bounds by it, else the first step of the
        sure-edge plan (-1: stop)."""
        t = (self.move if moves is None else moves).get(key)
        if t is not None:
            return t
        s, known, opened = key
        if self.explore is not None:
            return self.explore.choose(*divmod(s, self.arena.graph.nq), known, opened)
        if s % self.arena.graph.nq in self.arena.graph.accepting:
            return -1
        return self.dist.plan(opened, s)

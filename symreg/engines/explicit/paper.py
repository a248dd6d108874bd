"""The paper's Algorithm 1 (eq. 8-18), faithfully, on the explicit arena.

It is a *local* heuristic (docs/design.md): Reg(v_a, v_e) compares the chosen move's worst case with
the alternatives' best case at each vertex separately, so its strategy may have a larger true
regret than the optimum and its eq. (19) value may differ from that strategy's true regret. The
strategy it returns is always evaluated exactly elsewhere.

Edge cases the paper leaves open, decided here:

- min over an empty set (a vertex with one move, eq. 8) is +inf: the paper's values live in
  N u {inf} (eq. 12 gives inf to what is not yet valued), where the least element of the
  empty set is inf. So Reg = aVal - inf = -inf when aVal is finite, and the same when every
  alternative's cVal is inf. Inside the iteration this is harmless: eq. (14) at a vertex
  with one move picks it whatever its Reg;
- inf - inf (an unbounded worst case against alternatives that are all unbounded) is +inf: an
  unbounded worst case is never preferred;
- ties in the argmin of eq. (14) keep sigma^(k)(v_a) when it is among the minimisers, else the
  move to the region declared first (the symbolic engine breaks ties the same way);
- sigma^(0) (eq. 11) is the move to the region declared first; a non-accepting vertex with no
  move has sigma = stop and keeps cVal = aVal = inf;
- eq. (15)-(16) use sigma^(k), not sigma^(k+1), exactly as written, and all updates are
  simultaneous (Jacobi style, from the k-th iterate);
- non-convergence: the iteration stops at a fixpoint, or when a configuration repeats (an
  oscillation), or after ``max_iterations``; the last sigma is returned with ``converged`` False.
- eq. (19) at a start whose revelations give several initial vertices: the maximum over them.

What eq. (19) gives when the start has a single exit (or only alternatives its iterates
value at inf): -inf, by the convention above. That is no regret: eq. (7) subtracts from a
play's cost the least cost of a winning strategy in the same world, which is never negative,
so eq. (20)'s "min regret = Reg*(v0, sigma*(v0))" has nothing to equal. symreg reports it as
*no claim*: ``claimed_regret`` is -inf in Python, null in JSON, and the text says that
Algorithm 1 makes no regret claim. Likewise +inf (the chosen first move's aVal* is inf: the
iterates bound no worst case) is "no bound", null in JSON. Only finite values are claims.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from symreg.engines.explicit.arena import INF, Arena, Vertex


@dataclass
class PaperResult:
    table: dict[Vertex, Optional[str]]
    claimed_regret: float
    iterations: int
    converged: bool


def _sub(a: float, b: float) -> float:
    """a - b with inf - inf = +inf (see the module docstring)."""
    return INF if a == INF else a - b


def algorithm1(arena: Arena, max_iterations: int = 10_000) -> PaperResult:
    agents = list(arena.vertices)
    env = [(v, i) for v in agents for i in range(len(arena.moves[v]))]
    index = arena.world.region_index

    def first(v: Vertex, candidates) -> int:
        return min(candidates, key=lambda i: index[arena.moves[v][i].target])

    sigma: dict[Vertex, Optional[int]] = {}
    c_val: dict = {}
    a_val: dict = {}
    for v in agents:
        if arena.accepting(v):
            sigma[v], c_val[v], a_val[v] = None, 0, 0                       # eq. (9)-(10)
        else:
            sigma[v] = first(v, range(len(arena.moves[v]))) if arena.moves[v] else None  # (11)
            c_val[v] = a_val[v] = INF                                        # eq. (12)
    for e in env:
        c_val[e] = a_val[e] = INF

    def reg(v: Vertex, i: int) -> float:                                     # eq. (8)
        others = [c_val[(v, j)] for j in range(len(arena.moves[v])) if j != i]
        return _sub(a_val[(v, i)], min(others, default=INF))

    seen = set()
    converged = False
    k = 0
    for k in range(1, max_iterations + 1):
        new_sigma, new_c, new_a = dict(sigma), dict(c_val), dict(a_val)
        for v in agents:
            if arena.accepting(v) or not arena.moves[v]:
                continue                                                     # eq. (13)
            regs = [reg(v, i) for i in range(len(arena.moves[v]))]
            best = min(regs)
            new_sigma[v] = sigma[v] if regs[sigma[v]] == best else first(                # (14)
                v, [i for i, r in enumerate(regs) if r == best])
            new_c[v] = c_val[(v, sigma[v])]                                  # eq. (15)
            new_a[v] = a_val[(v, sigma[v])]                                  # eq. (16)
        for v, i in env:
            m = arena.moves[v][i]
            new_c[(v, i)] = min(m.cost + c_val[u] for u in m.outcomes)       # eq. (17)
            new_a[(v, i)] = max(m.cost + a_val[u] for u in m.outcomes)       # eq. (18)
        if new_sigma == sigma and new_c == c_val and new_a == a_val:
            converged = True
            break
        sigma, c_val, a_val = new_sigma, new_c, new_a
        key = (tuple(sigma[v] for v in agents), tuple(c_val.values()), tuple(a_val.values()))
        if key in seen:
            break
        seen.add(key)

    def claimed(v: Vertex) -> float:                                         # eq. (19)
        if arena.accepting(v):
            return 0
        return INF if sigma[v] is None else reg(v, sigma[v])

    table = {v: (arena.moves[v][sigma[v]].target if sigma[v] is not None else None)
             for v in agents}
    return PaperResult(table, max(claimed(v) for v in arena.initial), k, converged)

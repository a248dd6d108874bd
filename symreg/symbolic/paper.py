"""The paper's Algorithm 1 (eq. 8-18) on value-layered BDD sets, over the reachable arena.

Same iteration and the same edge-case decisions as ``explicit/paper.py`` (read its docstring):
min over an empty set is +inf, inf - inf is +inf, ties keep sigma^(k) else the move to the
region declared first, eq. (15)-(16) read sigma^(k), updates are simultaneous, and the loop
stops at a fixpoint, at a repeated configuration, or after ``max_iterations``.

A function V -> N u {inf} is a dict value -> BDD of its level sets (finite values only; the
rest of its domain is inf). Environment vertices (x, q, K, x') are moves. Eq. (8)'s
"min over the other moves" takes one of two values per agent vertex: the least cVal m1, or,
for the unique move attaining m1, the least cVal m2 of the moves not attaining it.
"""

from __future__ import annotations

from dataclasses import dataclass

from .arena import SymbolicArena
from .layers import determinize

INF = float("inf")


@dataclass
class PaperResult:
    relation: object
    claimed_regret: float
    iterations: int
    converged: bool
    layers: int


def _upto(levels: dict, c, false):
    """The set with value <= c."""
    u = false
    for value, s in levels.items():
        if value <= c:
            u |= s
    return u


def _split(layered: list, false) -> dict:
    """Level sets from a list of (value, set with value <= value) in increasing order."""
    levels, before = {}, false
    for value, s in layered:
        new = s & ~before
        if new != false:
            levels[value] = new
        before |= s
    return levels


def _key(levels: dict) -> tuple:
    """Hashable and canonical; it holds the BDDs themselves, which keeps them alive (a node
    number alone could be reused after garbage collection)."""
    return tuple(sorted(levels.items(), key=lambda item: item[0]))


def algorithm1(arena: SymbolicArena, initial, max_iterations: int = 10_000) -> PaperResult:
    enc, bdd = arena.enc, arena.enc.bdd
    F = bdd.false
    xp = list(enc.layout.xp)
    qp = list(enc.layout.qp)
    reach = arena.reachable(initial)
    acc = reach & enc.accepting
    # environment vertices: the moves out of reachable, non-accepting agent vertices
    moves = {w: m & reach for w, m in arena.moves.items()}
    env = F
    for m in moves.values():
        env |= bdd.exist(qp, m & arena.not_accepting)

    def env_levels(agent: dict, reveal: str) -> dict:
        """eq. (17) (reveal "some": min over outcomes) and (18) ("all": max)."""
        values = sorted({c + w for c in agent for w in moves})
        layered = []
        for t in values:
            u = F
            for w in moves:
                below = _upto(agent, t - w, F)
                if below != F:
                    u |= bdd.exist(qp, arena.into(below, w, reveal, moves))
            layered.append((t, u & env))
        return _split(layered, F)

    def agent_levels(sigma, env_values: dict) -> dict:
        """eq. (15)-(16): the value of the move sigma^(k) chooses; 0 at accepting vertices."""
        levels = {0: acc}
        for c, s in env_values.items():
            u = bdd.exist(xp, sigma & s)
            if u != F:
                levels[c] = levels.get(c, F) | u
        return levels

    def regret_levels(c_env: dict, a_env: dict) -> dict:
        """eq. (8) as level sets over (x, q, K, x'), with -inf and +inf as values."""
        m1 = _split([(c, bdd.exist(xp, _upto(c_env, c, F))) for c in sorted(c_env)], F)
        attains = F
        for c, s in m1.items():
            attains |= s & c_env.get(c, F)
        finite_m1 = F
        for s in m1.values():
            finite_m1 |= s
        attains |= env & ~finite_m1                  # m1 = inf: every move attains it
        multi = bdd.exist(xp, attains & ~determinize(enc, attains))
        unique = attains & ~multi
        rest = env & ~attains
        m2 = _split([(c, bdd.exist(xp, _upto(c_env, c, F) & rest)) for c in sorted(c_env)], F)
        excluded = {}
        for c, s in m1.items():
            excluded[c] = excluded.get(c, F) | (s & env & ~unique)
        for c, s in m2.items():
            excluded[c] = excluded.get(c, F) | (s & unique)
        finite_excl = F
        for s in excluded.values():
            finite_excl |= s
        reg: dict = {}
        finite_a = F
        for a, sa in a_env.items():
            finite_a |= sa
            for e, se in excluded.items():
                u = sa & se
                if u != F:
                    reg[a - e] = reg.get(a - e, F) | u
            u = sa & ~finite_excl
            if u != F:
                reg[-INF] = reg.get(-INF, F) | u
        u = env & ~finite_a
        if u != F:
            reg[INF] = reg.get(INF, F) | u
        return reg

    def improve(sigma, reg: dict):
        """eq. (14) with the tie rule: keep sigma^(k) among the minimisers, else determinize."""
        minimal, covered = F, F
        for r in sorted(reg):
            new = reg[r] & ~covered
            minimal |= new
            covered |= bdd.exist(xp, new)
        keep = sigma & minimal
        return keep | (determinize(enc, minimal) & ~bdd.exist(xp, keep))

    sigma = determinize(enc, env)                                            # eq. (11)
    c_agent = a_agent = {0: acc}                                             # eq. (9)-(12)
    c_env: dict = {}
    a_env: dict = {}
    seen = set()
    converged = False
    k = 0
    for k in range(1, max_iterations + 1):
        new_sigma = improve(sigma, regret_levels(c_env, a_env))
        new_c_agent, new_a_agent = agent_levels(sigma, c_env), agent_levels(sigma, a_env)
        new_c_env, new_a_env = env_levels(c_agent, "some"), env_levels(a_agent, "all")
        config = (new_sigma, _key(new_c_agent), _key(new_a_agent), _key(new_c_env),
                  _key(new_a_env))
        if config == (sigma, _key(c_agent), _key(a_agent), _key(c_env), _key(a_env)):
            converged = True
            break
        sigma, c_agent, a_agent, c_env, a_env = (new_sigma, new_c_agent, new_a_agent,
                                                 new_c_env, new_a_env)
        if config in seen:
            break
        seen.add(config)

    reg = regret_levels(c_env, a_env)                                        # eq. (19)
    claimed = -INF
    for v in _points(enc, initial):
        if (v & acc) != F:
            value = 0
        elif (v & sigma) == F:
            value = INF
        else:
            value = next(r for r in sorted(reg) if (v & sigma & reg[r]) != F)
        claimed = max(claimed, value)
    values = set(c_agent) | set(a_agent) | set(c_env) | set(a_env)
    return PaperResult(sigma, claimed, k, converged, len(values))


def _points(enc, u):
    """The vertices of a small set, as cubes."""
    bdd = enc.bdd
    care = list(enc.layout.x + enc.layout.q) + enc.knowledge_vars
    for assignment in bdd.pick_iter(u, care_vars=care):
        cube = bdd.true
        for var, val in assignment.items():
            cube &= bdd.var(var) if val else ~bdd.var(var)
        yield cube

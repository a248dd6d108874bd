"""The paper's Algorithm 1 (eq. 8-18) on value-layered BDD sets, over the reachable arena.

Same iteration and the same edge-case decisions as ``explicit/paper.py`` (read its docstring):
min over an empty set is +inf, inf - inf is +inf, ties keep sigma^(k) else the move to the
region declared first, eq. (15)-(16) read sigma^(k), updates are simultaneous, and the loop
stops at a fixpoint, at a repeated configuration, or after ``max_iterations``. What eq. (19)
gives when the start has a single exit is decided there too: -inf, which is no regret claim
(null in JSON); +inf is no bound.

Each equation is one function of the ``Game`` (the reachable part of the arena) and the
iterates, so a test can call it alone: ``env_levels`` (17)-(18), ``agent_levels``
(15)-(16), ``regret_levels`` (8), ``improve`` (14), ``claimed_regret`` (19).

A function V -> N u {inf} is a dict value -> BDD of its level sets (finite values only; the
rest of its domain is inf). Environment vertices (x, q, K, x') are moves. Eq. (8)'s
"min over the other moves" takes one of two values per agent vertex: the least cVal m1, or,
for the unique move attaining m1, the least cVal m2 of the moves not attaining it.
"""

from __future__ import annotations

from dataclasses import dataclass

from symreg.engines.symbolic.arena import SymbolicArena
from symreg.engines.symbolic.layers import determinize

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


@dataclass(frozen=True)
class Game:
    """The part of the arena Algorithm 1 iterates over: the moves out of reachable vertices,
    the environment vertices (x, q, K, x') they lead to, the reachable accepting vertices."""

    arena: SymbolicArena
    moves: dict
    env: object
    acc: object

    @classmethod
    def reachable_from(cls, arena: SymbolicArena, initial) -> "Game":
        bdd, qp = arena.enc.bdd, list(arena.enc.layout.qp)
        reach = arena.reachable(initial)
        moves = {w: m & reach for w, m in arena.moves.items()}
        env = bdd.false
        for m in moves.values():
            env |= bdd.exist(qp, m & arena.not_terminal)
        return cls(arena, moves, env, reach & arena.enc.accepting)


def env_levels(game: Game, agent: dict, reveal: str) -> dict:
    """eq. (17) (reveal "some": min over outcomes) and (18) ("all": max) from the agent
    vertices' levels ``agent``."""
    bdd, arena = game.arena.enc.bdd, game.arena
    F, qp = bdd.false, list(arena.enc.layout.qp)
    values = sorted({c + w for c in agent for w in game.moves})
    layered = []
    for t in values:
        u = F
        for w in game.moves:
            below = _upto(agent, t - w, F)
            if below != F:
                u |= bdd.exist(qp, arena.into(below, w, reveal, game.moves))
        layered.append((t, u & game.env))
    return _split(layered, F)


def agent_levels(game: Game, sigma, env_values: dict) -> dict:
    """eq. (15)-(16): the value of the move sigma chooses; 0 at accepting vertices."""
    bdd = game.arena.enc.bdd
    xp = list(game.arena.enc.layout.xp)
    levels = {0: game.acc}
    for c, s in env_values.items():
        u = bdd.exist(xp, sigma & s)
        if u != bdd.false:
            levels[c] = levels.get(c, bdd.false) | u
    return levels


def regret_levels(game: Game, c_env: dict, a_env: dict) -> dict:
    """eq. (8) as level sets over (x, q, K, x'), with -inf and +inf as values."""
    enc, env = game.arena.enc, game.env
    bdd = enc.bdd
    F, xp = bdd.false, list(enc.layout.xp)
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


def improve(game: Game, sigma, reg: dict):
    """eq. (14) with the tie rule: keep sigma among the minimisers, else determinize."""
    enc = game.arena.enc
    bdd = enc.bdd
    xp = list(enc.layout.xp)
    minimal, covered = bdd.false, bdd.false
    for r in sorted(reg):
        new = reg[r] & ~covered
        minimal |= new
        covered |= bdd.exist(xp, new)
    keep = sigma & minimal
    return keep | (determinize(enc, minimal) & ~bdd.exist(xp, keep))


def claimed_regret(game: Game, initial, sigma, reg: dict) -> float:
    """eq. (19): Reg*(v0, sigma*(v0)), the maximum over the initial vertices (-inf: no
    claim, +inf: no bound; see ``explicit/paper.py``)."""
    enc = game.arena.enc
    F = enc.bdd.false
    claimed = -INF
    for v in _points(enc, initial):
        if (v & game.acc) != F:
            value = 0
        elif (v & sigma) == F:
            value = INF
        else:
            value = next(r for r in sorted(reg) if (v & sigma & reg[r]) != F)
        claimed = max(claimed, value)
    return claimed


def algorithm1(arena: SymbolicArena, initial, max_iterations: int = 10_000,
               progress=None) -> PaperResult:
    """``progress()`` after each iteration."""
    game = Game.reachable_from(arena, initial)
    sigma = determinize(arena.enc, game.env)                                 # eq. (11)
    c_agent = a_agent = {0: game.acc}                                        # eq. (9)-(12)
    c_env: dict = {}
    a_env: dict = {}
    seen = set()
    converged = False
    k = 0
    for k in range(1, max_iterations + 1):
        new_sigma = improve(game, sigma, regret_levels(game, c_env, a_env))
        new_c_agent, new_a_agent = agent_levels(game, sigma, c_env), agent_levels(game, sigma, a_env)
        new_c_env, new_a_env = env_levels(game, c_agent, "some"), env_levels(game, a_agent, "all")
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
        if progress:
            progress()
    claimed = claimed_regret(game, initial, sigma, regret_levels(game, c_env, a_env))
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

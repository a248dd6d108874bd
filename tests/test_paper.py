"""Algorithm 1's pieces alone (eq. 8, 17, 18 on the symbolic engine against a direct
computation on the explicit arena), and what eq. (19) gives at a start with a single exit."""

from __future__ import annotations

import json
import math

from hypothesis import assume, given, settings

from symreg.engines.explicit import ExplicitEngine
from symreg.language.parser import parse
from symreg.language.printer import to_srg
from symreg.engines.symbolic import SymbolicEngine
from symreg.engines.symbolic.paper import Game, env_levels, regret_levels
from worlds import worlds

INF = math.inf


def level_of(levels: dict, point, false) -> float:
    """The value a level-set function gives one point (inf when it is in no level)."""
    return next((c for c in sorted(levels) if (point & levels[c]) != false), INF)


@settings(max_examples=60)
@given(worlds(min_regions=2, max_regions=4, max_doors=2, max_environments=0, chain=True))
def test_first_iteration_equations_against_the_explicit_arena(world):
    """From eq. (9)-(12)'s values (0 at accepting vertices, inf elsewhere): eq. (17)-(18) give
    each move its least / greatest cost into an accepting outcome, eq. (8) aVal minus the least
    cVal of the other moves, with min {} = inf and inf - inf = inf."""
    spec = parse(to_srg(world), "<random>")
    explicit, symbolic = ExplicitEngine(spec), SymbolicEngine(spec)
    arena, enc = explicit.arena, symbolic.enc
    F = enc.bdd.false
    game = Game.reachable_from(symbolic.arena, symbolic.initial)
    c_env = env_levels(game, {0: game.acc}, "some")
    a_env = env_levels(game, {0: game.acc}, "all")
    reg = regret_levels(game, c_env, a_env)
    for v, moves in arena.moves.items():
        targets = [m.target for m in moves]
        assume(len(set(targets)) == len(targets))  # one move per next region
        c = [min((m.cost for u in m.outcomes if arena.accepting(u)), default=INF) for m in moves]
        a = [m.cost if all(arena.accepting(u) for u in m.outcomes) else INF for m in moves]
        for i, m in enumerate(moves):
            point = enc.vertex(*v) & enc.region(m.target, primed=True)
            assert level_of(c_env, point, F) == c[i]
            assert level_of(a_env, point, F) == a[i]
            others = min((c[j] for j in range(len(moves)) if j != i), default=INF)
            expected = INF if a[i] == INF else a[i] - others
            assert level_of(reg, point, F) == expected


SINGLE_EXIT = """
region s
region m
region g : a
start s
edge s -> m cost 1
edge m -> g cost 2
edge m -> s cost 1
task "F a"
"""


def test_a_single_exit_makes_no_claim(cli, srg_file):
    """eq. (19) at a start with one move is -inf (min over no alternative): no regret claim,
    the same in both engines, null in JSON, said in words, never "-inf"."""
    spec = parse(SINGLE_EXIT, "<single>")
    claims = {type(e).__name__: e.solve("paper").claimed_regret
              for e in (ExplicitEngine(spec), SymbolicEngine(spec))}
    assert claims == {"ExplicitEngine": -INF, "SymbolicEngine": -INF}
    path = srg_file(SINGLE_EXIT)
    out = cli("solve", path, "--method", "paper", "--json")
    data = json.loads(out.out)
    assert data["claimed_regret"] is None and data["regret"] == 0
    assert data["claim"].startswith("Algorithm 1 makes no regret claim")
    text = cli("solve", path, "--method", "paper").out
    assert "Algorithm 1 makes no regret claim" in text and "inf" not in text

"""The winning region W, computed on BDDs and asked vertex by vertex.

Where successor patterns may bind the winning-move restriction, W is no longer where the
sure-edge distance is finite: the robot may win by looking at a pattern first. The search then
takes W from the symbolic attractor (which stays small where the value layers explode: it has
no costs and no B) and asks it for each vertex it meets, memoised.
"""

from __future__ import annotations

from typing import Optional

from symreg.model import World
from symreg.automaton import TaskAutomaton
from symreg.engines.symbolic.arena import SymbolicArena
from symreg.bdd.backend import Backend
from symreg.bdd.encoding import Encoding
from symreg.engines.symbolic.layers import attractor


class WinningRegion:
    def __init__(self, world: World, dfa: TaskAutomaton, knowledge, backend: str = "cudd",
                 max_memory: Optional[int] = None):
        """``knowledge(known, opened)``: the ``Knowledge`` tuple of a search key's masks."""
        self.bdd = Backend(backend, max_memory=max_memory)
        with self.bdd.guard():
            self.enc = Encoding(world, dfa, self.bdd)
            self.region = attractor(SymbolicArena(self.enc), self.enc.accepting)
        self.nq, self.knowledge = dfa.num_states, knowledge
        self._memo: dict[tuple[int, int, int], bool] = {}

    def __contains__(self, key: tuple[int, int, int]) -> bool:
        won = self._memo.get(key)
        if won is None:
            s, known, opened = key
            x, q = divmod(s, self.nq)
            point = self.enc.layout.assignment(x, q, self.knowledge(known, opened))
            won = self._memo[key] = self.bdd.let(point, self.region) == self.bdd.true
        return won

"""The search's strategy: a function on search keys, and its BDD relation for strategy files.

Where it is a table of remembered moves with the sure-edge plan elsewhere, in a door world, the
relation takes one cube per set of vertices that differ only in pending doors (``bounded.py``:
the plan's move does not depend on them), so that plans which see many doors stay encodable
(docs/bench/decisions.md, "Strategy files from cubes of pending doors").
"""

from __future__ import annotations

from typing import Callable, Optional

from symreg.engines.base import relation_by_play
from symreg.explore import Explore
from symreg.engines.search.arena import Arena, Key
from symreg.engines.search.bounded import deferred_step, remembered_at


class SearchStrategy:
    """A positional strategy given by a function on search keys (remembered moves, plans).
    ``table``: where it is a table of remembered moves and the sure-edge plan elsewhere."""

    encoding = None  # not a BDD: ``relation`` encodes the vertices it visits

    def __init__(self, arena: Arena, choose_key: Callable[[Key], int],
                 table: Optional[dict] = None, rule: Optional[Explore] = None):
        """``rule``: the exploration rule decides wherever ``table`` has no move (a table
        that ``Game.table`` closed under its own moves)."""
        self.arena, self.choose_key, self.table, self.rule = arena, choose_key, table, rule

    def choose(self, v) -> Optional[str]:
        t = self.choose_key(self.arena.key_of(v))
        return None if t < 0 else self.arena.world.region_names[t]

    def visited(self, enc) -> tuple:
        """With a rule: (the vertices the table's plays reach, the hopeless ones among them)
        over (x, q, K), found on the search's arena. A strategy file keeps them beside the
        table; where a rule is needed the symbolic arena's hopeless set (one fixpoint over
        every world) is far too large to build (a 20-node graph: minutes)."""
        a, bdd = self.arena, enc.bdd
        nq = a.graph.nq
        keys = set(a.roots())
        for key, t in self.table.items():
            keys.add(key)
            keys.update(a.after(key, t))
        reachable = impossible = bdd.false
        for s, known, opened in keys:
            cube = bdd.cube(enc.layout.assignment(s // nq, s % nq,
                                                  a.atoms.knowledge(known, opened)))
            reachable |= cube
            if a.best.hopeless(known & ~opened):
                impossible |= cube
        return reachable, impossible

    def relation(self, enc):
        """S(x, q, K, x') on the vertices it visits; with a rule, on its table's."""
        a = self.arena
        if self.rule is not None:
            moves, nq = enc.bdd.false, a.graph.nq
            for (s, known, opened), t in self.table.items():
                moves |= enc.bdd.cube(enc.layout.move(s // nq, s % nq,
                                                      a.atoms.knowledge(known, opened), t))
            return moves
        g, atoms = a.graph, a.atoms
        if self.table is None or not atoms.monotone or a.world.where_possible:
            return relation_by_play(self, a.world, g.dfa, enc)
        layout, bdd, moved, nq = enc.layout, enc.bdd, remembered_at(self.table), g.nq
        s, known, _ = a.roots()[0]
        todo = [(s, known, 0, known)]
        seen, moves = set(todo), bdd.false
        while todo:
            v = todo.pop()
            s, known, opened, pending = v
            x, q = divmod(s, nq)
            if q in g.accepting:
                continue
            t, after = deferred_step(a, v, moved, self.choose_key)
            if t is not None:
                if t < 0 or not any(u == t and (not gate or opened & gate)
                                    for u, _, gate in g.out[x]):
                    continue
                cube = layout.move(x, q, atoms.knowledge(known, opened), t)
                for f, of_fact in enumerate(atoms.of_fact):
                    if of_fact & pending:
                        for bit in layout.value[f]:
                            del cube[bit]
                moves |= bdd.cube(cube)
            for u in after:
                if u not in seen:
                    seen.add(u)
                    todo.append(u)
        return moves

"""The BDD package behind the symbolic engine: ``dd.cudd`` (default) or ``dd.autoref``.

Both are used through this one class, so that the algorithms never depend on which one runs
and both give identical results (tests run every algorithm on both).
"""

from __future__ import annotations

import warnings
from contextlib import contextmanager
from typing import Iterable, Optional

from symreg.errors import ResourceLimit, SymregError

BACKENDS = ("cudd", "autoref")


@contextmanager
def bdd_limit(max_memory: Optional[int]):
    """Turn a failure of the BDD package into one plain ResourceLimit: under a memory limit
    (bytes) any exception raised inside dd (CUDD answers NULL, which dd reports as ValueError
    or as RuntimeError, e.g. "cofactor failed"), and without one CUDD's NULL; Python's
    MemoryError too."""
    try:
        yield
    except MemoryError:
        raise ResourceLimit("symreg ran out of memory") from None
    except (ValueError, RuntimeError) as error:
        if not (_raised_in_dd(error) if max_memory else "NULL" in str(error)):
            raise
        limit = f" of {max_memory // 2**20} MiB" if max_memory else ""
        raise ResourceLimit(f"the BDD package reached its memory limit{limit}; raise "
                            "--max-memory or try a smaller world") from None


def _raised_in_dd(error: BaseException) -> bool:
    tb = error.__traceback__
    while tb.tb_next is not None:
        tb = tb.tb_next
    return tb.tb_frame.f_globals.get("__name__", "").split(".")[0] == "dd"


class Backend:
    """``max_memory`` (bytes) is CUDD's limit; reaching it is a ResourceLimit (``guard``)."""

    def __init__(self, name: str = "cudd", max_memory: Optional[int] = None, reorder: bool = False):
        if name == "cudd":
            import dd.cudd as module
            self.manager = module.BDD() if max_memory is None else module.BDD(memory_estimate=max_memory)
            if max_memory is not None:
                self.manager.configure(max_memory=max_memory)
            self.manager.configure(reordering=reorder)
            self._and_exists, self._or_forall = module.and_exists, module.or_forall
        elif name == "autoref":
            import dd.autoref as module
            self.manager = module.BDD()
            self.manager.configure(reordering=False)
            self._and_exists = self._or_forall = None
        else:
            raise SymregError(f"unknown BDD backend {name!r}; choose one of {', '.join(BACKENDS)}")
        self.name, self.reorder, self.max_memory = name, reorder, max_memory

    def guard(self):
        """Where a limit is set, every failure of the BDD package is the limit's sentence."""
        return bdd_limit(self.max_memory)

    def declare(self, names: Iterable[str]) -> None:
        self.manager.declare(*names)

    def group_pairs(self, pairs: list[tuple[str, str]]) -> None:
        """Keep each current/next pair adjacent when CUDD reorders."""
        if self.name == "cudd" and self.reorder:
            for a, b in pairs:
                self.manager.group({a: 2})

    @property
    def true(self):
        return self.manager.true

    @property
    def false(self):
        return self.manager.false

    def var(self, name: str):
        return self.manager.var(name)

    def let(self, mapping: dict, u):
        return self.manager.let(mapping, u) if mapping else u

    def cube(self, assignment: dict[str, bool]):
        """The conjunction of literals ``assignment`` (variable -> value), in one call."""
        return self.manager.cube(assignment)

    def ite(self, g, u, v):
        return self.manager.ite(g, u, v)

    def exist(self, names, u):
        return self.manager.exist(names, u)

    def forall(self, names, u):
        return self.manager.forall(names, u)

    def and_exists(self, u, v, names):
        """exists names. u & v, as one relational product where the package has it."""
        if self._and_exists is not None:
            return self._and_exists(u, v, names)
        return self.manager.exist(names, u & v)

    def or_forall(self, u, v, names):
        """forall names. u | v."""
        if self._or_forall is not None:
            return self._or_forall(u, v, names)
        return self.manager.forall(names, u | v)

    def top_var(self, u) -> str:
        return u.var

    def restore_order(self, order: list[str]) -> None:
        """Put the variables back in ``order`` (after CUDD's dynamic reordering)."""
        if self.name == "cudd" and self.reorder:
            import dd.cudd
            self.manager.configure(reordering=False)
            dd.cudd.reorder(self.manager, {v: i for i, v in enumerate(order)})

    def pick(self, u, care_vars=None) -> Optional[dict]:
        return self.manager.pick(u, care_vars=care_vars)

    def pick_iter(self, u, care_vars=None):
        return self.manager.pick_iter(u, care_vars=care_vars)

    def support(self, u) -> set[str]:
        return self.manager.support(u)

    def node_count(self) -> int:
        """The nodes alive now (for progress bars)."""
        return len(self.manager)

    def reported_nodes(self) -> int:
        """What ``bdd_nodes`` reports: CUDD's peak node count; dd.autoref keeps no peak, so
        there its nodes alive now (``node_count``)."""
        if self.name == "autoref":
            return self.node_count()
        with warnings.catch_warnings():  # dd warns that a key we do not read changed units
            warnings.simplefilter("ignore")
            return int(self.manager.statistics()["peak_nodes"])

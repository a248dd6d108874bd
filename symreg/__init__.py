"""symreg: minimum-regret strategies for co-safe LTL tasks in partially-known worlds.

The front door::

    import symreg
    spec = symreg.load("specs/motivating.srg")
    sol = symreg.solve(spec)
    sol.regret

Names are imported on first use (PEP 562), so ``import symreg`` does not load Spot, dd or
lark until a function needs them.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

__version__ = "0.1.0"

_HOMES = {
    "load": "language.parser", "parse": "language.parser", "Spec": "model",
    "solve": "api", "simulate": "api", "compare": "api", "make_engine": "api",
    "Solution": "result", "Run": "result", "Evaluation": "result",
    "Controller": "strategy", "SymregError": "errors",
    "import_ros": "worlds.imports", "import_movingai": "worlds.imports",
    "import_ctp": "worlds.imports", "MapImport": "worlds.imports",
}
__all__ = sorted(_HOMES) + ["__version__"]

if TYPE_CHECKING:
    from symreg.api import compare, make_engine, simulate, solve
    from symreg.errors import SymregError
    from symreg.model import Spec
    from symreg.language.parser import load, parse
    from symreg.result import Evaluation, Run, Solution
    from symreg.strategy import Controller
    from symreg.worlds.imports import MapImport, import_ctp, import_movingai, import_ros


def __getattr__(name: str):
    if name not in _HOMES:
        raise AttributeError(f"module 'symreg' has no attribute {name!r}")
    value = getattr(import_module(f".{_HOMES[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__

"""What the commands share: their exit codes, a spec read (its task where possible if asked), the engine
the options ask for, and text written to a file or to stdout."""

from __future__ import annotations

import sys

from symreg.runtime.files import write_atomic
from symreg.language.parser import load
from symreg.runtime.progress import Progress
from symreg.api import make_engine

EXIT_OK, EXIT_UNWINNABLE, EXIT_ERROR, EXIT_INTERNAL = 0, 1, 2, 3


def load_spec(path: str, args=None):
    """The spec at ``path``; with ``--where-possible`` in ``args``, its task so."""
    spec = load(path)
    return spec.where_possible() if getattr(args, "where_possible", False) else spec


def engine_for(args, spec):
    """The engine the options ask for, with its progress bars and memory limit."""
    return make_engine(spec, args.engine, args.backend, Progress.for_terminal(args.quiet),
                       max_memory(args), args.reorder)


def anytime(args) -> dict:
    """--time-limit and --gap, as ``solve``, ``simulate`` and ``compare`` take them."""
    return {"time_limit": getattr(args, "time_limit", None), "gap": getattr(args, "gap", None)}


def max_memory(args) -> int | None:
    """--max-memory in bytes (outside the engine too: saving a strategy uses its BDDs)."""
    mib = getattr(args, "max_memory", None)
    return int(mib * 2**20) if mib else None


def write_text(output: str | None, text: str) -> None:
    """``text`` to the file ``output`` (atomically), or to stdout without one."""
    if output:
        write_atomic(output, text)
    else:
        sys.stdout.write(text)

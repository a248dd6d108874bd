"""``symreg compare``: the methods side by side, as a table, JSON or bars; the rows that
finished are shown when a limit stops the rest."""

from __future__ import annotations

import json
import sys

from symreg.runtime import deadline
from symreg.errors import ResourceLimit
from symreg.outputs.report import format_comparison
from symreg.api import comparable, compare_rows
from symreg.cli.common import (EXIT_ERROR, EXIT_OK, EXIT_UNWINNABLE, anytime, engine_for,
                               load_spec)


def compare_command(args) -> int:
    rows, stopped = [], None
    try:
        spec = load_spec(args.spec, args)
        args.methods = args.methods or list(comparable(spec))
        for row in compare_rows(spec, args.methods, engine_for(args, spec),
                                tie_break=args.tie_break, **anytime(args)):
            rows.append(row)
            deadline.report(row.to_json())
    except ResourceLimit as limit:  # keep the rows that finished, not the frames (BDDs)
        stopped = str(limit)
    deadline.finished()
    if stopped is not None and args.methods is None:     # stopped while loading the spec
        raise ResourceLimit(stopped)
    if rows and not rows[0].solution.winnable:
        s = rows[0].solution
        print(json.dumps({"world": s.world, "winnable": False, "reason": s.reason}, indent=2)
              if args.json else f"world {s.world}: no strategy guarantees the task: {s.reason}")
        return EXIT_UNWINNABLE
    code = show_comparison(args, [r.to_json() for r in rows])
    if stopped is not None:
        print(stopped, file=sys.stderr)
    return EXIT_ERROR if code is None else code


def show_comparison(args, rows: list[dict]) -> int | None:
    """The table (or JSON) and the plot of the rows that finished, the methods that did not
    marked; EXIT_OK where some row finished (a usable comparison), else None: nothing to
    show (the caller says why)."""
    unfinished = args.methods[len(rows):]
    marked = rows + [{"method": m, "finished": False} for m in unfinished]
    if rows and args.plot:
        from symreg.outputs.plot import plot_comparison
        plot_comparison(marked, args.plot)
    if args.json:
        print(json.dumps(marked, indent=2))
    else:
        print(format_comparison(rows, unfinished))
    return EXIT_OK if rows else None


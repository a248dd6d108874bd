"""``symreg compare``: the methods side by side, as a table, JSON or bars; the rows that
finished are shown when a limit stops the rest. By default the paper's Algorithm 1, run last,
gets a budget (``paper_budget``): where it would take far longer than the other methods
together (metric maps: seconds or minutes, where they take milliseconds), its row is left
out and the command says so."""

from __future__ import annotations

import json
import sys
from contextlib import nullcontext

from symreg.runtime import deadline
from symreg.errors import ResourceLimit
from symreg.outputs.report import format_comparison
from symreg.api import comparable, compare_rows
from symreg.cli.common import (EXIT_ERROR, EXIT_OK, EXIT_UNWINNABLE, anytime, engine_for,
                               load_spec)


PAPER_FLOOR = 5.0     # seconds the paper's row gets by default at least,
PAPER_FACTOR = 10.0   # and this many times the other rows' seconds where that is more


def paper_budget(rows) -> float:
    return max(PAPER_FLOOR, PAPER_FACTOR * sum(r.seconds for r in rows))


def compare_command(args) -> int:
    rows, stopped, left_out = [], None, None
    try:
        spec = load_spec(args.spec, args)
        default, args.methods = args.methods is None, args.methods or list(comparable(spec))
        engine = engine_for(args, spec)
        for method in list(args.methods):
            budget = paper_budget(rows) if default and method == "paper" else None
            try:
                with nullcontext() if budget is None else deadline.budget(budget):
                    row, = compare_rows(spec, [method], engine, tie_break=args.tie_break,
                                        **anytime(args))
            except deadline.OverBudget:
                args.methods.remove(method)
                left_out = (f"{method} left out: Algorithm 1 had not finished after "
                            f"{budget:g} s, where the other methods took "
                            f"{sum(r.seconds for r in rows):.3f} s together; "
                            f"--methods {','.join(args.methods + [method])} waits for it")
                continue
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
    for note in (left_out, stopped):
        if note is not None:
            print(note, file=sys.stderr)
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


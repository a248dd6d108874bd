"""``symreg compare``: the methods side by side, as a table, JSON or bars; the rows that
finished are shown when a limit stops the rest. By default the paper's Algorithm 1, run last,
gets a budget (``paper_budget``): where it would take far longer than the other methods
together (metric maps: seconds or minutes, where they take milliseconds), its row is left
out and the command says so; with ``--time-limit`` so is every other method's that has not
finished within it, but the optimistic method's: its plan needs no solve, so its row then
has what samples give (``free_space_row``)."""

from __future__ import annotations

import json
import sys
from contextlib import nullcontext

from symreg.runtime import deadline
from symreg.errors import ResourceLimit
from symreg.outputs.report import format_comparison
from symreg.api import comparable, compare_rows, free_space_row
from symreg.cli.common import (EXIT_ERROR, EXIT_OK, EXIT_UNWINNABLE, anytime, engine_for,
                               load_spec)


PAPER_FLOOR = 5.0     # seconds the paper's row gets by default at least,
PAPER_FACTOR = 10.0   # and this many times the other rows' seconds where that is more


def paper_budget(rows) -> float:
    return max(PAPER_FLOOR, PAPER_FACTOR * sum(r.seconds for r in rows))


def compare_command(args) -> int:
    rows, stopped, left_out = [], None, []
    try:
        spec = load_spec(args.spec, args)
        default, args.methods = args.methods is None, args.methods or list(comparable(spec))
        engine = engine_for(args, spec)
        for method in list(args.methods):
            budget, why = _budget(args, method, default, rows)
            try:
                with nullcontext() if budget is None else deadline.budget(budget):
                    row, = compare_rows(spec, [method], engine, tie_break=args.tie_break,
                                        **anytime(args))
            except deadline.OverBudget:
                if method != "optimistic" or args.time_limit is None:
                    args.methods.remove(method)
                    left_out.append(f"{method} left out: {why}")
                    continue
                row = free_space_row(spec, engine, seconds=budget,   # its plan needs no solve
                                     budget=budget)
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
    for note in (*left_out, stopped):
        if note is not None:
            print(note, file=sys.stderr)
    return EXIT_ERROR if code is None else code


def _budget(args, method: str, default: bool, rows) -> tuple[float | None, str]:
    """The seconds a row may take before it is left out, and what to say then: the paper's
    by default (``paper_budget``); with ``--time-limit``, the limit for a method that cannot
    stop early with an anytime answer (every one but exact; the optimistic method's row is
    then sampled, not left out)."""
    if default and method == "paper":
        budget = paper_budget(rows)
        others = [m for m in args.methods if m != method]
        return budget, (f"Algorithm 1 had not finished after {budget:g} s, where the other "
                        f"methods took {sum(r.seconds for r in rows):.3f} s together; "
                        f"--methods {','.join(others + [method])} waits for it")
    if args.time_limit is not None and method != "exact":
        return args.time_limit, (f"it had not finished at the time limit of "
                                 f"{args.time_limit:g} s (only the exact method answers early)")
    return None, ""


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


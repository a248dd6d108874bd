"""The command line: argument parsing and printing only; every command is a library call.
Here a command runs under its limits (``--timeout``, ``--max-memory``) and its errors become
exit codes; the argument table is ``arguments``, each command a module of its own."""

from __future__ import annotations

import os
import sys
import traceback

from symreg.runtime import deadline, memory
from symreg.errors import SymregError
from symreg.bdd.backend import bdd_limit
from symreg.cli.common import EXIT_ERROR, EXIT_INTERNAL, EXIT_OK, max_memory
from symreg.cli.paths import check_paths
from symreg.cli.compare import compare_command, show_comparison
from symreg.cli.bench import bench_command
from symreg.cli.simulate import simulate_command
from symreg.cli.solve import solve_command
from symreg.cli.arguments import parser


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    seconds, message = _hard_limit(args)
    if seconds:
        return deadline.run(lambda: _run(args), seconds, lambda reports: _killed(args, reports),
                            message)
    return _run(args)


def _hard_limit(args) -> tuple[float | None, str | None]:
    """The seconds after which the command stops with nothing, and what it says then (None:
    the time limit's sentence). ``--timeout``, or ``--time-limit`` where it comes first and the
    method solved cannot stop early with what is proven (every method but exact): the limit
    still holds (``compare`` leaves such a row out instead). ``bench`` limits each run."""
    if args.run is bench_command:
        return None, None
    seconds, limit = getattr(args, "timeout", None), getattr(args, "time_limit", None)
    method = getattr(args, "method", "exact")
    solves = args.run is solve_command or args.run is simulate_command and not args.strategy
    if limit is None or method == "exact" or not solves or seconds and seconds <= limit:
        return seconds, None
    return limit, (f"the {method} method had not finished at the time limit of {limit:g} s "
                   "(only the exact method answers early, with what is proven)")


def _run(args) -> int:
    try:
        check_paths(args)
        limit = None if args.run is bench_command else max_memory(args)  # bench limits each run
        with memory.limit(limit), bdd_limit(limit):
            return args.run(args)
    except SymregError as error:
        print(error, file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("symreg: interrupted", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:  # piped into `head`: stop quietly (Python's documented recipe)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as error:  # a bug: not "no strategy" (1) nor a bad input (2)
        traceback.print_exc(file=sys.stderr)
        print(f"symreg: internal error, a bug in symreg ({type(error).__name__}: {error}); "
              "please report it with the traceback above", file=sys.stderr)
        return EXIT_INTERNAL


def _killed(args, reports: list[dict]) -> int | None:
    """The command was stopped inside the BDD package at its time limit: what it finished
    (the rows of ``compare``) is shown here, and its exit code is 0 where that is a usable
    comparison (``compare_command``)."""
    if args.run is compare_command:
        return show_comparison(args, reports)
    return None

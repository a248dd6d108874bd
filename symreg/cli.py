"""The command line: argument parsing and printing only; every command is a library call."""

from __future__ import annotations

import argparse
import json
import sys

from . import __version__
from .errors import SymregError
from .parser import load
from .report import format_comparison, format_run, format_solution
from .solve import ENGINES, METHODS, compare, simulate, solve

EXIT_OK, EXIT_UNWINNABLE, EXIT_ERROR = 0, 1, 2


def main(argv: list[str] | None = None) -> int:
    parser = _arguments()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except SymregError as error:
        print(error, file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("symreg: interrupted", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:  # e.g. piped into `head`
        sys.stderr.close()
        return EXIT_OK


def _load(path: str):
    spec = load(path)
    for warning in spec.warnings:
        print(warning.render("warning"), file=sys.stderr)
    return spec


def _check(args) -> int:
    results = [_load(path).summary() for path in args.specs]
    if args.json:
        print(json.dumps(results[0] if len(results) == 1 else results, indent=2))
        return EXIT_OK
    for path, s in zip(args.specs, results):
        print(f"{path}: world {s['world']}: {s['regions']} regions, {s['edges']} edges, "
              f"{s['doors']} doors, {s['patterns']} patterns; task {s['task']!r} "
              f"({s['task_class']}, {s['dfa_states']} DFA states); {s['knowledge_bits']} knowledge "
              f"bits, {s['environments']} possible environments")
    return EXIT_OK


def _dfa(args) -> int:
    print(_load(args.spec).automaton.hoa)
    return EXIT_OK


def _solve(args) -> int:
    solution = solve(_load(args.spec), args.method, args.engine, args.backend)
    if args.json:
        print(json.dumps(solution.to_json(), indent=2))
    else:
        print(format_solution(solution))
    return EXIT_OK if solution.winnable else EXIT_UNWINNABLE


def _simulate(args) -> int:
    solution, run = simulate(_load(args.spec), args.env, args.method, args.engine, args.backend)
    if run is None:
        print(format_solution(solution), file=sys.stderr)
        return EXIT_UNWINNABLE
    if args.json:
        print(json.dumps(run.to_json(), indent=2))
    else:
        print(format_run(run))
    return EXIT_OK


def _compare(args) -> int:
    spec = _load(args.spec)
    rows = compare(spec, engine=args.engine, backend=args.backend)
    if args.json:
        print(json.dumps([r.to_json() for r in rows], indent=2))
    else:
        print(format_comparison(rows))
    return EXIT_OK if rows[0].solution.winnable else EXIT_UNWINNABLE


def _engine_options(p: argparse.ArgumentParser, method: bool = True) -> None:
    if method:
        p.add_argument("--method", choices=METHODS, default="exact",
                       help="exact: minimum regret (default); paper: the paper's Algorithm 1; "
                            "worst-case: min-max cost; optimistic: unknown doors assumed open")
    p.add_argument("--engine", choices=ENGINES, default="symbolic")
    p.add_argument("--backend", choices=("cudd", "autoref"), default="cudd",
                   help="BDD package of the symbolic engine")
    p.add_argument("--json", action="store_true", help="print JSON")


def _arguments() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="symreg", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"symreg {__version__}")
    sub = parser.add_subparsers(required=True, metavar="COMMAND")

    p = sub.add_parser("check", help="parse, validate and translate specs; print their sizes")
    p.add_argument("specs", nargs="+", metavar="SPEC")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=_check)

    p = sub.add_parser("dfa", help="print the task's automaton (HOA)")
    p.add_argument("spec", metavar="SPEC")
    p.set_defaults(run=_dfa)

    p = sub.add_parser("solve", help="synthesize a strategy; report its exact regret and costs")
    p.add_argument("spec", metavar="SPEC")
    _engine_options(p)
    p.set_defaults(run=_solve)

    p = sub.add_parser("simulate", help="run the strategy in one named environment")
    p.add_argument("spec", metavar="SPEC")
    p.add_argument("--env", required=True, metavar="NAME", help="a named environment of the spec")
    _engine_options(p)
    p.set_defaults(run=_simulate)

    p = sub.add_parser("compare", help="all methods side by side")
    p.add_argument("spec", metavar="SPEC")
    _engine_options(p, method=False)
    p.set_defaults(run=_compare)
    return parser

"""The command line: argument parsing and printing only; every command is a library call."""

from __future__ import annotations

import argparse
import json
import sys

from . import __version__
from .errors import SymregError
from .parser import load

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
    return parser

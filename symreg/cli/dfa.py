"""``symreg dfa``: the task's automaton, in the HOA format Spot writes."""

from __future__ import annotations

from symreg.cli.common import EXIT_OK, load_spec


def dfa_command(args) -> int:
    print(load_spec(args.spec).automaton.hoa)
    return EXIT_OK

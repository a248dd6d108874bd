"""``symreg simulate``: one run of a strategy (solved here, or from a strategy file) in one
environment: a named one, the witness of its regret, or one given door by door."""

from __future__ import annotations

import json
import re
import sys
from contextlib import nullcontext

from symreg.runtime import deadline
from symreg.errors import SymregError
from symreg.strategy import read as read_strategy
from symreg.outputs.report import format_run, format_solution
from symreg.api import assigned_environment, simulate, simulate_strategy_file
from symreg.cli.common import (EXIT_ERROR, EXIT_OK, EXIT_UNWINNABLE, anytime, engine_for,
                               load_spec)


def simulate_command(args) -> int:
    spec = load_spec(args.spec, args)
    env = _environment(args, spec)
    if args.strategy:
        run = _saved(args, spec, env)
        solution = None
    else:
        solution, run = simulate(spec, env, args.method, engine_for(args, spec),
                                 tie_break=args.tie_break, **anytime(args))
    deadline.finished()
    if run is None:
        print(format_solution(solution), file=sys.stderr)
        return EXIT_UNWINNABLE if not solution.winnable else EXIT_ERROR  # (none in time)
    if args.plot:
        from symreg.outputs.plot import plot_run
        method = read_strategy(args.strategy).method if args.strategy else args.method
        plot_run(spec.world, run, args.plot, method=method, backdrop=_backdrop(args.spec))
    if args.json:
        print(json.dumps(run.to_json(), indent=2))
    else:
        print(format_run(run))
    return EXIT_OK


def _saved(args, spec, env):
    """The run of a strategy file; with ``--time-limit``, its exact evaluation (for the
    witness) stops there, saying so, rather than running on past it."""
    try:
        with nullcontext() if args.time_limit is None else deadline.budget(args.time_limit):
            return simulate_strategy_file(spec, env, args.strategy, engine_for(args, spec),
                                          args.backend)
    except deadline.OverBudget:
        raise SymregError(f"the strategy's plays were not all valued within the time limit of "
                          f"{args.time_limit:g} s, and its witness needs that; its file's "
                          "certificate bounds its regret") from None


def _backdrop(path: str):
    """The map a .srg carries in its comments; a damaged one is a warning, and the run is
    drawn without it (``check`` reads the world, not its comments)."""
    from symreg.worlds.mapworld import embedded_map
    try:
        return embedded_map(path)
    except SymregError as error:
        print(f"{error}; the run is drawn without it", file=sys.stderr)
        return None


def _environment(args, spec):
    """--env NAME (or witness), or --set D=V,... with --default: exactly one of them."""
    if (args.env is None) == (args.set is None):
        raise SymregError("give the environment by name (--env NAME, or --env witness) or door "
                          "by door (--set DOOR=open|closed,...)"
                          + (", not both" if args.env is not None else ""))
    if args.env is not None:
        if args.default:
            raise SymregError("--default fills the doors --set does not give; it needs --set")
        return args.env
    assignments: dict[str, str] = {}
    for text in args.set:
        for item in re.findall(r"(?:\{[^}]*\}|[^,{])+", text):
            name, equal, value = item.partition("=")
            if not equal or not name.strip() or not value.strip():
                raise SymregError(f"--set takes NAME=VALUE items separated by commas, not {item!r}")
            if name.strip() in assignments:
                raise SymregError(f"--set gives {name.strip()!r} twice")
            assignments[name.strip()] = value
    return assigned_environment(spec, assignments, args.default)


"""``symreg solve``: a strategy synthesized, its regret and costs printed, the strategy file
written with ``-o``."""

from __future__ import annotations

import json
import sys

from symreg.runtime import deadline
from symreg.runtime.files import write_atomic
from symreg.strategy import dumps
from symreg.outputs.report import format_solution
from symreg.api import solve
from symreg.cli.common import EXIT_ERROR, EXIT_OK, EXIT_UNWINNABLE, anytime, engine_for, load_spec


def solve_command(args) -> int:
    spec = load_spec(args.spec, args)
    engine = engine_for(args, spec)
    solution = solve(spec, args.method, engine, tie_break=args.tie_break, **anytime(args))
    # the strategy file is encoded within --timeout (it may take as long as a solve); only
    # writing it and printing come after
    text = dumps(solution, engine) if args.output and solution.strategy is not None else None
    deadline.finished()
    if solution.winnable and solution.evaluation is None:   # no strategy within the limits
        print(format_solution(solution), file=sys.stderr)
        return EXIT_ERROR
    if text is not None:
        write_atomic(args.output, text)
    if args.json:
        print(json.dumps(solution.to_json(), indent=2))
    else:
        print(format_solution(solution))
    return EXIT_OK if solution.winnable else EXIT_UNWINNABLE

"""One run inside its own process (``python -m symreg.bench --child PARAMS``): generate the
world, solve it, print one JSON line the supervisor reads.

The line holds status, seconds (``Solution.seconds``) and per phase (``stats["phases"]``; for
the explicit engine its arena build and solve), the process's own peak RSS (``ru_maxrss``), peak
BDD nodes, value layers, ``b_method``, regret. A solve that raises is a row too: the sweep goes on.
"""

from __future__ import annotations

import json
import resource
import sys
import time

RESULT_MARK = "SYMREG-BENCH-RESULT "


def child_run(params: dict) -> dict:
    """Generate, solve, measure, in this process."""
    from symreg.api import make_engine
    from symreg.engines.base import Limits
    from symreg.worlds.generate import as_spec, generate, scale_costs

    row: dict = {}
    t0 = time.perf_counter()
    try:
        _preload(params)  # imports (dd.cudd's is not instant) are not the engine's time
        world = generate(params["family"], params["size"], params["doors"], params["seed"])
        spec = as_spec(scale_costs(world, params.get("scale", 1)))
        if params.get("where_possible"):
            spec = spec.where_possible()
        t1 = time.perf_counter()
        engine = make_engine(spec, params["engine"],
                             params["backend"] if params["backend"] != "-" else "cudd")
        solution = engine.solve(params["method"], params.get("tie_break"),
                                Limits(params.get("anytime"), params.get("gap_asked")))
        stats = solution.stats
        phases = stats.get("phases", {})
        ev = solution.evaluation
        row.update(status="ok", seconds=solution.seconds, phases=phases,
                   bdd_nodes=stats.get("bdd_nodes"), layers=stats.get("layers"),
                   b_method=stats.get("b_method"), ties=solution.tie_break,
                   arena_vertices=stats.get("arena_vertices"),
                   winnable=solution.winnable, regret=ev.regret if ev else None,
                   generate_seconds=t1 - t0, **_anytime(solution))
    except MemoryError:
        row.update(status="memory", error="MemoryError")
    except Exception as error:  # reported as a row, not raised: the benchmark goes on
        row.update(status="error", error=f"{type(error).__name__}: {error}"[:300])
    row["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux
    return row


def _anytime(solution) -> dict:
    """What an anytime solve proved, and the strategy's expected cost where there is one."""
    c, e = solution.certificate, solution.expected
    return {"lower_bound": c and c.lower, "gap": c and c.gap, "optimal": c and c.optimal,
            "expected_cost": e and e.value}


def _preload(params: dict) -> None:
    if params["engine"] in ("explicit", "search", "auto"):
        import symreg.engines.explicit  # noqa: F401
        import symreg.engines.search  # noqa: F401
    if params["engine"] != "explicit":
        import symreg.engines.symbolic  # noqa: F401
        if params["backend"] == "cudd":
            import dd.cudd  # noqa: F401
        else:
            import dd.autoref  # noqa: F401


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] != "--child":
        print("usage: python -m symreg.bench --child PARAMS_JSON", file=sys.stderr)
        return 2
    params = json.loads(argv[1])
    if params.get("cpu_limit"):   # set by the supervisor (supervisor.CPU_MARGIN_SECONDS)
        resource.setrlimit(resource.RLIMIT_CPU, (params["cpu_limit"], params["cpu_limit"]))
    row = child_run(params)
    sys.stdout.write(RESULT_MARK + json.dumps(row) + "\n")
    sys.stdout.flush()
    return 0

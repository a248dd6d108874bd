"""``symreg bench``: the scaling benchmark run (or read back from CSV), its table printed and
written beside the CSV, its seconds plotted."""

from __future__ import annotations

from pathlib import Path

from symreg.errors import SymregError
from symreg.runtime.files import write_atomic
from symreg.cli.common import EXIT_OK


def bench_command(args) -> int:
    from symreg.bench import BenchConfig, markdown, read_csv, run_bench, summarize, write_csv

    if args.from_csv:
        rows = read_csv(args.from_csv)
    else:
        config = BenchConfig(args.family, args.sizes, args.doors, args.seeds, args.engines,
                             args.backends, args.methods, args.timeout, args.max_memory,
                             args.paired, args.cost_scales, args.tie_break,
                             args.where_possible, args.time_limit, args.gap)
        if not config.runs():
            raise SymregError("no configuration to run: every door count exceeds what its "
                              "size can hold")
        keep = (lambda done: write_csv(done, args.output)) if args.output else None
        rows = run_bench(config, progress=not args.quiet, on_rows=keep,  # a killed bench keeps
                         jobs=args.jobs, dask=args.dask)                  # the CSV so far
    table = markdown(rows)
    if args.output and not args.from_csv:
        write_atomic(str(Path(args.output).with_suffix(".md")), table)
    if args.plot:
        from symreg.outputs.plot import plot_bench
        plot_bench(summarize(rows), args.plot)
    print(table, end="")
    return EXIT_OK

"""The command line: argument parsing and printing only; every command is a library call."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from symreg import __version__
from symreg.runtime import deadline, memory
from symreg.errors import ResourceLimit, SymregError
from symreg.runtime.files import write_atomic
from symreg.outputs.export import FORMATS, export_to
from symreg.bench import LOCAL
from symreg.worlds.generate import FAMILIES
from symreg.language.parser import load
from symreg.runtime.progress import Progress
from symreg.strategy import read as read_strategy
from symreg.strategy import save
from symreg.bdd.backend import bdd_limit
from symreg.outputs.report import format_comparison, format_run, format_solution, format_summary
from symreg.vocabulary import TIE_BREAKS
from symreg.api import (ENGINES, METHODS, assigned_environment, comparable, compare_rows,
                        make_engine, simulate, simulate_strategy_file, solve)

EXIT_OK, EXIT_UNWINNABLE, EXIT_ERROR = 0, 1, 2
DESCRIPTION = ("Minimum-regret strategies for a robot with a co-safe LTL task in a partly known "
               "map: write the world in a .srg file, then check, solve, simulate, compare and "
               "export. Exit codes: 0 done, 1 no strategy guarantees the task, 2 an error.")


def main(argv: list[str] | None = None) -> int:
    parser = _arguments()
    args = parser.parse_args(argv)
    seconds = getattr(args, "time_limit", None)  # bench has its own per run
    if seconds:
        return deadline.run(lambda: _run(args), seconds, lambda reports: _killed(args, reports))
    return _run(args)


def _run(args) -> int:
    try:
        _check_paths(args)
        limit = None if args.run is _bench else _max_memory(args)  # bench limits each run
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


# ----- input and output files ---------------------------------------------------------------
# Every file argument is declared with `_input` or `_output`; `_check_paths` checks them all
# before a command runs: no output may be an input of the same command or another output.
@dataclass(frozen=True)
class _Output:
    dest: str
    flag: str
    suffixes: tuple[str, ...] = ()     # what the writer produces; another suffix is refused
    companion: str | None = None       # a second file written next to it with this suffix


def _input(p: argparse.ArgumentParser, *flags: str, **options) -> None:
    action = p.add_argument(*flags, **options)
    p.set_defaults(inputs=(p.get_default("inputs") or ()) + ((action.dest, flags[-1]),))


def _output(p: argparse.ArgumentParser, *flags: str, suffixes: tuple[str, ...] = (),
            companion: str | None = None, **options) -> None:
    action = p.add_argument(*flags, **options)
    rule = _Output(action.dest, flags[-1], suffixes, companion)
    p.set_defaults(outputs=(p.get_default("outputs") or ()) + (rule,))


def _paths(value) -> list[str]:
    return [] if value is None else [value] if isinstance(value, str) else list(value)


def _check_paths(args) -> None:
    """Refuse an output that would overwrite an input or another output (after resolving
    symbolic links; hard links too, for files that exist), and a suffix its writer ignores."""
    taken = [(path, f"the input {path}") for dest, _ in getattr(args, "inputs", ())
             for path in _paths(getattr(args, dest))]
    for rule in getattr(args, "outputs", ()):
        for path in _paths(getattr(args, rule.dest)):
            written = [path] + ([str(Path(path).with_suffix(rule.companion))]
                                if rule.companion else [])
            for out in written:
                for other, what in taken:
                    if _same_file(out, other):
                        raise SymregError(f"refusing to write {out} ({rule.flag}): it is "
                                          f"{what}")
                taken.append((out, f"written by {rule.flag} too"))
            suffix = Path(path).suffix.lower()
            if rule.suffixes and suffix not in rule.suffixes:
                raise SymregError(f"{rule.flag} writes {' or '.join(rule.suffixes)} files; "
                                  f"{path} has the suffix {suffix or '(none)'!r}")


def _same_file(a: str, b: str) -> bool:
    if Path(a).resolve() == Path(b).resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist yet
        return False


def _killed(args, reports: list[dict]) -> int | None:
    """The command was stopped inside the BDD package at its time limit: what it finished
    (the rows of ``compare``) is shown here, and its exit code is 0 where that is a usable
    comparison (``_compare``)."""
    if args.run is _compare:
        return _show_comparison(args, reports)
    return None


def _load(path: str, args=None):
    """The spec at ``path``; with ``--where-possible`` in ``args``, its task so."""
    spec = load(path)
    for warning in spec.warnings:
        print(warning.render("warning"), file=sys.stderr)
    return spec.where_possible() if getattr(args, "where_possible", False) else spec


def _check(args) -> int:
    """Every file is checked and reported: its summary, or its error on stderr."""
    results, failed = [], False
    for path in args.specs:
        try:
            results.append({"spec": path, **_load(path).summary()})
        except SymregError as error:
            if len(args.specs) == 1:
                raise
            print(error, file=sys.stderr)
            results.append({"spec": path, "error": str(error)})
            failed = True
            continue
        if not args.json:
            print(format_summary(results[-1]))
    if args.json:
        print(json.dumps(results[0] if len(results) == 1 else results, indent=2))
    return EXIT_ERROR if failed else EXIT_OK


def _dfa(args) -> int:
    print(_load(args.spec).automaton.hoa)
    return EXIT_OK


def _engine(args, spec):
    """The engine the options ask for, with its progress bars and memory limit."""
    return make_engine(spec, args.engine, args.backend, Progress.for_terminal(args.quiet),
                       _max_memory(args), args.reorder)


def _max_memory(args) -> int | None:
    """--max-memory in bytes (outside the engine too: saving a strategy uses its BDDs)."""
    mib = getattr(args, "max_memory", None)
    return int(mib * 2**20) if mib else None


def _solve(args) -> int:
    spec = _load(args.spec, args)
    engine = _engine(args, spec)
    solution = solve(spec, args.method, engine, tie_break=args.tie_break)
    deadline.finished()
    if args.output and solution.strategy is not None:
        save(solution, engine, args.output)
    if args.json:
        print(json.dumps(solution.to_json(), indent=2))
    else:
        print(format_solution(solution))
    return EXIT_OK if solution.winnable else EXIT_UNWINNABLE


def _simulate(args) -> int:
    spec = _load(args.spec, args)
    env = _environment(args, spec)
    if args.strategy:
        run = simulate_strategy_file(spec, env, args.strategy, _engine(args, spec),
                                     args.backend)
        solution = None
    else:
        solution, run = simulate(spec, env, args.method, _engine(args, spec),
                                 tie_break=args.tie_break)
    deadline.finished()
    if run is None:
        print(format_solution(solution), file=sys.stderr)
        return EXIT_UNWINNABLE
    if args.plot:
        from symreg.outputs.plot import plot_run
        method = read_strategy(args.strategy).method if args.strategy else args.method
        plot_run(spec.world, run, args.plot, method=method, backdrop=_backdrop(args.spec))
    if args.json:
        print(json.dumps(run.to_json(), indent=2))
    else:
        print(format_run(run))
    return EXIT_OK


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


def _compare(args) -> int:
    rows, stopped = [], None
    try:
        spec = _load(args.spec, args)
        args.methods = args.methods or list(comparable(spec))
        for row in compare_rows(spec, args.methods, _engine(args, spec),
                                tie_break=args.tie_break):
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
    code = _show_comparison(args, [r.to_json() for r in rows])
    if stopped is not None:
        print(stopped, file=sys.stderr)
    return EXIT_ERROR if code is None else code


def _show_comparison(args, rows: list[dict]) -> int | None:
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


def _export(args) -> int:
    data = export_to(read_strategy(args.strategy), args.format, args.output)
    if data is not None:
        if isinstance(data, bytes):
            sys.stdout.buffer.write(data)
        else:
            sys.stdout.write(data)
    return EXIT_OK


def _view(args) -> int:
    from symreg.outputs.view import write_page

    output = args.output or str(Path(args.strategy).with_suffix(".html"))
    if _same_file(output, args.strategy) or _same_file(output, args.spec):
        raise SymregError(f"refusing to write {output}: it is an input; give -o PAGE.html")
    data = write_page(_load(args.spec), read_strategy(args.strategy), output)
    print(f"wrote {output}: {len(data['tree']['vertices'])} knowledge states of the "
          f"{data['method']} strategy on {data['world']}")
    return EXIT_OK


def _generate(args) -> int:
    from symreg.worlds.generate import generate, scale_costs
    from symreg.language.printer import to_srg

    size = args.rooms if args.family in ("rooms", "building") else args.size
    world = scale_costs(generate(args.family, size, args.doors, args.seed), args.cost_scale)
    _write(args.output, to_srg(world))
    return EXIT_OK


def _import_movingai(args) -> int:
    from symreg.worlds.movingai import import_map, srg_text

    _json_beside(args)
    imported = import_map(args.map, doors=args.doors, seed=args.seed, task=args.task,
                          labels=dict(args.labels), start=args.start, cell_cost=args.cell_cost,
                          narrow=args.narrow, where_possible=not args.must,
                          progress=Progress.for_terminal(args.quiet))
    return _write_import(args, imported, srg_text(imported))


def _import_ros(args) -> int:
    from symreg.worlds.ros import import_ros, srg_text

    _json_beside(args)
    imported, ros = import_ros(args.map, doors=args.doors, seed=args.seed, task=args.task,
                               labels=dict(args.labels), start=args.start,
                               door_width=args.door_width, min_room=args.min_room,
                               unknown=args.unknown, where_possible=not args.must,
                               segment=args.segment, robot_radius=args.robot_radius,
                               per_gap=args.door_per_gap,
                               progress=Progress.for_terminal(args.quiet))
    return _write_import(args, imported, srg_text(imported, ros))


def _json_beside(args) -> None:
    """``import --json`` prints on stdout, where the world goes without ``-o``."""
    if args.json and not args.output:
        raise SymregError("--json prints the import on stdout, where the world goes without "
                          "-o: give -o WORLD.srg too")


def _write_import(args, imported, text: str) -> int:
    """The world (file or stdout), its picture, and the summary and notes on stderr."""
    deadline.finished()
    if args.plot:
        from symreg.outputs.plot import plot_decomposition
        plot_decomposition(imported.decomposition, args.plot,
                           doors={d: n for n, d in imported.door_doorways.items()})
    _write(args.output, text)
    if args.json:
        print(json.dumps(imported.to_json(), indent=2))
    print(imported.summary(), file=sys.stderr)
    for note in imported.notes():
        print(note, file=sys.stderr)
    return EXIT_OK


def _import_ctp(args) -> int:
    from symreg.worlds.ctp import read_graph, srg_text, summary, to_world

    graph = read_graph(args.graph)
    world = to_world(graph, args.task, not args.must, args.rescue)
    _write(args.output, srg_text(world, f"the CTP graph {Path(args.graph).name}"))
    print(summary(world, graph), file=sys.stderr)
    return EXIT_OK


def _generate_delaunay(args) -> int:
    from symreg.worlds.ctp import graph_text, srg_text, to_world
    from symreg.worlds.generate import delaunay

    graph = delaunay(args.nodes, args.uncertain, args.seed)
    source = (f"symreg generate delaunay --nodes {args.nodes} --uncertain {args.uncertain:g} "
              f"--seed {args.seed}")
    if args.format == "graph":
        given = [flag for flag, value in (("--rescue", args.rescue), ("--must", args.must),
                                           ("--task", args.task != "F goal")) if value]
        if given:
            raise SymregError(f"{given[0]} shapes the world, and a .graph file has none: give it "
                              f"to `symreg import ctp` when reading the file")
        _write(args.output, graph_text(graph, (source,)))
    else:
        _write(args.output, srg_text(to_world(graph, args.task, not args.must, args.rescue),
                                     source))
    return EXIT_OK


def _write(output: str | None, text: str) -> None:
    if output:
        write_atomic(output, text)
    else:
        sys.stdout.write(text)


def _ctp_world_options(g: argparse.ArgumentParser) -> None:
    g.add_argument("--rescue", type=_rescue, metavar="COST|sum",
                   help="add an always-open passage from start to goal of this cost (sum: "
                        "every edge's cost together)")
    g.add_argument("--task", default="F goal", metavar="LTL",
                   help='default "F goal" (the goal is the only label)')
    g.add_argument("--must", action="store_true",
                   help="owe the task in every world (default: where possible, since with "
                        "every edge uncertain some worlds have no way to the goal)")


def _rescue(text: str) -> int | str:
    if text == "sum":
        return text
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer cost or `sum`") from None


def _cell(text: str) -> tuple[int, int]:
    row, _, col = text.partition(",")
    if not (row.strip().isdigit() and col.strip().isdigit()):
        raise argparse.ArgumentTypeError(f"{text!r} is not a cell ROW,COL")
    return int(row), int(col)


def _label(text: str) -> tuple[str, tuple[int, int]]:
    name, eq, cell = text.partition("=")
    if not eq or not name.isidentifier():
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=ROW,COL")
    return name, _cell(cell)


def _point(text: str) -> tuple[float, float]:
    x, _, y = text.partition(",")
    try:
        point = float(x), float(y)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a point X,Y (metres)") from None
    if not all(map(math.isfinite, point)):
        raise argparse.ArgumentTypeError(f"{text!r} is not a point X,Y (metres)")
    return point


def _point_label(text: str) -> tuple[str, tuple[float, float]]:
    name, eq, point = text.partition("=")
    if not eq or not name.isidentifier():
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=X,Y")
    return name, _point(point)


def _import_options(g: argparse.ArgumentParser, where: str, label) -> None:
    """The options both map imports share."""
    _output(g, "-o", "--output", metavar="WORLD.srg", help="write here instead of stdout")
    _output(g, "--plot", metavar="FILE.png", suffixes=(".png",),
            help="draw the decomposition: regions, doorways and door names (PNG)")
    g.add_argument("--doors", default="all", metavar="all|N|none",
                   help="how many doorways are unknown doors (default all); the doors of N "
                        "are among those of N+1")
    g.add_argument("--seed", type=int, default=0, metavar="S",
                   help="for the doors picked and the labels not given")
    g.add_argument("--task", default="F goal", metavar="LTL", help='default "F goal"')
    g.add_argument("--must", action="store_true",
                   help="the task must be done in every environment (default: where possible)")
    g.add_argument("--labels", type=label, nargs="+", default=[], metavar=f"NAME={where}",
                   help="label the region of this place with a proposition of the task (its "
                        "others label seeded rooms)")
    g.add_argument("--json", action="store_true",
                   help="print the import as JSON on stdout (needs -o): sizes, labels, and each "
                        "door with the regions it joins and its cells")
    g.add_argument("--quiet", action="store_true", help="no progress bars on stderr")
    g.add_argument("--timeout", type=_positive, metavar="S", dest="time_limit",
                   help="give up (exit 2, no output file) after S seconds")
    g.add_argument("--max-memory", type=_positive, metavar="MiB",
                   help="a limit on the resident memory of the whole process (MiB); "
                        "reaching it is an error (exit 2, no output file)")


def _bench(args) -> int:
    from symreg.bench import BenchConfig, markdown, read_csv, run_bench, summarize, write_csv

    if args.from_csv:
        rows = read_csv(args.from_csv)
    else:
        config = BenchConfig(args.family, args.sizes, args.doors, args.seeds, args.engines,
                             args.backends, args.methods, args.timeout, args.max_memory,
                             args.paired, args.cost_scales, args.tie_break,
                             args.where_possible)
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


def _size(text: str) -> int | str:
    return int(text) if text.isdigit() else text


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number")
    return value


def _count(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of at least 1")
    return int(text)


def _methods(text: str) -> list[str]:
    methods = [m.strip() for m in text.split(",")]
    unknown = [m for m in methods if m not in METHODS]
    if unknown or not methods:
        raise argparse.ArgumentTypeError(f"unknown method {unknown[0] if unknown else text!r}; "
                                         f"choose among {', '.join(METHODS)}")
    if len(set(methods)) < len(methods):
        raise argparse.ArgumentTypeError(f"a method is given twice in {text!r}")
    return methods


def _engine_options(p: argparse.ArgumentParser, method: bool = True) -> None:
    if method:
        p.add_argument("--method", choices=METHODS, default="exact",
                       help="exact: minimum regret (default); paper: the paper's Algorithm 1; "
                            "worst-case: min-max cost; optimistic: unknown doors assumed open")
    p.add_argument("--where-possible", action="store_true",
                   help="owe the task only in the environments that allow it: elsewhere the "
                        "robot stops once it knows (as `task \"...\" where possible`)")
    p.add_argument("--tie-break", choices=TIE_BREAKS, default=None,
                   help="among the strategies attaining the value of exact or worst-case at "
                        "every vertex: the least worst-case cost (default), the least "
                        "best-case cost, or none (the canonical one)")
    p.add_argument("--engine", choices=ENGINES, default="auto",
                   help="auto (default): symbolic where a door is one-way, else the search "
                        "(where hidden facts are sparse in a large map, a first try "
                        "before symbolic)")
    p.add_argument("--backend", choices=("cudd", "autoref"), default="cudd",
                   help="BDD package of the symbolic engine")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bars on stderr")
    p.add_argument("--timeout", type=_positive, metavar="S", dest="time_limit",
                   help="give up (exit 2, no output file) after S seconds")
    p.add_argument("--max-memory", type=_positive, metavar="MiB",
                   help="a limit on the resident memory of the whole process (MiB); "
                        "reaching it is an error (exit 2, no output file)")
    p.add_argument("--reorder", action="store_true",
                   help="CUDD's dynamic variable reordering (fewer nodes, usually slower)")


def _arguments() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="symreg", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"symreg {__version__}")
    sub = parser.add_subparsers(required=True, metavar="COMMAND")

    p = sub.add_parser("check", help="parse, validate and translate specs; print their sizes")
    _input(p, "specs", nargs="+", metavar="SPEC")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=_check)

    p = sub.add_parser("dfa", help="print the task's automaton (HOA)")
    _input(p, "spec", metavar="SPEC")
    p.set_defaults(run=_dfa)

    p = sub.add_parser("solve", help="synthesize a strategy; report its exact regret and costs")
    _input(p, "spec", metavar="SPEC")
    _output(p, "-o", "--output", metavar="STRATEGY", help="write the strategy file (JSON)")
    _engine_options(p)
    p.set_defaults(run=_solve)

    p = sub.add_parser("simulate", help="run the strategy in one environment: a named one, the "
                                        "witness of its regret, or one given door by door")
    _input(p, "spec", metavar="SPEC")
    p.add_argument("--env", metavar="NAME",
                   help="a named environment of the spec, or `witness`: the world where the "
                        "strategy's regret is attained")
    p.add_argument("--set", action="append", metavar="DOOR=open|closed,...",
                   help="an ad-hoc environment: each door open or closed (a pattern region: "
                        "its number or {set}); every fact must be given unless --default")
    p.add_argument("--default", choices=("open", "closed"),
                   help="with --set: the doors it does not give")
    _input(p, "--strategy", metavar="FILE", help="execute this strategy file instead of solving")
    _output(p, "--plot", metavar="FILE", suffixes=(".png",),
            help="draw the run over the map (PNG)")
    _engine_options(p)
    p.set_defaults(run=_simulate)

    p = sub.add_parser("export", help="a strategy file as a decision diagram or raw BDD")
    _input(p, "strategy", metavar="STRATEGY")
    p.add_argument("--format", choices=FORMATS, default="dot")
    _output(p, "-o", "--output", metavar="OUT", help="write here instead of stdout")
    p.set_defaults(run=_export)

    p = sub.add_parser("view", help="a strategy file as one self-contained web page: set "
                                    "the doors, step through the play (docs/view.md)")
    _input(p, "strategy", metavar="STRATEGY")
    _input(p, "--spec", required=True, metavar="SPEC",
           help="the world the strategy was solved for (the file holds its hash, not its map)")
    _output(p, "-o", "--output", metavar="PAGE.html", suffixes=(".html",),
            help="write the page here (default: STRATEGY with the suffix .html)")
    p.set_defaults(run=_view)

    p = sub.add_parser("compare", help="all methods side by side")
    _input(p, "spec", metavar="SPEC")
    _output(p, "--plot", metavar="FILE", suffixes=(".png",),
            help="bar chart of the methods (PNG)")
    p.add_argument("--methods", type=_methods, default=None, metavar="M,...",
                   help=f"the methods to compare, in this order (default {','.join(METHODS)}; "
                        "paper left out for a task where possible)")
    _engine_options(p, method=False)
    p.set_defaults(run=_compare)

    p = sub.add_parser("generate", help="print a generated world (.srg): city grid, rooms, "
                                        "building")
    family = p.add_subparsers(required=True, metavar="FAMILY", dest="family")
    for name, size, size_help, doors_help, text in (
            ("city", "--size", "cells per side (>= 2)", "uncertain streets (at most (N-1)^2)",
             "a size x size street grid with two-way doors; firefighting task"),
            ("rooms", "--rooms", "rooms (>= 1)", "doors among the rooms' passages (at most 3N)",
             "a corridor with one-way rooms whose exits may be doors; task F goal"),
            ("patterns", "--size", "cells per side (>= 2)",
             "cells with three successor patterns each (the doors' place in this family)",
             "the city grid, every street known, some cells' successors hidden patterns"),
            ("building", "--rooms", "rooms (>= 2)", "doors among the rooms' entrances and walls",
             "corridors with rooms off them, metric costs; task F (printer & F kitchen)")):
        g = family.add_parser(name, help=text)
        g.add_argument(size, type=int, required=True, metavar="N", help=size_help)
        g.add_argument("--doors", type=int, required=True, metavar="K", help=doors_help)
        g.add_argument("--seed", type=int, default=0, metavar="S")
        g.add_argument("--cost-scale", type=int, default=1, metavar="F",
                       help="multiply every cost by F (metric distances)")
        _output(g, "-o", "--output", metavar="FILE", help="write here instead of stdout")
        g.set_defaults(run=_generate)
    g = family.add_parser("delaunay", help="the Canadian Traveller benchmark's random graphs: "
                                           "a Delaunay triangulation, every edge uncertain "
                                           "(docs/ctp.md)")
    g.add_argument("--nodes", type=int, required=True, metavar="N", help="points (>= 3)")
    g.add_argument("--uncertain", type=float, default=1.0, metavar="F",
                   help="each edge uncertain with probability F (default 1: every edge)")
    g.add_argument("--seed", type=int, default=0, metavar="S")
    g.add_argument("--format", choices=("srg", "graph"), default="srg",
                   help="a world (default), or the CTP graph format that `import ctp` reads")
    _ctp_world_options(g)
    _output(g, "-o", "--output", metavar="FILE", help="write here instead of stdout")
    g.set_defaults(run=_generate_delaunay)

    p = sub.add_parser("import", help="a world (.srg) from a map file")
    kind = p.add_subparsers(required=True, metavar="FORMAT")
    g = kind.add_parser("movingai", help="a MovingAI grid map: rooms, corridors and doorways "
                                         "(docs/real-maps.md)")
    _input(g, "map", metavar="MAP.map")
    _import_options(g, "ROW,COL", _label)
    g.add_argument("--start", type=_cell, metavar="ROW,COL",
                   help="start in the region of this cell (default: the first free cell)")
    g.add_argument("--cell-cost", type=int, default=10, metavar="C",
                   help="cost of a straight step (a diagonal: C*sqrt(2), rounded; default 10)")
    g.add_argument("--narrow", type=int, default=None, metavar="W",
                   help="free runs of at most W cells are narrow: doorways, corridors (default: "
                        "the largest of 4..1 at which the rooms hold a third of the free cells)")
    g.set_defaults(run=_import_movingai)
    g = kind.add_parser("ros", help="a ROS map_server / Nav2 map (YAML and image): rooms and "
                                    "doorways, in metres (docs/real-maps.md)")
    _input(g, "map", metavar="MAP.yaml")
    _import_options(g, "X,Y", _point_label)
    g.add_argument("--start", type=_point, metavar="X,Y",
                   help="start in the region of this point of the map frame, in metres as RViz "
                        "shows them (write --start=-1.5,2 for a negative X; default: the first "
                        "free cell)")
    g.add_argument("--door-width", type=_positive, default=1.0, metavar="M",
                   help="openings at most M metres wide are doorways (default 1.0)")
    g.add_argument("--min-room", type=float, default=2.5, metavar="M2",
                   help="free pockets of fewer square metres are not rooms (default 2.5)")
    g.add_argument("--segment", choices=("watershed", "discs"), default="watershed",
                   help="how rooms are found: watershed (the free space eroded by the door "
                        "width, split again where it narrows, grown back; the default) or discs "
                        "(cells covered by discs wider than the door width)")
    g.add_argument("--unknown", choices=("wall", "free"), default="wall",
                   help="what unknown cells are (default wall)")
    g.add_argument("--robot-radius", type=float, default=0.1, metavar="M",
                   help="the robot's radius in metres (default 0.1, a TurtleBot3 Burger): free "
                        "space it cannot stand in (specks) and openings narrower than it are "
                        "left out, and the import names them; 0 keeps every free cell")
    g.add_argument("--door-per-gap", action="store_true",
                   help="a door for every gap between two rooms (default: gaps less than "
                        "the door width apart, as around furniture, share one door)")
    g.set_defaults(run=_import_ros)
    g = kind.add_parser("ctp", help="a Canadian Traveller Problem graph: `p V E`, then `e u v p "
                                    "w` per edge (docs/ctp.md)")
    _input(g, "graph", metavar="GRAPH")
    _output(g, "-o", "--output", metavar="WORLD.srg", help="write here instead of stdout")
    _ctp_world_options(g)
    g.set_defaults(run=_import_ctp)

    p = sub.add_parser("bench", help="the scaling benchmark on generated worlds (one subprocess "
                                     "per run); CSV, markdown table, plot")
    p.add_argument("--family", choices=FAMILIES, default="city")
    p.add_argument("--cost-scales", type=int, nargs="+", default=[1], metavar="F",
                   help="run each world with every cost multiplied by each F")
    p.add_argument("--sizes", type=_size, nargs="+", default=[4], metavar="N",
                   help="city side lengths, room counts, or (movingai) maps: names in maps/ "
                        "or paths")
    p.add_argument("--doors", type=int, nargs="+", default=[4], metavar="K")
    p.add_argument("--paired", action="store_true",
                   help="pair --sizes and --doors element-wise instead of running every pair")
    p.add_argument("--seeds", type=int, nargs="+", default=[0], metavar="S")
    p.add_argument("--engines", nargs="+", choices=ENGINES, default=["symbolic"])
    p.add_argument("--backends", nargs="+", choices=("cudd", "autoref"), default=["cudd"])
    p.add_argument("--methods", nargs="+", choices=METHODS, default=["exact"])
    p.add_argument("--tie-break", choices=TIE_BREAKS, default=None,
                   help="for exact and worst-case (default worst-case; the table names the "
                        "tie-break each run applied)")
    p.add_argument("--timeout", type=float, default=300.0, metavar="SECONDS",
                   help="per run (default 300)")
    p.add_argument("--max-memory", type=_positive, default=None, metavar="MiB",
                   help="kill a run whose resident memory exceeds this")
    p.add_argument("--where-possible", action="store_true",
                   help="owe each world's task only where possible (delaunay worlds always do)")
    _output(p, "-o", "--output", metavar="FILE", companion=".md",
            help="write the runs as CSV here and the table next to it (.md)")
    _output(p, "--plot", metavar="PNG", suffixes=(".png",),
            help="plot median seconds against doors")
    _input(p, "--from-csv", nargs="+", metavar="CSV",
           help="do not run: read these CSV files (for the table and --plot)")
    p.add_argument("--jobs", type=_count, default=None, metavar="N",
                   help="N runs at once, each in its own process with its own limits "
                        "(default 1); with --dask and no address, the local cluster's workers")
    p.add_argument("--dask", nargs="?", const=LOCAL, default=None, metavar="ADDRESS",
                   help="run on Dask (pip install 'symreg[dask]'): the scheduler at ADDRESS "
                        "(e.g. tcp://host:8786), or a local cluster when no address is given")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(run=_bench)
    return parser

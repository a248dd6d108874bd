"""The argument table: every command, its options and their help, one builder per command.
Each command's parser names the function that runs it (``run``), and declares its files as
inputs or outputs (``symreg.cli.paths``)."""

from __future__ import annotations

import argparse

from symreg import __version__
from symreg.outputs.export import FORMATS
from symreg.bench import LOCAL
from symreg.worlds.generate import FAMILIES
from symreg.vocabulary import TIE_BREAKS
from symreg.api import ENGINES, METHODS
from symreg.cli.paths import add_input, add_output
from symreg.cli.values import (_cell, _count, _gap, _label, _methods, _point, _point_label, _positive,
                               _rescue, _size)
from symreg.cli.check import check_command
from symreg.cli.dfa import dfa_command
from symreg.cli.solve import solve_command
from symreg.cli.simulate import simulate_command
from symreg.cli.export import export_command
from symreg.cli.view import view_command
from symreg.cli.compare import compare_command
from symreg.cli.generate import delaunay_command, generate_command
from symreg.cli.imports import ctp_command, movingai_command, ros_command
from symreg.cli.bench import bench_command

DESCRIPTION = ("Minimum-regret strategies for a robot with a co-safe LTL task in a partly known "
               "map: write the world in a .srg file, then check, solve, simulate, compare and "
               "export. Exit codes: 0 done, 1 no strategy guarantees the task, 2 an error, 3 an "
               "internal error (a bug in symreg).")


def parser() -> argparse.ArgumentParser:
    """``symreg``'s parser; the commands in the order ``--help`` lists them."""
    top = argparse.ArgumentParser(prog="symreg", description=DESCRIPTION)
    top.add_argument("--version", action="version", version=f"symreg {__version__}")
    sub = top.add_subparsers(required=True, metavar="COMMAND")
    for add in (_check, _dfa, _solve, _simulate, _export, _view, _compare, _generate, _import,
                _bench):
        add(sub)
    return top


def _check(sub) -> None:
    p = sub.add_parser("check", help="parse, validate and translate specs; print their sizes")
    add_input(p, "specs", nargs="+", metavar="SPEC")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=check_command)


def _dfa(sub) -> None:
    p = sub.add_parser("dfa", help="print the task's automaton (HOA)")
    add_input(p, "spec", metavar="SPEC")
    p.set_defaults(run=dfa_command)


def _solve(sub) -> None:
    p = sub.add_parser("solve", help="synthesize a strategy; report its exact regret and costs")
    add_input(p, "spec", metavar="SPEC")
    add_output(p, "-o", "--output", metavar="STRATEGY", help="write the strategy file (JSON)")
    _engine_options(p)
    p.set_defaults(run=solve_command)


def _simulate(sub) -> None:
    p = sub.add_parser("simulate", help="run the strategy in one environment: a named one, the "
                                        "witness of its regret, or one given door by door")
    add_input(p, "spec", metavar="SPEC")
    p.add_argument("--env", metavar="NAME",
                   help="a named environment of the spec, or `witness`: the world where the "
                        "strategy's regret is attained")
    p.add_argument("--set", action="append", metavar="DOOR=open|closed,...",
                   help="an ad-hoc environment: each door open or closed (a pattern region: "
                        "its number or {set}); every fact must be given unless --default")
    p.add_argument("--default", choices=("open", "closed"),
                   help="with --set: the doors it does not give")
    add_input(p, "--strategy", metavar="FILE",
              help="execute this strategy file instead of solving")
    add_output(p, "--plot", metavar="FILE", suffixes=(".png",),
               help="draw the run over the map (PNG)")
    _engine_options(p)
    p.set_defaults(run=simulate_command)


def _export(sub) -> None:
    p = sub.add_parser("export", help="a strategy file as a decision diagram or raw BDD")
    add_input(p, "strategy", metavar="STRATEGY")
    p.add_argument("--format", choices=FORMATS, default="dot")
    add_output(p, "-o", "--output", metavar="OUT", help="write here instead of stdout")
    p.set_defaults(run=export_command)


def _view(sub) -> None:
    p = sub.add_parser("view", help="a strategy file as one self-contained web page: set "
                                    "the doors, step through the play (docs/view.md)")
    add_input(p, "strategy", metavar="STRATEGY")
    add_input(p, "--spec", required=True, metavar="SPEC",
              help="the world the strategy was solved for (the file holds its hash, not its map)")
    add_output(p, "-o", "--output", metavar="PAGE.html", suffixes=(".html",),
               help="write the page here (default: STRATEGY with the suffix .html)")
    p.add_argument("--where-possible", action="store_true",
                   help="the spec's task owed only where possible, as the strategy was solved")
    p.set_defaults(run=view_command)


def _compare(sub) -> None:
    p = sub.add_parser("compare", help="all methods side by side")
    add_input(p, "spec", metavar="SPEC")
    add_output(p, "--plot", metavar="FILE", suffixes=(".png",),
               help="bar chart of the methods (PNG)")
    p.add_argument("--methods", type=_methods, default=None, metavar="M,...",
                   help=f"the methods to compare, in this order (default {','.join(METHODS)}; "
                        "paper left out for a task where possible, and where it has not finished after "
                        "max(5 s, 10 times the others' seconds); named here, it is waited for)")
    _engine_options(p, method=False)
    p.set_defaults(run=compare_command)


def _generate(sub) -> None:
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
        add_output(g, "-o", "--output", metavar="FILE", help="write here instead of stdout")
        g.set_defaults(run=generate_command)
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
    add_output(g, "-o", "--output", metavar="FILE", help="write here instead of stdout")
    g.set_defaults(run=delaunay_command)


def _import(sub) -> None:
    p = sub.add_parser("import", help="a world (.srg) from a map file")
    kind = p.add_subparsers(required=True, metavar="FORMAT")
    _movingai(kind)
    _ros(kind)
    g = kind.add_parser("ctp", help="a Canadian Traveller Problem graph: `p V E`, then `e u v p "
                                    "w` per edge (docs/ctp.md)")
    add_input(g, "graph", metavar="GRAPH")
    add_output(g, "-o", "--output", metavar="WORLD.srg", help="write here instead of stdout")
    _ctp_world_options(g)
    g.set_defaults(run=ctp_command)


def _movingai(kind) -> None:
    g = kind.add_parser("movingai", help="a MovingAI grid map: rooms, corridors and doorways "
                                         "(docs/real-maps.md)")
    add_input(g, "map", metavar="MAP.map")
    _import_options(g, "ROW,COL", _label)
    g.add_argument("--start", type=_cell, metavar="ROW,COL",
                   help="start in the region of this cell (default: the first free cell)")
    g.add_argument("--cell-cost", type=int, default=10, metavar="C",
                   help="cost of a straight step (a diagonal: C*sqrt(2), rounded; default 10)")
    g.add_argument("--narrow", type=int, default=None, metavar="W",
                   help="free runs of at most W cells are narrow: doorways, corridors (default: "
                        "the largest of 4..1 at which the rooms hold a third of the free cells)")
    g.set_defaults(run=movingai_command)


def _ros(kind) -> None:
    g = kind.add_parser("ros", help="a ROS map_server / Nav2 map (YAML and image): rooms and "
                                    "doorways, in metres (docs/real-maps.md)")
    add_input(g, "map", metavar="MAP.yaml")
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
    g.set_defaults(run=ros_command)


def _bench(sub) -> None:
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
    p.add_argument("--engines", nargs="+", choices=ENGINES, default=["symbolic"],
                   help="the engines each world is solved with (default symbolic, unlike "
                        "solve's auto: the benchmark times one engine, not a pick)")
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
    p.add_argument("--time-limit", type=_positive, metavar="S",
                   help="an anytime answer of the exact method after S seconds per run (its "
                        "lower bound and gap in the CSV); keep --timeout above it")
    p.add_argument("--gap", type=_gap, metavar="G",
                   help="an anytime answer once (regret - lower bound) / regret <= G")
    add_output(p, "-o", "--output", metavar="FILE", companion=".md",
               help="write the runs as CSV here and the table next to it (.md)")
    add_output(p, "--plot", metavar="PNG", suffixes=(".png",),
               help="plot median seconds against doors")
    add_input(p, "--from-csv", nargs="+", metavar="CSV",
              help="do not run: read these CSV files (for the table and --plot)")
    p.add_argument("--jobs", type=_count, default=None, metavar="N",
                   help="N runs at once, each in its own process with its own limits "
                        "(default 1); with --dask and no address, the local cluster's workers")
    p.add_argument("--dask", nargs="?", const=LOCAL, default=None, metavar="ADDRESS",
                   help="run on Dask (pip install 'symreg[dask]'): the scheduler at ADDRESS "
                        "(e.g. tcp://host:8786), or a local cluster when no address is given")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(run=bench_command)


def _ctp_world_options(g: argparse.ArgumentParser) -> None:
    g.add_argument("--rescue", type=_rescue, metavar="COST|sum",
                   help="add an always-open passage from start to goal of this cost (sum: "
                        "every edge's cost together)")
    g.add_argument("--task", default="F goal", metavar="LTL",
                   help='default "F goal" (the goal is the only label)')
    g.add_argument("--must", action="store_true",
                   help="owe the task in every world (default: where possible, since with "
                        "every edge uncertain some worlds have no way to the goal)")


def _import_options(g: argparse.ArgumentParser, where: str, label) -> None:
    """The options both map imports share."""
    add_output(g, "-o", "--output", metavar="WORLD.srg", help="write here instead of stdout")
    add_output(g, "--plot", metavar="FILE.png", suffixes=(".png",),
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
    _limits(g)


def _limits(p: argparse.ArgumentParser) -> None:
    """What every long command takes: no progress bars, a hard time and memory limit."""
    p.add_argument("--quiet", action="store_true", help="no progress bars on stderr")
    p.add_argument("--timeout", type=_positive, metavar="S",
                   help="give up (exit 2, no output file) after S seconds")
    p.add_argument("--max-memory", type=_positive, metavar="MiB",
                   help="a limit on the resident memory of the whole process (MiB); "
                        "reaching it is an error (exit 2, no output file)")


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
    _limits(p)
    p.add_argument("--time-limit", type=_positive, metavar="S",
                   help="anytime: after S seconds, the best strategy found (exit 0), its regret "
                        "proven at most what is printed and the least regret at least the "
                        "lower bound (the exact method, where the search solves it)")
    p.add_argument("--gap", type=_gap, metavar="G",
                   help="anytime: stop once (regret - lower bound) / regret is at most G (a "
                        "fraction: 0.05)")
    p.add_argument("--reorder", action="store_true",
                   help="CUDD's dynamic variable reordering (fewer nodes, usually slower)")

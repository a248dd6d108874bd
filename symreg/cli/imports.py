"""``symreg import``: a world (.srg) from a map file: a MovingAI grid, a ROS map, a Canadian
Traveller graph; the summary and notes on stderr, the decomposition drawn with ``--plot``."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from symreg.errors import SymregError
from symreg.runtime import deadline
from symreg.runtime.progress import Progress
from symreg.cli.common import EXIT_OK, write_text


def movingai_command(args) -> int:
    from symreg.worlds.movingai import import_map, srg_text

    _json_beside(args)
    imported = import_map(args.map, doors=args.doors, seed=args.seed, task=args.task,
                          labels=dict(args.labels), start=args.start, cell_cost=args.cell_cost,
                          narrow=args.narrow, where_possible=not args.must,
                          progress=Progress.for_terminal(args.quiet))
    return _write_import(args, imported, srg_text(imported))


def ros_command(args) -> int:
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
    write_text(args.output, text)
    if args.json:
        print(json.dumps(imported.to_json(), indent=2))
    print(imported.summary(), file=sys.stderr)
    for note in imported.notes():
        print(note, file=sys.stderr)
    return EXIT_OK


def ctp_command(args) -> int:
    from symreg.worlds.ctp import read_graph, srg_text, summary, to_world

    graph = read_graph(args.graph)
    world = to_world(graph, args.task, not args.must, args.rescue)
    write_text(args.output, srg_text(world, f"the CTP graph {Path(args.graph).name}"))
    print(summary(world, graph), file=sys.stderr)
    return EXIT_OK

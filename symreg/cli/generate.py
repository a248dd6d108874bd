"""``symreg generate``: a generated world printed as .srg (city grid, rooms, patterns,
building), or a Canadian Traveller benchmark graph (``delaunay``) as a world or a .graph."""

from __future__ import annotations

from symreg.errors import SymregError
from symreg.cli.common import EXIT_OK, write_text


def generate_command(args) -> int:
    from symreg.worlds.generate import generate, scale_costs
    from symreg.language.printer import to_srg

    size = args.rooms if args.family in ("rooms", "building") else args.size
    world = scale_costs(generate(args.family, size, args.doors, args.seed), args.cost_scale)
    write_text(args.output, to_srg(world))
    return EXIT_OK


def delaunay_command(args) -> int:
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
        write_text(args.output, graph_text(graph, (source,)))
    else:
        write_text(args.output, srg_text(to_world(graph, args.task, not args.must, args.rescue),
                                         source))
    return EXIT_OK

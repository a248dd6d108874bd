"""The map imports from Python (``symreg.import_ros``, ``import_movingai``, ``import_ctp``): the
spec that ``symreg.load`` would return for the ``.srg`` the command writes, with the map's
decomposition beside it, so a script can solve the world and still find its rooms and doors
on the map without a file in between.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from symreg.worlds import WHERE_POSSIBLE
from symreg.language.parser import parse
from symreg.model import Spec
from symreg.worlds.grid import Decomposition
from symreg.worlds.mapworld import Backdrop, remember_map


@dataclass(frozen=True)
class MapImport:
    """An imported world: ``spec`` (as ``symreg.load`` reads the ``.srg`` ``text``), the
    ``decomposition`` of its map (None for a graph) and what the command prints on stderr
    (``notes``: the summary first)."""

    spec: Spec
    decomposition: Decomposition | None
    text: str
    notes: list[str] = field(default_factory=list)


def import_ros(path: str | Path, **options) -> MapImport:
    """A ROS map_server map (its YAML); the options of ``symreg.worlds.ros.import_ros``."""
    from symreg.worlds import ros

    imported, grid = ros.import_ros(path, **options)
    return _spec(ros.srg_text(imported, grid), path, imported)


def import_movingai(path: str | Path, **options) -> MapImport:
    """A MovingAI map; the options of ``symreg.worlds.movingai.import_map``."""
    from symreg.worlds import movingai

    imported = movingai.import_map(path, **options)
    return _spec(movingai.srg_text(imported), path, imported)


def import_ctp(path: str | Path, task: str = "F goal", where_possible: bool = WHERE_POSSIBLE,
               rescue: int | str | None = None) -> MapImport:
    """A Canadian Traveller graph (``symreg.worlds.ctp``): no map, so no decomposition."""
    from symreg.worlds import ctp

    graph = ctp.read_graph(path)
    world = ctp.to_world(graph, task, where_possible, rescue)
    text = ctp.srg_text(world, f"the CTP graph {Path(path).name}")
    return MapImport(parse(text, str(path)), None, text, [ctp.summary(world, graph)])


def _spec(text: str, path: str | Path, imported) -> MapImport:
    """The import, its map remembered for the pictures of runs in its world."""
    spec, dec = parse(text, str(path)), imported.decomposition
    remember_map(spec.world, lambda: Backdrop(dec.grid, {a.name: a.cells for a in dec.areas}))
    return MapImport(spec, dec, text, [imported.summary()] + imported.notes())

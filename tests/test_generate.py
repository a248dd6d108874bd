"""World generators (symreg.worlds.generate): valid, deterministic, exact door counts, winnable with every
door closed; the rooms family makes the best response's restriction bind; engines agree on them."""

from __future__ import annotations

import math
import os
from collections import deque

import pytest

from symreg.cli import main
from symreg.errors import SymregError
from symreg.engines.explicit import ExplicitEngine
from symreg.runtime.files import write_atomic
from symreg.worlds.generate import (BUILDING_TASK, as_spec, building, building_capacity, capacity, city,
                             city_capacity, generate, rooms, rooms_capacity)
from symreg.model import World
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from symreg.engines.symbolic import SymbolicEngine
from helpers import binds

CITIES = [(2, 0, 0), (2, 1, 3), (3, 2, 0), (3, 4, 1), (4, 5, 2), (5, 16, 0), (6, 10, 7)]
ROOMS = [(1, 0, 0), (1, 3, 1), (3, 4, 0), (4, 6, 2), (5, 15, 3)]
BUILDINGS = [(2, 0, 0), (3, 1, 1), (5, 5, 2), (9, 13, 3), (20, 30, 4), (64, 140, 5)]


def _all_worlds():
    for size, doors, seed in CITIES:
        yield city(size, doors, seed)
    for n, doors, seed in ROOMS:
        yield rooms(n, doors, seed)
    for n, doors, seed in BUILDINGS:
        yield building(n, doors, seed)


@pytest.mark.parametrize("world", list(_all_worlds()), ids=lambda w: w.name)
def test_round_trip(world):
    text = to_srg(world)
    assert parse(text).world == world
    assert as_spec(world).world == world


@pytest.mark.parametrize("make, args", [(city, (5, 8)), (rooms, (4, 7)), (building, (6, 5))])
def test_deterministic_per_seed(make, args):
    assert make(*args, seed=3) == make(*args, seed=3)
    assert to_srg(make(*args, seed=3)) == to_srg(make(*args, seed=3))
    assert len({to_srg(make(*args, seed=s)) for s in range(5)}) > 1


def test_generators_do_not_touch_the_global_rng():
    import random
    random.seed(1)
    expected = random.random()
    random.seed(1)
    city(6, 10, 4)
    rooms(4, 6, 4)
    building(8, 6, 4)
    assert random.random() == expected


@pytest.mark.parametrize("size, doors, seed", CITIES)
def test_city_shape(size, doors, seed):
    w = city(size, doors, seed)
    assert len(w.regions) == size * size
    assert len(w.doors) == doors
    assert sum(e.door is not None for e in w.edges) == 2 * doors   # two-way: both directions
    assert len(w.edges) == 2 * 2 * size * (size - 1)
    assert w.start == "c0_0" and "base" in w.labels("c0_0")
    assert w.region(f"c{size - 1}_0").at == (size - 1.0, 0.0)
    fires = [r.name for r in w.regions if "fire" in r.labels]
    assert len(fires) == 1 and fires[0] != w.start
    assert sum("extinguisher" in r.labels for r in w.regions) == max(2, size // 4)
    assert all(1 <= e.cost <= 3 for e in w.edges)
    assert {e.name for e in w.environments} == {"all_open", "all_closed", "random"}
    # Every door is revealed at both of its ends.
    for fact in w.facts:
        ends = {x for e in w.edges if e.door == fact.name for x in (e.source, e.target)}
        assert fact.revealed_at == ends
    # The known streets connect every cell, and do so without passing the fire.
    assert _reachable(w, avoid=None) == set(w.region_names)
    assert _reachable(w, avoid=fires[0]) == set(w.region_names) - {fires[0]}


@pytest.mark.parametrize("n, doors, seed", ROOMS)
def test_rooms_shape(n, doors, seed):
    w = rooms(n, doors, seed)
    assert len(w.regions) == 2 * n + 1
    assert len(w.doors) == doors
    assert sum(e.door is not None for e in w.edges) == doors   # one-way doors
    assert {e.name for e in w.environments} == {"all_open", "all_closed", "random"}
    assert "goal" in w.labels(f"h{n}") and w.start == "h0"
    # The corridor alone leads to the goal.
    assert f"h{n}" in _reachable(w, avoid=None)


@pytest.mark.parametrize("n, doors, seed", BUILDINGS)
def test_building_shape(n, doors, seed):
    w = building(n, doors, seed)
    room_names = [r.name for r in w.regions if r.name.startswith("r")]
    assert len(room_names) == n and len(w.doors) == doors
    assert sum(e.door is not None for e in w.edges) == 2 * doors   # two-way doors
    assert w.task == BUILDING_TASK and w.start == "h0_0"
    labels = sorted(label for r in w.regions for label in r.labels)
    assert labels == ["base", "kitchen"] + ["printer"] * min(2, n - 1)
    # metric costs: decimetres between the centres, 2.5 m at least
    for e in w.edges:
        a, b = w.region(e.source).at, w.region(e.target).at
        assert e.cost == round(10 * math.dist(a, b)) >= 25
    # every door is seen from both sides; no door on a corridor
    for fact in w.facts:
        ends = {x for e in w.edges if e.door == fact.name for x in (e.source, e.target)}
        assert fact.revealed_at == ends and any(x.startswith("r") for x in ends)
    # the dense regime: at full capacity most passages are doors
    if doors == building_capacity(n) and n >= 8:
        assert doors > (len(w.edges) // 2) / 2     # of the passages (two edges each)
    # with every door closed the labelled rooms (and every hall) can still be reached
    reach = _reachable(w, avoid=None)
    assert {r.name for r in w.regions if r.labels or r.name.startswith("h")} <= reach


def _reachable(world: World, avoid) -> set[str]:
    """Regions reachable from the start over known edges, never entering ``avoid``."""
    seen, todo = {world.start}, deque([world.start])
    while todo:
        x = todo.popleft()
        for e in world.out_edges[x]:
            if e.door is None and e.target not in seen and e.target != avoid:
                seen.add(e.target)
                todo.append(e.target)
    return seen


def _without_doors(world: World) -> World:
    """The world in which every door is closed, as a known-only world."""
    return World(world.name, world.regions, world.start,
                 tuple(e for e in world.edges if e.door is None), (), (), world.task, ())


@pytest.mark.parametrize("world", [city(2, 1, 0), city(3, 4, 1), city(4, 5, 2), city(5, 3, 3),
                                   rooms(2, 6, 0), rooms(4, 12, 1), rooms(3, 5, 2),
                                   building(3, 1, 0), building(4, 3, 1), building(5, 5, 2)],
                         ids=lambda w: w.name)
def test_winnable_with_every_door_closed(world):
    assert ExplicitEngine(as_spec(_without_doors(world))).winnable
    engine = ExplicitEngine(as_spec(world))
    assert engine.winnable
    solution = engine.solve("exact")
    run = engine.run(solution.strategy, world.environment("all_closed").values, "all_closed")
    assert run.reached


def test_rooms_make_the_restriction_bind():
    assert any(binds(SymbolicEngine(as_spec(rooms(4, 6, seed)))) for seed in range(8))


@pytest.mark.parametrize("world", [city(3, 2, 0), city(3, 4, 1), city(4, 3, 5), city(4, 4, 0),
                                   rooms(3, 4, 3), rooms(4, 6, 3), rooms(4, 6, 5),
                                   building(4, 3, 0), building(6, 4, 1), building(5, 5, 3)],
                         ids=lambda w: w.name)
def test_engines_agree(world):
    spec = as_spec(world)
    explicit = ExplicitEngine(spec).solve("exact")
    symbolic = SymbolicEngine(spec).solve("exact")
    assert explicit.winnable and symbolic.winnable
    assert explicit.evaluation.regret == symbolic.evaluation.regret


def test_a_binding_world_is_among_the_cross_checked():
    assert binds(SymbolicEngine(as_spec(rooms(4, 6, 3))))


@pytest.mark.parametrize("call, message", [
    (lambda: city(1, 0, 0), "size >= 2"),
    (lambda: city(3, 5, 0), "0 to 4 doors"),
    (lambda: city(4, -1, 0), "0 to 9 doors"),
    (lambda: city(4.0, 1, 0), "size must be an integer"),
    (lambda: rooms(0, 0, 0), "at least 1 room"),
    (lambda: rooms(2, 7, 0), "0 to 6 doors"),
    (lambda: building(1, 0, 0), "at least 2 rooms"),
    (lambda: building(4, 4, 0), "0 to 3 doors"),
    (lambda: generate("maze", 3, 1), "unknown world family"),
])
def test_errors(call, message):
    with pytest.raises(SymregError, match=message):
        call()


def test_capacities():
    assert city_capacity(20) == 361 == capacity("city", 20)
    assert rooms_capacity(5) == 15 == capacity("rooms", 5)
    city(4, city_capacity(4), 0)
    rooms(3, rooms_capacity(3), 0)
    # a building's entrances (but the 3 labelled rooms') and walls between rooms
    assert building_capacity(4) == 4 + 2 - 3 == capacity("building", 4)
    building(9, building_capacity(9), 0)


def test_cli_generate(tmp_path, capsys):
    assert main(["generate", "city", "--size", "3", "--doors", "2", "--seed", "1"]) == 0
    assert parse(capsys.readouterr().out).world == city(3, 2, 1)
    out = tmp_path / "r.srg"
    assert main(["generate", "rooms", "--rooms", "3", "--doors", "4", "--seed", "2",
                 "-o", str(out)]) == 0
    assert capsys.readouterr().out == ""
    assert load(out).world == rooms(3, 4, 2)
    assert os.listdir(tmp_path) == ["r.srg"]
    assert main(["generate", "building", "--rooms", "5", "--doors", "2", "--seed", "3"]) == 0
    assert parse(capsys.readouterr().out).world == building(5, 2, 3)
    assert main(["generate", "city", "--size", "3", "--doors", "9"]) == 2
    assert "0 to 4 doors" in capsys.readouterr().err


def test_write_atomic_replaces(tmp_path):
    path = tmp_path / "a.srg"
    write_atomic(path, "one\n")
    write_atomic(path, "two\n")
    assert path.read_text() == "two\n"
    assert os.listdir(tmp_path) == ["a.srg"]
    with pytest.raises(SymregError, match="cannot write"):
        write_atomic(tmp_path / "missing" / "b.srg", "x")


def test_counted_nouns_agree_with_their_number():
    """"1 room has", "1 street", never "1 doors"."""
    with pytest.raises(SymregError, match=r"^1 room has 3 passages that can be doors, so 0 "):
        rooms(1, 9, 0)
    with pytest.raises(SymregError, match=r"^a 2x2 city has 1 street outside a spanning tree"):
        city(2, 5, 0)

"""Strategy files: round trip, execution equals the in-memory strategy, export, refusals."""

from __future__ import annotations

import json
import shutil

import pydot
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from symreg.errors import StrategyFileError
from symreg.engines.explicit import ExplicitEngine
from symreg.outputs.export import export
from symreg.language.parser import load, parse
from symreg.language.printer import to_srg
from symreg.strategy import (Controller, ControllerError, content_digest, dumps, execute,
                             from_nodes, read, to_nodes)
from symreg.engines.symbolic import SymbolicEngine
from symreg.bdd.backend import Backend
from helpers import MOTIVATING, SPECS
from worlds import BINDING, worlds

TRAP = BINDING["trap"] + "environment shut { d closed }\n"


def saved(tmp_path, spec, method="exact", engine_cls=SymbolicEngine):
    engine = engine_cls(spec)
    solution = engine.solve(method)
    path = tmp_path / "strategy.json"
    if solution.strategy is not None:
        path.write_text(dumps(solution, engine))
    return engine, solution, path


def test_round_trip_gives_identical_bdds_and_values(tmp_path):
    engine, solution, path = saved(tmp_path, load(MOTIVATING))
    file = read(path)
    bdd = Backend("autoref")            # another package than the one that wrote it
    bdd.declare(file.doc["layout"]["order"])
    roots = from_nodes(bdd, file.doc["bdd"]["nodes"], file.doc["bdd"]["roots"],
                       file.doc["layout"]["order"])
    assert to_nodes(bdd, roots, file.doc["layout"]["order"]) == (
        file.doc["bdd"]["nodes"], file.doc["bdd"]["roots"])
    assert file.doc["values"]["regret"] == solution.evaluation.regret == 2
    assert file.doc["values"]["worst_case_cost"] == solution.evaluation.worst_case_cost
    assert file.method == "exact"


def test_explicit_and_symbolic_strategies_give_the_same_file(tmp_path):
    spec = load(MOTIVATING)
    _, _, a = saved(tmp_path, spec, engine_cls=SymbolicEngine)
    text = a.read_text()
    _, _, b = saved(tmp_path, spec, engine_cls=ExplicitEngine)
    assert b.read_text() == text


def runs_agree(spec, tmp_path, method):
    engine, solution, path = saved(tmp_path, spec, method)
    if solution.strategy is None:
        return
    for actual in spec.world.all_environments():
        in_memory = engine.run(solution.strategy, actual)
        trail, done, cost = execute(Controller.from_file(path), spec.world, actual)
        assert (tuple(trail), done, cost) == (in_memory.path, in_memory.reached, in_memory.cost)


@pytest.mark.parametrize("path", SPECS, ids=[p.stem for p in SPECS])
@pytest.mark.parametrize("method", ["exact", "paper", "worst-case", "optimistic"])
def test_executing_the_file_equals_the_strategy_on_specs(path, method, tmp_path):
    runs_agree(load(path), tmp_path, method)


@settings(max_examples=60)
@given(st.booleans().flatmap(lambda chain: worlds(max_regions=4, max_doors=3, chain=chain)),
       st.sampled_from(["exact", "optimistic"]))
def test_executing_the_file_equals_the_strategy_on_random_worlds(tmp_path, world, method):
    runs_agree(parse(to_srg(world), "random.srg"), tmp_path, method)


@pytest.mark.parametrize("path", SPECS, ids=[p.stem for p in SPECS])
def test_cli_solve_export_simulate_agree(path, tmp_path, cli):
    out = tmp_path / "strategy.json"
    assert cli("solve", path, "-o", out).code == 0
    for fmt in ("dot", "json", "dddmp"):
        target = tmp_path / f"export.{fmt}"
        assert cli("export", out, "--format", fmt, "-o", target).code == 0
        assert target.stat().st_size > 0
    graphs = pydot.graph_from_dot_file(str(tmp_path / "export.dot"))
    assert graphs and graphs[0].get_nodes()
    labels = " ".join(n.get_label() or "" for n in graphs[0].get_nodes())
    assert "stop" in labels and "go to" in labels
    assert json.loads((tmp_path / "export.json").read_text())["roots"]
    for env in load(path).world.environments:
        direct = cli("simulate", path, "--env", env.name, "--json")
        from_file = cli("simulate", path, "--env", env.name, "--strategy", out, "--json")
        assert direct.code == from_file.code == 0
        assert json.loads(direct.out) == json.loads(from_file.out)


def test_svg_needs_graphviz(tmp_path, cli):
    out = tmp_path / "s.json"
    cli("solve", MOTIVATING, "-o", out)
    result = cli("export", out, "--format", "svg", "-o", tmp_path / "s.svg")
    if shutil.which("dot"):
        assert result.code == 0 and b"<svg" in (tmp_path / "s.svg").read_bytes()
    else:
        assert result.code == 2 and "graphviz" in result.err
        assert not (tmp_path / "s.svg").exists()


def test_exported_diagram_decides_on_the_wall(tmp_path):
    _, _, path = saved(tmp_path, load(MOTIVATING))
    dot = export(read(path), "dot")
    # at r2 the robot goes on to r5 if the wall is open and back to r0 if it is closed
    assert '"wall"' in dot and '"go to r5"' in dot and '"go to r0"' in dot


@pytest.mark.parametrize("damage", ["truncate", "edit node", "edit hash", "version", "not json",
                                    "schema"])
def test_damaged_files_are_refused(tmp_path, cli, damage):
    _, _, path = saved(tmp_path, load(MOTIVATING))
    text = path.read_text()
    doc = json.loads(text)
    if damage == "truncate":
        path.write_text(text[: len(text) // 2])
    elif damage == "edit node":
        doc["bdd"]["nodes"][0][1] = 10 ** 6
        path.write_text(json.dumps(doc))
    elif damage == "edit hash":
        doc["model_hash"] = "0" * 64
        path.write_text(json.dumps(doc))
    elif damage == "version":
        doc["version"] = 99
        path.write_text(json.dumps(doc))
    elif damage == "not json":
        path.write_bytes(b"\x80\x81 binary")
    else:
        del doc["layout"]
        path.write_text(json.dumps(doc))
    result = cli("simulate", MOTIVATING, "--env", "wall", "--strategy", path)
    assert result.code == 2
    assert "Traceback" not in result.err and result.err.count("\n") == 1
    with pytest.raises(StrategyFileError):
        file = read(path)
        file.check_world(load(MOTIVATING).world)
        Controller(file)


def test_a_file_for_another_world_is_refused(tmp_path, cli):
    other = SPECS[0] if SPECS[0] != MOTIVATING else SPECS[-1]
    _, _, path = saved(tmp_path, load(other))
    result = cli("simulate", MOTIVATING, "--env", "wall", "--strategy", path)
    assert result.code == 2 and "another world" in result.err


def edited(path, change, digest: bool) -> None:
    """Apply ``change`` to the file's JSON; with ``digest``, as a careful forger would."""
    doc = json.loads(path.read_text())
    change(doc)
    if digest:
        doc["digest"] = content_digest(doc)
    path.write_text(json.dumps(doc))


@pytest.mark.parametrize("command", ["simulate", "export"])
@pytest.mark.parametrize("change", [
    lambda d: d["regions"][0].__setitem__(0, "lobby"),          # a renamed region
    lambda d: d["values"].__setitem__("regret", 0),             # a better-looking value
])
def test_hand_edits_are_one_sentence(tmp_path, cli, command, change):
    _, _, path = saved(tmp_path, load(MOTIVATING))
    edited(path, change, digest=False)
    argv = (["simulate", MOTIVATING, "--env", "wall", "--strategy", path] if command == "simulate"
            else ["export", path])
    result = cli(*argv)
    assert result.code == 2 and result.out == ""
    assert result.err.count("\n") == 1 and "changed after symreg wrote it" in result.err


@pytest.mark.parametrize("change, problem", [
    (lambda d: d["regions"][0].__setitem__(0, "lobby"), "start"),
    (lambda d: d["regions"].append(["r0", []]), "listed twice"),
    (lambda d: d["facts"][0][3].append("moat"), "revealed at"),
    (lambda d: d["stages"]["step"][0].pop(), "stages"),
    (lambda d: d["stages"].__setitem__("initial", 99), "stages"),
    (lambda d: d["layout"]["x"].pop(), "layout"),
    (lambda d: d["layout"]["order"].pop(), "order"),
    (lambda d: d["bdd"]["nodes"][0].__setitem__(1, 10 ** 6), "node table"),
    (lambda d: d["bdd"]["roots"].pop("stop"), "roots"),
    (lambda d: d["values"].__setitem__("regret", "two"), "values"),
    (lambda d: d.__setitem__("facts", [["wall", "door", "closed", []]]), "facts"),
])
def test_files_are_checked_whole(tmp_path, change, problem):
    """Content that does not fit together is refused even when its digest was recomputed."""
    _, _, path = saved(tmp_path, load(MOTIVATING))
    edited(path, change, digest=True)
    with pytest.raises(StrategyFileError, match=f"is damaged: .*{problem}"):
        read(path)


def test_moves_to_unlisted_regions_are_refused(tmp_path, cli):
    """Six regions take three bits: a move to code 6 or 7 is damage, found when loading."""
    _, _, path = saved(tmp_path, load(MOTIVATING))
    edited(path, lambda d: d["bdd"]["roots"].__setitem__("moves", 1), digest=True)
    for argv in (["export", path], ["simulate", MOTIVATING, "--env", "wall", "--strategy", path]):
        result = cli(*argv)
        assert result.code == 2 and "a move leads to a region it does not list" in result.err


@pytest.fixture(scope="module")
def motivating_file(tmp_path_factory):
    return saved(tmp_path_factory.mktemp("good"), load(MOTIVATING))[2]


@settings(max_examples=200)
@given(st.randoms(use_true_random=False))
def test_forged_files_never_crash(tmp_path, motivating_file, rng):
    """Random edits with a recomputed digest: refused with a StrategyFileError, or read and
    then used (export, controller) without any other exception."""
    spec, good = load(MOTIVATING), motivating_file
    path = tmp_path / "forged.json"

    def mutate(doc):
        node, key = doc, None
        while isinstance(node, (dict, list)) and node:
            key = rng.choice(sorted(node)) if isinstance(node, dict) else rng.randrange(len(node))
            if rng.random() < 0.3 or not isinstance(node[key], (dict, list)) or not node[key]:
                break
            node = node[key]
        node[key] = rng.choice([None, 0, 1, -1, 3, 10 ** 6, "r1", "x", [], {}, [0, 0, 0], 2.5])

    path.write_text(good.read_text())
    edited(path, mutate, digest=True)
    try:
        file = read(path)
    except StrategyFileError as error:
        event("refused")
        assert str(error).startswith(str(path))
        return
    event("read")
    assert export(file, "dot").startswith("digraph")
    world, actual = spec.world, spec.world.environment("wall").values
    try:
        trail, done, cost = execute(Controller(file), world, actual)
    except ControllerError:
        event("controller refuses")
        return
    # whatever the file says, the run is a real walk in the world, and its cost is its own
    assert trail[0] == world.start
    steps = [next(e for e in world.out_edges[a] if e.target == b and world.exists(e, actual))
             for a, b in zip(trail, trail[1:])]
    assert cost == sum(e.cost for e in steps)


def test_a_changed_world_says_what_changed(tmp_path, cli):
    _, _, path = saved(tmp_path, load(MOTIVATING))
    text = MOTIVATING.read_text()
    changed = tmp_path / "motivating.srg"
    changed.write_text(text.replace("door wall : r2 -> r5 cost 2", "door wall : r2 -> r5 cost 7"))
    result = cli("simulate", changed, "--env", "wall", "--strategy", path)
    assert result.code == 2
    assert result.err == (f"the world 'motivating' changed since {path} was made (its edges "
                          "differ); solve it again\n")
    changed.write_text(text.replace('task "F target"', 'task "F target & F base"')
                       .replace("region r1, r2", "region r1, r2, r9"))
    result = cli("simulate", changed, "--env", "wall", "--strategy", path)
    assert result.code == 2 and "(its regions and task differ)" in result.err


def test_controller_refuses_contradictions(tmp_path):
    _, _, path = saved(tmp_path, load(MOTIVATING))
    c = Controller.from_file(path)
    with pytest.raises(ControllerError):
        c.next()                                   # nothing observed yet
    with pytest.raises(ControllerError):
        c.observe("r2")                            # not the start
    c.observe("r0")
    assert c.next() == "r2"
    with pytest.raises(ControllerError):
        c.observe("r1")                            # not where it was sent
    with pytest.raises(ControllerError):
        c.observe("r2")                            # the wall is seen from r2: must be reported
    with pytest.raises(ControllerError):
        c.observe("r2", {"wall": "ajar"})
    with pytest.raises(ControllerError):
        c.observe("r2", {"moat": "open"})
    c.observe("r2", {"wall": "closed"})
    assert c.next() == "r0"
    c.observe("r0")
    assert c.next() == "r1"
    c.observe("r1")
    assert c.next() == "r3"
    with pytest.raises(ControllerError):
        c.observe("r3", {"wall": "open"})          # cannot be seen from r3
    c.observe("r3")
    for region in ("r4", "r5"):
        assert c.next() == region
        c.observe(region)
    assert c.done and c.next() is None


def test_output_equal_to_input_is_refused(tmp_path, cli):
    spec = tmp_path / "m.srg"
    spec.write_text(MOTIVATING.read_text())
    result = cli("solve", spec, "-o", spec)
    assert result.code == 2 and "refusing" in result.err
    assert spec.read_text() == MOTIVATING.read_text()


def test_stuck_optimistic_strategy_has_one_verdict(cli, srg_file, tmp_path):
    spec = srg_file(TRAP)
    solved = cli("simulate", spec, "--env", "shut", "--method", "optimistic")
    strategy = tmp_path / "optimistic.json"
    assert cli("solve", spec, "--method", "optimistic", "-o", strategy).code == 0
    saved = cli("simulate", spec, "--env", "shut", "--strategy", strategy)
    verdict = ("environment shut: path s room: the strategy is stuck in room knowing d "
               "closed: the task is not done\n")
    assert (solved.code, solved.out) == (saved.code, saved.out) == (0, verdict)
    as_json = [json.loads(cli("simulate", spec, "--env", "shut", *how, "--json").out)
               for how in (("--method", "optimistic"), ("--strategy", strategy))]
    assert as_json[0] == as_json[1] and as_json[0]["ending"] in verdict
    dot = cli("export", strategy, "--format", "dot").out
    assert "optimistic strategy, does not guarantee the task" in dot and "None" not in dot


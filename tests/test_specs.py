"""Every shipped spec checks; the firefighting case study has the paper's shape and narrative."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from symreg.model import CLOSED, OPEN
from symreg.language.parser import load

SPECS = sorted((Path(__file__).resolve().parent.parent / "specs").glob("*.srg"))
FIREFIGHTING = Path(__file__).resolve().parent.parent / "specs" / "firefighting.srg"


def test_specs_exist():
    assert {p.name for p in SPECS} >= {"motivating.srg", "firefighting.srg"}


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_spec_checks(cli, path):
    run = cli("check", path)
    assert run.code == 0, run.err
    assert "error" not in run.err and "Traceback" not in run.err
    run = cli("check", "--json", path)
    assert run.code == 0, run.err
    summary = json.loads(run.out)
    for key in ("regions", "edges", "doors", "patterns", "dfa_states", "environments"):
        assert isinstance(summary[key], int), key
    assert summary["regions"] >= 1 and summary["dfa_states"] >= 1


def test_firefighting_shape():
    spec = load(FIREFIGHTING)
    w = spec.world
    assert w.task == "(!fire U extinguisher) & F fire" and w.start == "base"
    names = set(w.region_names)
    assert {"base", "square1", "square2", "square3", "square4", "park1", "park2", "park3",
            "building1", "building2", "building3"} <= names
    assert any(n.startswith("river") for n in names) and any(n.startswith("bridge") for n in names)
    assert all(r.at is not None for r in w.regions)
    assert [r.name for r in w.regions if "fire" in r.labels] == ["square4"]
    assert sorted(r.name for r in w.regions if "extinguisher" in r.labels) == \
        ["park1", "park2", "park3"]
    # Every door leads into or out of a building and is revealed on both of its sides.
    for e in w.edges:
        if e.door is not None:
            assert "building" in e.source or "building" in e.target, e
            assert any(f.source == e.target and f.target == e.source and f.door == e.door
                       for f in w.edges), e
        else:
            assert "building" not in e.source and "building" not in e.target, e


def door_values(world, env: str) -> dict[str, int]:
    values = world.environment(env).values
    return {f.name: v for f, v in zip(world.facts, values) if f.kind == "door"}


def test_firefighting_environments():
    w = load(FIREFIGHTING).world
    into_b3 = next(e.door for e in w.edges if (e.source, e.target) == ("square2", "building3"))
    into_b2 = next(e.door for e in w.edges if (e.source, e.target) == ("park1", "building2"))
    t1, t2 = door_values(w, "T1"), door_values(w, "T2")
    assert set(t1) == set(t2) == {d.name for d in w.doors}
    assert t1[into_b3] == OPEN and t2[into_b3] == CLOSED and t2[into_b2] == OPEN


def test_firefighting_known_detour_wins_with_every_door_closed():
    """With all doors closed a known path still takes an extinguisher, then reaches the fire."""
    w = load(FIREFIGHTING).world
    known: dict[str, set[str]] = {}
    for e in w.edges:
        if e.door is None:
            known.setdefault(e.source, set()).add(e.target)

    def reachable(sources: set[str], avoid: set[str]) -> set[str]:
        seen, todo = set(sources), list(sources)
        while todo:
            for y in known.get(todo.pop(), ()):
                if y not in seen and y not in avoid:
                    seen.add(y)
                    todo.append(y)
        return seen

    fire = {r.name for r in w.regions if "fire" in r.labels}
    extinguishers = {r.name for r in w.regions if "extinguisher" in r.labels}
    before = reachable({w.start}, fire)
    assert before & extinguishers
    assert reachable(before & extinguishers, set()) & fire


def test_firefighting_narrative():
    """The paper's Fig. 3 trajectories, from the minimum-regret strategy (explicit engine)."""
    from symreg.api import simulate

    spec = load(FIREFIGHTING)
    _, t1 = simulate(spec, "T1", engine="explicit")
    _, t2 = simulate(spec, "T2", engine="explicit")
    assert t1.reached and t2.reached
    p1, p2 = list(t1.path), list(t2.path)
    assert p1[0] == p2[0] == "base"
    # First to square2 to look at building3's door, in both worlds.
    assert "square2" in p1 and "square2" in p2
    assert p1.index("square2") < p1.index("building3") < p1.index("park3") < p1.index("square4")
    assert "building3" not in p2
    assert p2.index("square2") < p2.index("park1") < p2.index("building2") < p2.index("square4")
    assert p1[-1] == p2[-1] == "square4"


def spelled_out(world, env) -> str:
    """A named environment as `--set` items (patterns by their set)."""
    return ",".join(f"{f.name}={f.domain[v]}" for f, v in zip(world.facts, env.values))


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_set_equals_the_named_environment(cli, path):
    world = load(path).world
    for env in world.environments:
        named = cli("simulate", path, "--env", env.name, "--json", "--quiet")
        ad_hoc = cli("simulate", path, "--set", spelled_out(world, env), "--json", "--quiet")
        assert named.code == ad_hoc.code == 0, ad_hoc.err
        a, b = json.loads(named.out), json.loads(ad_hoc.out)
        assert b.pop("environment") == spelled_out(world, env)
        a.pop("environment")
        assert a == b


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
@pytest.mark.parametrize("method", ["exact", "worst-case"])
def test_env_witness_replays_the_regret(cli, path, method):
    solved = cli("solve", path, "--method", method, "--json", "--quiet")
    run = cli("simulate", path, "--env", "witness", "--method", method, "--json", "--quiet")
    assert solved.code == run.code == 0
    witness, replay = json.loads(solved.out)["witness"], json.loads(run.out)
    assert (replay["path"], replay["cost"], replay["best_response_cost"]) == (
        witness["path"], witness["cost"], witness["best_response_cost"])
    assert replay["regret"] == json.loads(solved.out)["regret"]


def test_set_default_and_its_errors(cli, tmp_path):
    from symreg.api import assigned_environment
    spec = load(FIREFIGHTING)
    world = spec.world
    env = assigned_environment(spec, {"door_b3_square2": "open"}, "closed")
    assert env.values == tuple(OPEN if f.name == "door_b3_square2" else CLOSED
                               for f in world.facts)
    missing = cli("simulate", FIREFIGHTING, "--set", "door_b3_square2=open", "--quiet")
    assert missing.code == 2 and missing.err.count("\n") == 1
    assert "unset" in missing.err and "--default open|closed" in missing.err
    for argv, words in ((["--set", "door_b3_squar2=open", "--default", "open"], "did you mean"),
                        (["--set", "door_b3_square2=ajar", "--default", "open"], "not 'ajar'"),
                        (["--set", "door_b3_square2"], "NAME=VALUE"),
                        (["--env", "T1", "--set", "door_b3_square2=open"], "not both"),
                        (["--env", "T1", "--default", "open"], "needs --set"),
                        ([], "by name")):
        result = cli("simulate", FIREFIGHTING, *argv, "--quiet")
        assert result.code == 2 and words in result.err and result.err.count("\n") == 1, result
    saved = tmp_path / "s.json"
    assert cli("solve", FIREFIGHTING, "-o", saved, "--quiet").code == 0
    from_file = cli("simulate", FIREFIGHTING, "--env", "witness", "--strategy", saved, "--quiet",
                    "--json")     # the file's strategy valued again: its witness, its regret
    solved = cli("solve", FIREFIGHTING, "--json", "--quiet")
    assert from_file.code == 0
    assert json.loads(from_file.out)["regret"] == json.loads(solved.out)["regret"]
    from_file = cli("simulate", FIREFIGHTING, "--set", "door_b3_square2=open", "--default",
                    "closed", "--strategy", saved, "--quiet")
    assert from_file.code == 0 and "door_b3_square2=open,others closed" in from_file.out


@pytest.mark.parametrize("number", ["²", "1" * 5000])
def test_set_pattern_number_int_cannot_read(cli, srg_file, number):
    """A pattern's number that is digits to ``str.isdigit`` but not to ``int`` (a superscript,
    more digits than Python converts) is a wrong value, not a traceback."""
    path = srg_file("region a, b, c : goal\nstart a\nedge a -> b cost 1\nedge a -> c cost 1\n"
                    'successors a : {b} | {c}\ntask "F goal"\n')
    assert cli("simulate", path, "--set", "a=2", "--quiet").code == 0
    result = cli("simulate", path, "--set", f"a={number}", "--quiet")
    assert result.code == 2 and "'a' has the successor sets {b} | {c}" in result.err

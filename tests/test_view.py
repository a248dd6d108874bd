"""symreg view: the page's plays, checked in a real browser against `simulate --strategy`.

The browser is the system's Chromium driven by Playwright (its own browser download is not
used); where either is missing the browser tests skip and say why. `.ci/run` installs both.
"""

from __future__ import annotations

import random
import shutil
from pathlib import Path

import pytest

from symreg.api import assigned_environment, make_engine, simulate_strategy_file
from symreg.errors import SymregError
from symreg.worlds.generate import generate
from symreg.model import Environment
from symreg.language.parser import load
from symreg.language.printer import to_srg
from symreg.strategy import Controller, read, save
from symreg.outputs.view import page_data, write_page
from worlds import BINDING, TRAP, TWO_DOORS, WAREHOUSE

ROOT = Path(__file__).resolve().parent.parent
from helpers import MOTIVATING  # noqa: E402
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def solved(tmp_path: Path, spec_path: Path, method: str = "exact"):
    """(spec, strategy file path) of the method's strategy, saved."""
    spec = load(spec_path)
    engine = make_engine(spec)
    out = tmp_path / f"{spec_path.stem}-{method}.json"
    save(engine.solve(method), engine, out)
    return spec, out


def spec_file(tmp_path: Path, text: str, name: str) -> Path:
    path = tmp_path / f"{name}.srg"
    has_name = any(line.startswith("world ") for line in text.splitlines())
    path.write_text(text if has_name else f"world {name}\n{text}")
    return path


# ----- without a browser ------------------------------------------------------------------
@pytest.mark.parametrize("text,name", [(None, "motivating"), (TWO_DOORS, "two_doors"),
                                       (TRAP, "trap"), (WAREHOUSE, "warehouse")])
def test_the_witness_is_a_world_where_the_files_regret_is_attained(tmp_path, text, name):
    path = MOTIVATING if text is None else spec_file(tmp_path, text, name)
    spec, strategy = solved(tmp_path, path)
    data = page_data(spec, read(strategy))
    run = simulate_strategy_file(spec, Environment("w", tuple(data["witness"]["values"])),
                                 str(strategy))
    assert run.reached and run.regret == data["witness"]["regret"] == data["values"]["regret"]


def test_a_strategy_that_fails_offers_a_world_where_it_fails(tmp_path):
    spec, strategy = solved(tmp_path, spec_file(tmp_path, BINDING["trap"], "trap"), "optimistic")
    data = page_data(spec, read(strategy))
    run = simulate_strategy_file(spec, Environment("w", tuple(data["witness"]["values"])),
                                 str(strategy))
    assert data["witness"]["regret"] is None and not run.reached


def test_too_many_knowledge_states_is_an_error_with_the_number_and_no_page(tmp_path):
    spec, strategy = solved(tmp_path, MOTIVATING)
    page = tmp_path / "page.html"
    with pytest.raises(SymregError, match="more than 5 knowledge states"):
        write_page(spec, read(strategy), page, limit=5)
    assert not page.exists()
    assert len(page_data(spec, read(strategy), limit=9)["tree"]["vertices"]) == 9


def test_cli_refuses_another_worlds_file_and_writes_nothing(tmp_path, cli):
    _, strategy = solved(tmp_path, MOTIVATING)
    other = spec_file(tmp_path, TWO_DOORS, "two_doors")
    result = cli("view", strategy, "--spec", other, "-o", tmp_path / "p.html")
    assert result.code == 2 and "made for another world" in result.err
    assert "Traceback" not in result.err and not (tmp_path / "p.html").exists()
    result = cli("view", strategy, "--spec", MOTIVATING, "-o", tmp_path / "p.svg")
    assert result.code == 2 and ".html" in result.err


def test_cli_writes_one_file_that_loads_nothing_from_outside(tmp_path, cli):
    _, strategy = solved(tmp_path, MOTIVATING)
    result = cli("view", strategy, "--spec", MOTIVATING)
    page = strategy.with_suffix(".html")
    assert result.code == 0 and page.exists() and str(page) in result.out
    text = page.read_text()
    for outside in ("http://", "https://", " src=", "@import", "url(http"):
        assert outside not in text.replace('xmlns="http://www.w3.org/2000/svg"', "").replace(
            'const SVG = "http://www.w3.org/2000/svg"', "")


# ----- in the browser ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import Error, sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (pip install 'symreg[test]')")
    if not Path(CHROMIUM).exists():
        pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does)")
    with sync_playwright() as p:
        try:
            chromium = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        except Error as error:
            pytest.skip(f"Chromium at {CHROMIUM} does not start: {error.message.splitlines()[0]}")
        yield chromium
        chromium.close()


class Page:
    """One page of `symreg view` open in the browser; every request it makes is recorded."""

    def __init__(self, browser, path: Path):
        self.page = browser.new_page()
        self.requests: list[str] = []
        self.errors: list[str] = []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(path.resolve().as_uri())

    def set_world(self, spec, values) -> None:
        for fact, v in zip(spec.world.facts, values):
            self.page.select_option(f'#facts select[data-fact="{fact.name}"]', str(v))

    def shown(self) -> dict:
        verdict = self.page.locator("#verdict")
        return {"path": tuple(self.page.inner_text("#path").split()),
                **{k: verdict.get_attribute(f"data-{k}")
                   for k in ("ending", "cost", "best", "regret", "why")}}

    def close(self) -> None:
        self.page.close()


def expected(spec, strategy: Path, values) -> dict:
    """What `symreg simulate --strategy` says of this world."""
    run = simulate_strategy_file(spec, Environment("w", tuple(values)), str(strategy))
    return {"path": run.path, "ending": "done" if run.reached else None, "cost": run.cost,
            "best": run.best_response_cost, "regret": run.regret, "why": run.ending}


def check(page: Page, spec, strategy: Path, values) -> None:
    want, got = expected(spec, strategy, values), page.shown()
    assert got["path"] == want["path"]
    if want["ending"] == "done":
        assert (got["ending"], int(got["cost"]), int(got["best"]), int(got["regret"])) == (
            "done", want["cost"], want["best"], want["regret"])
    else:
        assert got["ending"] in ("stopped", "looped") and got["why"] == want["why"]


def test_clicking_a_door_gives_the_play_simulate_gives(browser, tmp_path, cli):
    spec, strategy = solved(tmp_path, MOTIVATING)
    page_path = tmp_path / "page.html"
    assert cli("view", strategy, "--spec", MOTIVATING, "-o", page_path).code == 0
    page = Page(browser, page_path)
    no_wall = spec.world.environment("no_wall").values
    check(page, spec, strategy, no_wall)                      # the first named world
    page.page.click('svg rect.mark[data-fact="wall"]')
    assert page.shown()["path"] == ("r0", "r2", "r0", "r1", "r3", "r4", "r5")
    check(page, spec, strategy, spec.world.environment("wall").values)
    page.page.click("#step")
    page.page.click("#step")
    assert page.page.inner_text("#region") == "r0" and page.page.inner_text("#cost") == "2"
    assert page.page.inner_text("#knows") == "wall closed"
    page.page.click("#back")
    assert page.page.inner_text("#region") == "r2"
    page.page.select_option("#env", label="witness (regret 2 attained)")
    assert page.shown()["regret"] == "2"
    assert page.errors == [] and page.requests == [page_path.resolve().as_uri()]
    page.close()


CITY = to_srg(generate("city", 4, 6, 1))


@pytest.mark.parametrize("text,name,method,dijkstra", [
    (CITY, "city", "exact", True), (WAREHOUSE, "warehouse", "exact", False),
    (TWO_DOORS, "two_doors", "paper", True), (BINDING["two_rooms"], "two_rooms", "exact", False),
    (BINDING["trap"], "trap", "optimistic", False)])
def test_every_world_set_door_by_door_plays_as_simulate(browser, tmp_path, text, name, method,
                                                        dijkstra):
    """Doors and patterns, B by the page's Dijkstra and tabulated (one-way doors, patterns),
    a strategy that gets stuck: the page agrees with `simulate --strategy` in every world (a
    sample of sixteen where there are more)."""
    spec, strategy = solved(tmp_path, spec_file(tmp_path, text, name), method)
    page_path = tmp_path / "page.html"
    assert write_page(spec, read(strategy), page_path)["dijkstra"] == dijkstra
    page = Page(browser, page_path)
    worlds = list(spec.world.all_environments())
    for values in random.Random(0).sample(worlds, min(8, len(worlds))):
        page.set_world(spec, values)
        check(page, spec, strategy, values)
    assert page.errors == []
    page.close()


def test_a_map_from_movingai_is_drawn_on_its_cells(browser, tmp_path, cli):
    srg = tmp_path / "room.srg"
    assert cli("import", "movingai", ROOT / "maps" / "room-64-64-8.map", "--doors", "20",
               "--task", "F p1", "--labels", "p1=50,50", "-o", srg).code == 0
    spec, strategy = solved(tmp_path, srg)
    page_path = tmp_path / "room.html"
    data = write_page(spec, read(strategy), page_path)
    assert data["on_map"] and data["box"] == [-0.5, -0.5, 64, 64] and data["walls"]
    page = Page(browser, page_path)
    door = spec.world.doors[3].name      # named after its cells
    values = assigned_environment(spec, {door: "closed"}, "open").values
    page.page.click("#all-open")
    page.page.click(f'svg rect.mark[data-fact="{door}"]')
    check(page, spec, strategy, values)
    title = page.page.locator(f'svg rect.mark[data-fact="{door}"] title').text_content()
    assert title.startswith(f"{door}: closed")
    assert page.errors == []
    page.close()


# Two ways to the goal, each through a door seen only at its end: where both are closed the
# task cannot be done, and the robot owes it only where possible.
WHERE_POSSIBLE = """\
world where_possible
region a, b, c
region g : goal
start a
edge a <-> b cost 1
edge a <-> c cost 5
door d1 : b -> g cost 1
door d2 : c -> g cost 1
task "F goal" where possible
"""


def test_a_strategy_that_gives_up_where_the_task_is_impossible_says_stopped(browser, tmp_path):
    spec, strategy = solved(tmp_path, spec_file(tmp_path, WHERE_POSSIBLE, "where_possible"))
    page_path = tmp_path / "page.html"
    data = write_page(spec, read(strategy), page_path)
    page = Page(browser, page_path)
    page.page.click("#all-closed")
    got = page.shown()
    run = simulate_strategy_file(spec, Environment("w", (0, 0)), str(strategy))
    assert got["path"] == run.path and got["ending"] == "stopped"
    assert got["why"].startswith(f"stopped in {run.path[-1]} knowing d1 closed, d2 closed")
    assert int(got["regret"]) == run.cost and int(got["best"]) == 0    # B = 0 where impossible
    assert page.page.inner_text("#verdict").startswith(f"stopped in {run.path[-1]} knowing ")
    assert "stopped: stopped" not in page.page.inner_text("#verdict")
    # the witness is where the solver says the regret is attained
    assert data["witness"]["regret"] == data["values"]["regret"] == run.cost
    for values in ((0, 1), (1, 0), (1, 1)):
        page.set_world(spec, values)
        check(page, spec, strategy, values)
    assert page.errors == []
    page.close()


def test_marks_keep_their_size_on_the_screen_as_the_map_is_zoomed(browser, tmp_path, cli):
    srg = tmp_path / "tb3.srg"
    assert cli("import", "ros", ROOT / "maps/ros/turtlebot3_world/map.yaml", "-o", srg).code == 0
    spec, strategy = solved(tmp_path, srg)
    page_path = tmp_path / "tb3.html"
    write_page(spec, read(strategy), page_path)
    page = Page(browser, page_path)
    door = f'svg rect.mark[data-fact="{spec.world.doors[0].name}"]'
    before = page.page.locator(door).bounding_box()
    page.page.fill("#zoom", "4")
    page.page.dispatch_event("#zoom", "input")
    after = page.page.locator(door).bounding_box()
    assert abs(after["width"] - before["width"]) < 1 and before["width"] > 4
    assert page.errors == []
    page.close()


@pytest.mark.parametrize("nodes,tests,table", [(6, 100, True), (7, 0, False), (12, 0, False)])
def test_a_strategy_ending_in_the_rule_plays_as_simulate_at_any_size(browser, tmp_path, nodes,
                                                                     tests, table):
    """An anytime answer: a table near the start and the exploration rule after it (or the
    rule alone). The page holds the table and plays the rule itself, so it is not bounded by
    the rule's plays: in sampled worlds it agrees with `simulate --strategy`, and it offers
    no witness (the file's regret is its certificate's bound)."""
    from symreg.engines.base import Limits
    from symreg.worlds.ctp import to_world
    from symreg.worlds.generate import as_spec, delaunay
    world = to_world(delaunay(nodes, seed=2))
    spec = load(spec_file(tmp_path, to_srg(world), f"graph{nodes}"))
    solution = make_engine(spec, "search").solve("exact", None, Limits(seconds=3, tests=tests))
    assert solution.strategy.rule is not None
    strategy = tmp_path / "strategy.json"
    save(solution, make_engine(spec), strategy)
    page_path = tmp_path / "page.html"
    data = write_page(spec, read(strategy), page_path)
    assert data["witness"] is None and data["rule"] is not None
    vertices = data["tree"]["vertices"]
    assert any(v[1] == -4 for v in vertices)                    # view.py: RULE
    assert any(v[1] >= 0 for v in vertices) == table            # the table's moves before it
    page = Page(browser, page_path)
    rng = random.Random(nodes + tests)
    for _ in range(8):
        values = tuple(rng.choice((0, 1, 1)) for _ in spec.world.facts)
        page.set_world(spec, values)
        check(page, spec, strategy, values)
    # the page's rule against the file's at any vertex, not only those sampled plays reach
    rule, regions = Controller(read(strategy)).rule, len(spec.world.regions)
    for q in {v[2] for v in vertices if v[1] == -4}:
        for _ in range(40):
            known = [rng.choice((None, None, 0, 1)) for _ in spec.world.facts]
            x = rng.randrange(regions)
            want = rule.choose(x, q, sum(1 << i for i, k in enumerate(known) if k is not None),
                               sum(1 << i for i, k in enumerate(known) if k == 1))
            assert page.page.evaluate("([x, q, k]) => ruleMove(x, q, k)", [x, q, known]) == want
    assert page.errors == []
    page.close()

"""What a user trial with real ROS SLAM maps found: the viewer's marks sized from the known
area, a run's plot and the notebook's picture cropped to it and drawn alike, compare's default
leaving out a paper's row that would take far longer than the rest, and smaller wordings."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import pytest

from symreg.runtime import deadline

ROOT = Path(__file__).resolve().parent.parent
MOTIVATING = ROOT / "specs" / "motivating.srg"


# ----- compare: the paper's row within a budget by default -----------------------------------
@pytest.fixture
def slow_paper(monkeypatch):
    """``compare`` as if the paper's method took 3 s (in steps a signal can interrupt), with a
    budget of 0.05 s for it."""
    import symreg.api
    import symreg.cli.compare
    solve = symreg.api.solve

    def paper_takes_long(spec, method, engine, **options):
        if method == "paper":
            for _ in range(30):
                time.sleep(0.1)
        return solve(spec, method, engine, **options)

    monkeypatch.setattr(symreg.api, "solve", paper_takes_long)
    monkeypatch.setattr(symreg.cli.compare, "PAPER_FLOOR", 0.05)
    monkeypatch.setattr(symreg.cli.compare, "PAPER_FACTOR", 0.0)


def test_compare_leaves_out_a_paper_row_that_would_dominate_and_says_so(cli, slow_paper):
    r = cli("compare", MOTIVATING)
    assert r.code == 0, r.err
    assert [line.split()[1] for line in r.out.splitlines()[2:5]] == \
        ["exact", "worst-case", "optimistic"]
    assert "paper" not in r.out
    assert r.err.startswith("paper left out: Algorithm 1 had not finished after 0.05 s")
    assert r.err.rstrip().endswith("--methods exact,worst-case,optimistic,paper waits for it")


def test_compare_waits_for_the_paper_where_the_methods_name_it(cli, slow_paper):
    r = cli("compare", MOTIVATING, "--methods", "exact,paper")
    assert r.code == 0 and r.err == ""
    assert "| paper " in r.out


def test_a_budget_inside_the_timeout_leaves_the_timeout_running():
    with deadline.alarm(60, "outer"):
        with pytest.raises(deadline.OverBudget):
            with deadline.budget(0.01):
                for _ in range(100):
                    time.sleep(0.1)
        assert signal.getitimer(signal.ITIMER_REAL)[0] > 0
        with deadline.budget(120):      # the outer alarm comes first: no budget of its own
            assert signal.getitimer(signal.ITIMER_REAL)[0] <= 60


# ----- smaller: wordings -----------------------------------------------------------------------
def test_benchs_help_says_its_engine_is_not_solves(cli, capsys):
    from symreg.cli.arguments import parser
    bench = parser()._subparsers._group_actions[0].choices["bench"]
    engines = next(a for a in bench._actions if a.dest == "engines")
    assert engines.default == ["symbolic"]
    assert "default symbolic, unlike solve's auto" in engines.help


def test_the_readme_says_what_the_trial_missed():
    text = (ROOT / "README.md").read_text()
    assert "skipped" in text and "Chromium" in text
    assert "symreg.import_ros(" in text.split("## From Python")[1].split("## ")[0]
    assert "ROS" in text.split("## Documentation")[1]


# ----- the import's picture: a figure, and names that do not cover each other --------------------
def test_the_decomposition_is_a_figure_whose_names_do_not_overlap(tmp_path):
    from itertools import combinations

    from matplotlib.figure import Figure

    import symreg
    from symreg.outputs.plot import decomposition_figure, plot_decomposition
    dec = symreg.import_ros(ROOT / "maps/ros/bookstore/map.yaml").decomposition
    fig = decomposition_figure(dec)
    assert isinstance(fig, Figure)
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_bbox_patch().get_window_extent(renderer) for t in fig.axes[0].texts]
    assert boxes and not any(a.overlaps(b) for a, b in combinations(boxes, 2))
    largest = max(dec.areas, key=lambda a: len(a.cells)).name
    assert largest in [t.get_text() for t in fig.axes[0].texts]
    assert plot_decomposition(dec, tmp_path / "d.png").read_bytes()[:4] == b"\x89PNG"


# ----- notebooks: the command line's pictures, on the map; one solve, many runs --------------------
@pytest.fixture
def notebook_figures(monkeypatch):
    """The figures a notebook's results draw."""
    from symreg.outputs import notebook
    figures = []
    for name in ("run_figure", "comparison_figure"):
        real = getattr(notebook, name)
        monkeypatch.setattr(notebook, name, lambda *a, real=real, **kw:
                            figures.append(real(*a, **kw)) or figures[-1])
    return figures


@pytest.fixture(scope="module")
def turtlebot():
    import symreg
    return symreg.import_ros(ROOT / "maps/ros/turtlebot3_world/map.yaml")


def test_a_notebooks_run_is_simulates_plot_on_its_map(cli, tmp_path, notebook_figures, monkeypatch):
    import symreg
    from symreg.outputs.plot import runs
    world = tmp_path / "room.srg"
    assert cli("import", "movingai", ROOT / "maps/room-64-64-16.map", "--doors", "4",
               "--must", "-o", world).code == 0
    plotted = []
    real = runs.run_figure
    monkeypatch.setattr(runs, "run_figure", lambda *a, **kw: plotted.append(real(*a, **kw))
                        or plotted[-1])
    assert cli("simulate", world, "--env", "all_open", "--plot", tmp_path / "r.png").code == 0
    _, run = symreg.simulate(symreg.load(world), "all_open")
    run._repr_html_()
    cli_fig, (nb_fig,) = plotted[0], notebook_figures
    for fig in (cli_fig, nb_fig):
        ax = fig.axes[0]
        assert ax.images and ax.yaxis_inverted()        # the map, rows downwards
    assert nb_fig.get_size_inches().tolist() == cli_fig.get_size_inches().tolist()
    assert nb_fig.axes[0].get_xlim() == cli_fig.axes[0].get_xlim()
    assert nb_fig.texts[0].get_text() == cli_fig.texts[0].get_text()     # the title, whole


def test_an_imported_maps_run_is_drawn_on_the_known_area(turtlebot, notebook_figures):
    import symreg
    _, run = symreg.simulate(turtlebot.spec, "all_open")
    run._repr_html_()
    ax = notebook_figures[0].axes[0]
    assert ax.images and ax.yaxis_inverted()
    (x0, x1), (y1, y0) = ax.get_xlim(), ax.get_ylim()
    assert x1 - x0 < 384 / 2 and y1 - y0 < 384 / 2      # the arena, not the 384 x 384 canvas
    cols = [c for a in turtlebot.decomposition.areas for _, c in a.cells]
    assert x0 <= min(cols) and max(cols) <= x1


def test_simulate_plot_is_cropped_to_the_known_area(cli, tmp_path, monkeypatch):
    from symreg.outputs.plot import runs
    world = tmp_path / "tb3.srg"
    assert cli("import", "ros", ROOT / "maps/ros/turtlebot3_world/map.yaml", "-o", world).code == 0
    plotted = []
    real = runs.run_figure
    monkeypatch.setattr(runs, "run_figure", lambda *a, **kw: plotted.append(real(*a, **kw))
                        or plotted[-1])
    assert cli("simulate", world, "--env", "all_open", "--plot", tmp_path / "r.png").code == 0
    (x0, x1) = plotted[0].axes[0].get_xlim()
    assert x1 - x0 < 384 / 2


def test_a_notebooks_comparison_keeps_its_y_label(notebook_figures):
    import symreg
    room = symreg.import_movingai(ROOT / "maps/room-64-64-16.map", doors=4).spec
    symreg.compare(room, ["exact", "worst-case"])._repr_html_()     # costs of four digits
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    fig, = notebook_figures
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    label = fig.axes[0].yaxis.label
    assert label.get_text()
    box = label.get_window_extent(renderer)
    assert box.x0 >= 0 and box.y0 >= 0 and box.x1 <= fig.bbox.width


def test_simulate_runs_a_solution_without_solving_again(monkeypatch):
    import symreg
    import symreg.api
    spec = symreg.load(MOTIVATING)
    solution, run = symreg.simulate(spec, "wall")

    def no_solve(*args, **kwargs):
        raise AssertionError("solved again")

    monkeypatch.setattr(symreg.api, "solve", no_solve)
    again, other = symreg.simulate(spec, "no_wall", solution=solution)
    assert again is solution and other.environment == "no_wall" and other.reached
    assert symreg.simulate(spec, "wall", solution=solution)[1] == run
    with pytest.raises(symreg.SymregError, match="the solution is of the world 'motivating'"):
        from dataclasses import replace
        symreg.simulate(replace(spec, world=replace(spec.world, name="other")), "wall",
                        solution=solution)


# ----- the viewer on a small arena in a large canvas ---------------------------------------------
def test_the_viewers_marks_are_sized_from_the_known_area_and_do_not_overlap(cli, tmp_path):
    from symreg.api import make_engine
    from symreg.language.parser import load
    from symreg.outputs.view import page_data
    from symreg.strategy import read, save
    srg = tmp_path / "tb3.srg"
    assert cli("import", "ros", ROOT / "maps/ros/turtlebot3_world/map.yaml", "--door-per-gap",
               "-o", srg).code == 0
    spec = load(srg)
    engine = make_engine(spec)
    save(engine.solve("exact"), engine, tmp_path / "tb3.json")
    data = page_data(spec, read(tmp_path / "tb3.json"))
    left, top, width, height = data["box"]
    assert width < 384 / 2 and height < 384 / 2          # the arena, not the canvas
    rows = [r for r, _ in ((y, x) for x, y in data["at"])]
    assert top <= min(rows) and max(rows) <= top + height
    marks, side = data["marks"], data["mark"]
    assert len(marks) == len(spec.world.doors) > 5
    assert all(max(abs(p[0] - q[0]), abs(p[1] - q[1])) >= side
               for i, p in enumerate(marks) for q in marks[i + 1:] if p != q)
    assert 1 <= side <= 0.05 * max(width, height)

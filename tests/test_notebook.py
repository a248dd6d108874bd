"""Results in Jupyter: solutions, runs and comparisons show the terminal's lines and tables as
HTML (with a picture where one helps), and examples/quickstart.ipynb runs top to bottom in a
real kernel, headless."""

from __future__ import annotations

import ast
import base64
import re
from pathlib import Path

import pytest

import symreg
from symreg.outputs.report import format_comparison, format_run, format_solution

ROOT = Path(__file__).resolve().parent.parent
from helpers import MOTIVATING  # noqa: E402
QUICKSTART = ROOT / "examples" / "quickstart.ipynb"
PNG = b"\x89PNG\r\n\x1a\n"


def text_of(html: str) -> str:
    """The words of an HTML fragment, tags dropped, cells and items one per line."""
    html = re.sub(r"<img[^>]*>", "", html)
    return re.sub(r"<[^>]+>", " ", html)


def words(text: str) -> list[str]:
    return text.replace("|", " ").split()


def pictures(html: str) -> list[bytes]:
    return [base64.b64decode(data) for data in
            re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)]


@pytest.fixture(scope="module")
def spec():
    return symreg.load(MOTIVATING)


def test_a_solution_shows_the_terminals_lines(spec):
    solution = symreg.solve(spec)
    html = solution._repr_html_()
    assert words(text_of(html)) == words(format_solution(solution))
    assert "<strong>world motivating, method exact" in html


def test_a_run_shows_its_line_and_its_map(spec):
    _, run = symreg.simulate(spec, "witness")
    html = run._repr_html_()
    assert words(text_of(html)) == words(format_run(run))
    picture, = pictures(html)
    assert picture.startswith(PNG)


def test_a_comparison_shows_the_terminals_table_and_bars(spec):
    rows = symreg.compare(spec, ["exact", "worst-case"])
    html = rows._repr_html_()
    table = format_comparison([r.to_json() for r in rows])
    assert words(text_of(html)) == [w for w in words(table) if set(w) != {"-"}]
    assert html.count("<tr>") == 3 and len(pictures(html)) == 1
    row, = symreg.compare(spec, ["exact"])            # still a list to its old users
    assert row.method == "exact" and isinstance(rows, list)


def test_a_run_without_its_world_is_text_only():
    """A Run made by hand (or by an engine, not the front door) has no map to draw."""
    from symreg.result import Run
    run = Run("e", ("a", "b"), True, 3, 2)
    assert pictures(run._repr_html_()) == [] and "regret 1" in run._repr_html_()


def test_the_quickstart_notebook_runs_top_to_bottom(spec):
    """In CI although it takes a few seconds (a kernel starts and solves): the example must run."""
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    from jupyter_client.manager import start_new_kernel

    notebook = nbformat.read(QUICKSTART, as_version=4)
    try:
        km, kc = start_new_kernel(kernel_name="python3", startup_timeout=60,
                                  cwd=str(QUICKSTART.parent))
    except Exception as error:   # no kernel spec, or the kernel died on start
        pytest.skip(f"a Jupyter kernel cannot start here: {type(error).__name__}: {error}")
    try:
        nbclient.NotebookClient(notebook, km=km, timeout=120).execute()
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    html = [o.data["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    solution = symreg.solve(spec)
    assert len(html) == 3   # the solution, the run in the witness, the comparison
    assert f"regret {solution.regret}" in html[0]
    assert pictures(html[1])[0].startswith(PNG) and pictures(html[2])[0].startswith(PNG)
    regrets = ast.literal_eval(outputs[-1].data["text/plain"])   # the last cell: per method
    assert regrets == {r.method: r.solution.regret for r in symreg.compare(spec)}

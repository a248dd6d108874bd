"""How results show themselves in Jupyter: the lines and tables a user reads in the terminal
(report.py) as HTML, with a picture where one helps: the figures the command line writes
(plot/'s, at their size, shrunk to the cell's width by the browser), a run on its map
(``simulate --plot``), the methods compared (``compare --plot``). Loading this module gives
solutions and runs their view (``result.HTML_VIEWS``); the front door (api.py) loads it."""

from __future__ import annotations

import base64
import io
from html import escape
from typing import TYPE_CHECKING, Sequence

from symreg.outputs.plot import comparison_figure, run_figure
from symreg.outputs.report import comparison_table, format_run, solution_lines
from symreg.result import HTML_VIEWS, Run, Solution
from symreg.worlds.mapworld import map_of

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def solution_html(solution: Solution) -> str:
    head, *details = solution_lines(solution)
    items = "".join(f"<li>{escape(line)}</li>" for line in details)
    return f"<p><strong>{escape(head)}</strong></p>" + (f"<ul>{items}</ul>" if items else "")


def run_html(run: Run) -> str:
    """The run's line; drawn as ``simulate --plot`` draws it when the run knows its world
    (``symreg.simulate``), over the map its file or import carries."""
    text = f"<p>{escape(format_run(run))}</p>"
    if run.world is None:
        return text
    return text + _png(run_figure(run.world, run, actual=run.actual,
                                  backdrop=map_of(run.world)), "the run on its map")


def comparison_html(rows: Sequence) -> str:
    """``compare``'s table, its notes, and its bars (``symreg.api.Comparison`` rows)."""
    table, notes = comparison_table([r.to_json() for r in rows])
    head, *body = table
    html = ("<table><thead><tr>" + "".join(f"<th>{escape(c)}</th>" for c in head)
            + "</tr></thead><tbody>"
            + "".join("<tr>" + "".join(f"<td>{escape(c)}</td>" for c in row) + "</tr>"
                      for row in body)
            + "</tbody></table>" + "".join(f"<p>{escape(note)}</p>" for note in notes))
    if rows:
        html += _png(comparison_figure(rows), "the methods compared")
    return html


def _png(fig: "Figure", alt: str) -> str:
    """The figure as an inline image, at most the cell's width (Agg renders it: no display, the
    user's backend untouched)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=fig.dpi)
    data = base64.b64encode(buffer.getvalue()).decode("ascii")
    return f'<img src="data:image/png;base64,{data}" alt="{alt}" style="max-width:100%"/>'


HTML_VIEWS[Solution] = solution_html
HTML_VIEWS[Run] = run_html

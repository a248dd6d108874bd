"""Pictures, one module per family: a run drawn over its map (``runs``), methods compared
(``comparisons``), a benchmark's seconds against doors (``bench``), what a map import built
(``decomposition``); what they share is ``drawing``. Each ``*_figure`` function returns the
figure (a notebook shows it, a caller may change it); each ``plot_*`` writes it as a PNG.

Headless by construction: the figures are ``matplotlib.figure.Figure`` objects rendered by the
Agg canvas; pyplot is never imported, so no display is needed and the caller's matplotlib
backend is left alone. Every PNG is written atomically: rendered into a temporary file in the
target's directory, then moved over the target with ``os.replace``; on any failure the
temporary file is removed and the target is untouched.
"""

from symreg.outputs.plot.drawing import (CLOSED_C, DPI, RUN_SIZE, crossing, known_area, layout,
                                         leg, passages, save_atomic)
from symreg.outputs.plot.runs import DOOR_NAMES, LARGE, plot_run, run_figure
from symreg.outputs.plot.comparisons import COMPARISON_SIZE, comparison_figure, plot_comparison
from symreg.outputs.plot.bench import BENCH_SIZE, bench_figure, plot_bench
from symreg.outputs.plot.decomposition import decomposition_figure, plot_decomposition

__all__ = ["BENCH_SIZE", "CLOSED_C", "COMPARISON_SIZE", "DOOR_NAMES", "DPI", "LARGE", "RUN_SIZE",
           "bench_figure", "comparison_figure", "crossing", "decomposition_figure",
           "known_area", "layout", "leg", "passages", "plot_bench", "plot_comparison",
           "plot_decomposition", "plot_run", "run_figure", "save_atomic"]

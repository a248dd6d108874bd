"""The scaling benchmark (``symreg bench``): generated worlds (and imported maps: family
``movingai``, whose sizes name maps), one solve per child process.

By job: ``sweep`` (which configurations, in which order), ``child`` (one run inside its own
process: generate, solve, measure, one JSON line), ``supervisor`` (that process watched from
outside: time and memory limits, a row whatever happens), ``schedule`` (runs one after another,
several at once, or on Dask), ``results`` (rows as CSV, written and read back), ``summary``
(medians over seeds as markdown tables). The plot is ``symreg.outputs.plot.plot_bench``. Output of the
package itself: one progress line per run on stderr (a ``tqdm`` bar on a terminal).
"""

from symreg.bench.results import COLUMNS, read_csv, to_csv, write_csv
from symreg.bench.schedule import LOCAL, describe, run_bench
from symreg.bench.summary import markdown, summarize
from symreg.bench.supervisor import run_one
from symreg.bench.sweep import RUN_KEY, BenchConfig

__all__ = ["BenchConfig", "COLUMNS", "LOCAL", "RUN_KEY", "describe", "markdown", "read_csv",
           "run_bench", "run_one", "summarize", "to_csv", "write_csv"]

"""Where the runs of a sweep go: one after another (the default), several at once on this
machine (``jobs``), or on a Dask cluster (``dask``). Each run is ``supervisor.run_one`` wherever
it goes, so each keeps its own child process, time limit and memory limit; the rows come back
in the sweep's order whatever order the runs finish in."""

from __future__ import annotations

import sys
import threading
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from contextlib import ExitStack
from typing import Callable, Iterator, Optional

from symreg.errors import SymregError
from symreg.bench.supervisor import run_one
from symreg.bench.sweep import RUN_KEY, BenchConfig

LOCAL = ""   # dask= this: a local Dask cluster instead of a scheduler's address


def run_bench(config: BenchConfig, progress: bool = True,
              on_rows: Optional[Callable[[list[dict]], None]] = None, jobs: Optional[int] = None,
              dask: Optional[str] = None) -> list[dict]:
    """Every configuration of ``config``, a row each, in run order; a progress line per run on
    stderr as it finishes. ``jobs``: how many runs at once on this machine (None or 1: one after
    another); with ``dask`` (a scheduler's address, or ``LOCAL`` for a cluster of ``jobs``
    workers here, Dask's default when None) the runs go to Dask's workers instead. ``on_rows``
    is called after every run with the rows finished so far, in run order."""
    runs = config.runs()
    limits = (config.timeout, config.memory_limit_mb)
    if dask is not None:
        finished = _on_dask(runs, limits, dask, jobs)
    elif jobs is not None and jobs > 1:
        finished = _in_threads(runs, limits, jobs)
    else:
        finished = ((i, run_one(params, *limits)) for i, params in enumerate(runs))
    rows: list[Optional[dict]] = [None] * len(runs)
    bar = _progress_bar(len(runs)) if progress else None
    for done, (i, row) in enumerate(finished, 1):
        rows[i] = row
        if on_rows:
            on_rows([r for r in rows if r is not None])
        if progress:
            line = f"[{done}/{len(runs)}] {describe(row)}"
            if bar is not None:
                bar.update(1)
                bar.write(line, file=sys.stderr)
            else:
                print(line, file=sys.stderr, flush=True)
    if bar is not None:
        bar.close()
    return rows


def _in_threads(runs: list[dict], limits: tuple, jobs: int) -> Iterator[tuple[int, dict]]:
    """``jobs`` runs at once, each watched by a thread of its own (the solves are processes);
    interrupted, every thread kills its child before the interrupt goes on."""
    stop = threading.Event()
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        pending = {pool.submit(run_one, params, *limits, stop): i for i, params in enumerate(runs)}
        try:
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield pending.pop(future), future.result()
        except BaseException:
            stop.set()
            pool.shutdown(cancel_futures=True)
            raise


def _on_dask(runs: list[dict], limits: tuple, address: str,
             workers: Optional[int]) -> Iterator[tuple[int, dict]]:
    """Each run a Dask task (``run_one`` on a worker, which starts the run's child process
    there). A task whose worker died (Dask's KilledWorker, after its retries) is a failed row."""
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise SymregError("--dask needs Dask: pip install 'symreg[dask]'") from None
    with ExitStack() as stack:
        try:
            if address == LOCAL:
                cluster = stack.enter_context(LocalCluster(
                    n_workers=workers, threads_per_worker=1, dashboard_address=None))
                client = stack.enter_context(Client(cluster))
            else:
                client = stack.enter_context(Client(address))   # Dask's connect timeout
        except OSError as error:   # unreachable, refused, timed out
            raise SymregError(f"cannot reach the Dask scheduler at {address}: {error}") from None
        futures = {client.submit(run_one, params, *limits, pure=False): i
                   for i, params in enumerate(runs)}
        for future in as_completed(futures):
            i = futures[future]
            try:
                row = future.result()
            except Exception as error:   # the worker died, or the task could not run there
                row = _failed(runs[i], f"the Dask task failed: {type(error).__name__}: {error}")
            yield i, row


def _failed(params: dict, reason: str) -> dict:
    """The row of a run that produced none of its own."""
    return dict({k: params.get(k) for k in RUN_KEY}, status="error", error=reason[:300])


def _progress_bar(total: int):
    """A tqdm bar on a terminal; None (plain lines) when tqdm is missing or stderr is a file."""
    if not sys.stderr.isatty():
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, file=sys.stderr, unit="run", leave=False)


def describe(row: dict) -> str:
    """One line for a run."""
    head = (f"{row['family']} size={row['size']} doors={row['doors']} seed={row['seed']} "
            f"{row['engine']}{'/' + row['backend'] if row['backend'] != '-' else ''} "
            f"{row['method']}: {row['status']}")
    if row["status"] == "ok":
        phases = ", ".join(f"{k[6:]} {v:.2f}" for k, v in row.items() if k.startswith("phase_"))
        regret = "-" if row.get("regret") is None else row["regret"]   # as in the tables
        b_method = f", B by {row['b_method']}" if row.get("b_method") else ""
        return (f"{head} {row['seconds']:.2f} s ({phases}), {row['peak_rss_mb']} MiB, "
                f"regret {regret}{b_method}")
    return f"{head} ({row.get('error')})"

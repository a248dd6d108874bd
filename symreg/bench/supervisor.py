"""One run in a child process of its own, watched from outside: its time limit, its memory limit
(its peak RSS read from ``/proc``), and a row whatever happens to it.

A run killed at a limit, or whose process died, is a row with that status and why; the peak RSS
of a killed run is the last one read from ``/proc``. This function is what a sweep schedules,
one at a time, in threads (``--jobs``) or on Dask workers (``--dask``): the limits hold the same
wherever it runs.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import threading
import time
from typing import Optional

from symreg.bench.child import RESULT_MARK
from symreg.bench.sweep import RUN_KEY

POLL_SECONDS = 0.05
CPU_MARGIN_SECONDS = 2   # a child uses one core: its CPU time never passes its wall time


def _peak_rss_mb(pid: int) -> Optional[float]:
    """VmHWM of a live process (Linux), in MiB."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def run_one(params: dict, timeout: float, memory_limit_mb: Optional[float] = None,
            stop: Optional[threading.Event] = None) -> dict:
    """One configuration in a child process: the child's row, or a timeout/memory/error row.
    ``stop`` (set by a sweep that was interrupted) kills the child and raises KeyboardInterrupt."""
    row = {k: params.get(k) for k in RUN_KEY}
    row["load_avg"] = round(os.getloadavg()[0], 2)  # other work on the machine skews times
    # The child's CPU time is capped a little past the time limit: a child whose supervisor
    # died (a Dask worker lost, a local cluster shut down) is stopped by the kernel all the same.
    cpu_limit = math.ceil(timeout) + CPU_MARGIN_SECONDS
    command = [sys.executable, "-m", "symreg.bench", "--child",
               json.dumps(dict(params, cpu_limit=cpu_limit))]
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.perf_counter()
        child = subprocess.Popen(command, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
        killed, peak = None, None
        try:
            while child.poll() is None:
                if stop is not None and stop.is_set():
                    raise KeyboardInterrupt
                elapsed = time.perf_counter() - start
                peak = _peak_rss_mb(child.pid) or peak
                if elapsed > timeout:
                    killed = "timeout"
                elif memory_limit_mb is not None and peak is not None and peak > memory_limit_mb:
                    killed = "memory"
                if killed:
                    child.kill()
                    child.wait()
                    break
                time.sleep(min(POLL_SECONDS * (1 + elapsed), 0.5))
        except BaseException:  # e.g. Ctrl-C: never leave the child running
            child.kill()
            child.wait()
            raise
        wall = time.perf_counter() - start
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read(), err.read()
    row["wall_seconds"] = round(wall, 3)
    row["time_limit"] = timeout
    if killed:
        row.update(status=killed, peak_rss_mb=_round(peak, 1),
                   error=f"killed after {wall:.1f} s" + (
                       f" at {peak:.0f} MiB" if killed == "memory" and peak else ""))
        return row
    result = next((line[len(RESULT_MARK):] for line in reversed(stdout.splitlines())
                   if line.startswith(RESULT_MARK)), None)
    if result is None:
        tail = stderr.strip().splitlines()[-1:] or [f"exit code {child.returncode}"]
        row.update(status="error", peak_rss_mb=_round(peak, 1),
                   error=f"the child died ({child.returncode}): {tail[0]}"[:300])
        return row
    data = json.loads(result)
    phases = data.pop("phases", None) or {}
    data.pop("generate_seconds", None)
    row.update(data)
    for name, seconds in phases.items():
        row[f"phase_{name}"] = round(seconds, 4)
    row["seconds"] = _round(row.get("seconds"), 4)
    row["peak_rss_mb"] = _round(row.get("peak_rss_mb"), 1)
    return row


def _round(x, digits):
    return None if x is None else round(float(x), digits)

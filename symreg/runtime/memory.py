"""``--max-memory`` for the command line: a limit on the process's resident size, in every phase.

The engines' own checks see only part of the work (CUDD's limit covers its node tables, the
search looks at its peak every few thousand tests), so a watchdog thread reads the resident
size from ``/proc`` every few milliseconds. Over the limit, it raises ResourceLimit in the main
thread (a signal: Python runs the handler at the next bytecode, so the command ends as usual,
with its message and no output file). If the main thread is inside one long C call and memory
keeps growing, the watchdog ends the process itself a moment later, exit 2 with the same
sentence; outputs are written by rename (``files.py``), so none is left half written.
The library never uses this module; it is the command line's.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from contextlib import contextmanager
from typing import Iterator, Optional

from symreg.errors import ResourceLimit, SymregError

POLL = 0.005          # seconds between two readings
GRACE = 1.0           # how long the main thread may stay in C code past the limit
_PAGE = os.sysconf("SC_PAGE_SIZE")


def resident() -> int:
    """The process's resident size in bytes (Linux ``/proc/self/statm``)."""
    with open("/proc/self/statm", "rb") as statm:
        return int(statm.read().split()[1]) * _PAGE


def limit_message(max_bytes: int) -> str:
    return (f"the memory limit of {max_bytes / 2**20:g} MiB was reached; raise --max-memory "
            "or try a smaller world")


@contextmanager
def limit(max_bytes: Optional[int]) -> Iterator[None]:
    """Run the block under a limit of ``max_bytes`` resident bytes (None: no limit). A limit
    below what the process already holds is refused before any work."""
    if max_bytes is None:
        yield
        return
    held = resident()
    if max_bytes <= held:
        raise SymregError(f"--max-memory {max_bytes / 2**20:g} MiB is below the "
                          f"{held / 2**20:.0f} MiB that symreg holds before it starts; give "
                          f"more than {held / 2**20:.0f}")
    message = limit_message(max_bytes)
    stop = threading.Event()
    main = threading.main_thread().ident

    def expire(_signal, _frame):
        stop.set()
        raise ResourceLimit(message)

    def watch():
        while not stop.wait(POLL):
            if resident() > max_bytes:
                signal.pthread_kill(main, signal.SIGUSR1)
                if stop.wait(GRACE):
                    return
                print(message, file=sys.stderr, flush=True)
                os._exit(2)

    previous = signal.signal(signal.SIGUSR1, expire)
    watchdog = threading.Thread(target=watch, name="symreg-memory", daemon=True)
    watchdog.start()
    try:
        yield
    finally:
        stop.set()
        watchdog.join()
        signal.signal(signal.SIGUSR1, previous)

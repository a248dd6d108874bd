"""``--timeout`` for the command line: a time limit that holds even inside a long BDD operation.

Python runs a signal handler only between bytecodes, and one CUDD operation on a large world
can take tens of seconds, so an alarm alone overshoots. The command therefore runs in a forked
child: at the limit the child's alarm raises ResourceLimit (the command ends as usual: its
message, the rows ``compare`` finished); if the child is still inside the BDD package a
moment later, the parent kills it and ends the command itself with what the child reported
so far (``report``). A child that has ``finished`` computing, or whose alarm has gone off in
Python, is left to end by itself.
The child writes to the parent's stdout and stderr (through the parent when they are not
files, e.g. captured by a test).
The library never uses this module; it is the command line's.
"""

from __future__ import annotations

import io
import json
import os
import select
import signal
import sys
import time
from contextlib import contextmanager
from typing import Callable, Optional

from symreg.errors import ResourceLimit

_channel: Optional[int] = None   # in the child: the pipe to the parent


def grace(seconds: float) -> float:
    """How long after the limit the parent waits for the child to stop by itself."""
    return max(0.2, 0.02 * seconds)


def run(work: Callable[[], int], seconds: float,
        on_kill: Callable[[list[dict]], Optional[int]], message: Optional[str] = None) -> int:
    """``work()``'s exit code, run in a child under a limit of ``seconds``, ``message`` said
    at the limit (by default ``limit_message``); when the child has to be killed, ``on_kill``
    gets what it reported and gives the exit code (None: 2)."""
    global _channel
    message = message or limit_message(seconds)
    start = time.monotonic()
    read_end, write_end = os.pipe()
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        os.close(read_end)
        _channel = write_end
        if not _on_a_file(sys.stdout):      # e.g. captured by a test: the parent writes it
            sys.stdout = _Relay("out")
        if not _on_a_file(sys.stderr):
            sys.stderr = _Relay("err")
        code = 2
        try:
            with alarm(seconds - (time.monotonic() - start), message):
                code = work()
        except BaseException:   # a bug, not a limit: shown as Python shows it, exit 3
            sys.excepthook(*sys.exc_info())
            code = 3
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)   # no teardown of the BDD managers: the parent is waiting
    os.close(write_end)
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the child's to handle
    try:
        reports, killed = _watch(read_end, pid, start + seconds + grace(seconds))
    finally:
        signal.signal(signal.SIGINT, previous)
        os.close(read_end)
    status = os.waitpid(pid, 0)[1]
    if killed:
        code = on_kill(reports)
        print(message, file=sys.stderr)
        return 2 if code is None else code
    return os.waitstatus_to_exitcode(status)


def _watch(channel: int, pid: int, deadline: float) -> tuple[list[dict], bool]:
    """Read the child's reports until it exits, or kill it at ``deadline`` unless it has
    finished computing: (the reports, whether it was killed)."""
    reports, buffer, finished = [], b"", False
    while True:
        wait = None if finished else max(0.0, deadline - time.monotonic())
        ready, _, _ = select.select([channel], [], [], wait)
        if not ready:
            os.kill(pid, signal.SIGKILL)
            return reports, True
        data = os.read(channel, 1 << 16)
        if not data:
            return reports, False
        buffer += data
        *lines, buffer = buffer.split(b"\n")
        for line in lines:
            message = json.loads(line)
            finished = finished or message.get("finished", False)
            if "report" in message:
                reports.append(message["report"])
            if "out" in message:
                sys.stdout.write(message["out"])
            if "err" in message:
                sys.stderr.write(message["err"])


def report(item: dict) -> None:
    """Tell the parent about a partial result (a no-op without a limit)."""
    _send({"report": item})


def finished() -> None:
    """The result is computed: no alarm, and no kill, while the command writes it."""
    signal.setitimer(signal.ITIMER_REAL, 0)
    _send({"finished": True})


def _send(message: dict) -> None:
    if _channel is not None:
        os.write(_channel, json.dumps(message).encode() + b"\n")


class _Relay(io.TextIOBase):
    """The child's stdout or stderr when the parent's is no file the child can share."""

    def __init__(self, name: str):
        self.name = name

    def write(self, text: str) -> int:
        _send({self.name: text})
        return len(text)


def _on_a_file(stream) -> bool:
    try:
        stream.fileno()
        return True
    except (AttributeError, OSError, io.UnsupportedOperation):
        return False


def limit_message(seconds: float) -> str:
    return f"the time limit of {seconds:g} s was reached"


def _importing(frame) -> bool:
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


AGAIN = 0.05
"""Seconds after which a ``budget`` goes off again until its block is left: raised where Python
ignores an exception (a garbage collector's callback, a ``__del__``), it must not be lost. (An
``alarm`` is not raised again: the command may catch its ResourceLimit and go on to print what
it has, and the parent kills a child that does not stop.)"""


def _raising(error: Callable[[], BaseException], then: Callable[[], None] = lambda: None,
             again: bool = False):
    """A SIGALRM handler that raises ``error()`` after ``then()``, but never inside an import:
    a module interrupted while it initialises is left half made (a Cython one warns), so it
    waits until the import is over. With ``again``, it raises again ``AGAIN`` later where the
    first was ignored (leaving the block turns the timer off)."""
    def expire(_signal, frame):
        if _importing(frame):
            signal.setitimer(signal.ITIMER_REAL, 0.005)
            return
        then()
        if again:
            signal.setitimer(signal.ITIMER_REAL, AGAIN)
        raise error()
    return expire


@contextmanager
def alarm(seconds: float, message: str):
    """ResourceLimit(message) once ``seconds`` have passed (at the next bytecode: see the
    module docstring)."""
    # the child ends by itself now: not killed as it says so
    with _armed(seconds, _raising(lambda: ResourceLimit(message),
                                  lambda: _send({"finished": True}))):
        yield


@contextmanager
def _armed(seconds: float, handler):
    """SIGALRM handled by ``handler`` in ``seconds``; the previous handler back, and the
    timer off, on the way out."""
    previous = signal.signal(signal.SIGALRM, handler)
    signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class OverBudget(Exception):
    """A part of a command took longer than it was given (``budget``); the command goes on."""


@contextmanager
def budget(seconds: float):
    """OverBudget once ``seconds`` have passed, inside ``alarm`` too: the sooner of the two
    goes off, and ``--timeout``'s alarm keeps its own time afterwards."""
    outer = signal.getitimer(signal.ITIMER_REAL)[0]
    if outer and outer <= seconds:      # --timeout comes first: it stops the command
        yield
        return
    start = time.monotonic()
    try:
        with _armed(seconds, _raising(OverBudget, again=True)):
            yield
    finally:
        if outer:
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.monotonic() - start), 1e-3))

"""Progress on stderr for long work: one bar per phase, saying what the phase does and how
far it is: value layers done (with the value reached), fixpoint rounds, the BDD nodes alive,
and for a search the bracket its value is known to lie in and its tests per second. Where the
range of values a phase will cover is known, the bar runs over it; no bar shows a time
remaining, since none of these phases knows how long its next step takes.

Cheap by construction: tqdm redraws at most ten times a second, and the BDD node count (dd
counts CUDD's nodes by scanning its whole unique table) is taken again only after 50 times
as long as the last count took, and at most once a second: under 2 % of the run.

Silent when the user asks (``--quiet``) or when stderr is not a terminal, so logs and pipes
stay clean; the library's default is silence.
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager
from typing import Callable, Optional

NO_ETA = "{desc}: {percentage:3.0f}%|{bar}| [{elapsed}{postfix}]"
COUNTING = "{desc}: {n_fmt}{unit} [{elapsed}, {rate_fmt}{postfix}]"
NODE_SHARE = 50       # a node count is taken again after 50 times the last one's duration
NODE_INTERVAL = 1.0   # and never more often than once a second


class Progress:
    def __init__(self, enabled: bool = False, nodes: Optional[Callable[[], int]] = None,
                 clock: Callable[[], float] = time.perf_counter):
        self.enabled = enabled
        self.nodes = nodes            # the BDD package's live node count, when there is one
        self.clock = clock
        self._bar = None
        self._span: Optional[tuple[int, int]] = None
        self._bracket: Optional[list] = None
        self._count: Optional[int] = None     # the last node count
        self._next_count = 0.0                # when it may be taken again

    @classmethod
    def for_terminal(cls, quiet: bool) -> "Progress":
        return cls(enabled=not quiet and sys.stderr.isatty())

    @contextmanager
    def phase(self, name: str, unit: str = "layers", span: Optional[tuple[int, int]] = None,
              bracket: Optional[tuple[float, float]] = None):
        """A bar for one phase; ``unit`` is what ``layer``/``round`` (or ``tests``) count.
        With ``span`` = (lo, hi), the values the phase's layers will reach, the bar shows the
        value's place in that range instead of a count. With ``bracket`` = (lo, hi), the
        bounds a search narrows (``narrow``), the bar counts ``unit`` and their rate
        (``tests``) and shows the bracket."""
        if not self.enabled:
            yield self
            return
        from tqdm import tqdm
        self._span, self._bracket = span, list(bracket) if bracket is not None else None
        if span is not None:
            self._bar = tqdm(desc=name, total=max(span[1] - span[0], 1), file=sys.stderr,
                             leave=False, bar_format=NO_ETA)
        else:
            self._bar = tqdm(desc=name, unit=f" {unit}", file=sys.stderr, leave=False,
                             bar_format=COUNTING)
        if self._bracket is not None:
            self._bar.set_postfix_str(self._note(self._bracket_text()), refresh=False)
        try:
            yield self
        finally:
            self._bar.close()
            self._bar, self._span, self._bracket = None, None, None

    def layer(self, value) -> None:
        """One more value layer done (``value`` is its value)."""
        if self._bar is None:
            return
        if self._span is not None:
            lo, hi = self._span
            self._bar.set_postfix_str(self._note(f"value {value} of {lo}..{hi}"), refresh=False)
            self._bar.update(min(value - lo, self._bar.total) - self._bar.n)
        else:
            self._bar.set_postfix_str(self._note(f"value {value}"), refresh=False)
            self._bar.update(1)

    def round(self, *_) -> None:
        """One more round of a fixpoint iteration."""
        if self._bar is not None:
            self._bar.set_postfix_str(self._note(""), refresh=False)
            self._bar.update(1)

    def narrow(self, lo: Optional[float] = None, hi: Optional[float] = None) -> None:
        """The search's bracket is now [lo, hi] (a bound not given stays)."""
        if self._bar is None or self._bracket is None:
            return
        self._bracket = [self._bracket[0] if lo is None else lo,
                         self._bracket[1] if hi is None else hi]
        self._bar.set_postfix_str(self._note(self._bracket_text()), refresh=False)
        self._bar.update(0)

    def tests(self, done: int) -> None:
        """``done`` tests so far (the bar's count and rate)."""
        if self._bar is not None:
            self._bar.update(done - self._bar.n)

    def _bracket_text(self) -> str:
        lo, hi = self._bracket
        return f"value in [{_number(lo)}, {_number(hi)}]"

    def _note(self, text: str) -> str:
        if self.nodes is None:
            return text
        now = self.clock()
        if self._count is None or now >= self._next_count:
            self._count = self.nodes()
            took = self.clock() - now
            self._next_count = now + max(NODE_INTERVAL, NODE_SHARE * took)
        return ", ".join(t for t in (text, f"{self._count} BDD nodes") if t)


def _number(x: float) -> str:
    return "inf" if x == float("inf") else f"{x:g}" if isinstance(x, float) else str(x)


SILENT = Progress()

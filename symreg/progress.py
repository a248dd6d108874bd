"""Progress on stderr for long work: one bar per phase, saying what the phase does and how
far it is: value layers done (with the value reached), fixpoint rounds, and the BDD nodes
alive; where the range of values a phase will cover is known, the bar runs over it.

Silent when the user asks (``--quiet``) or when stderr is not a terminal, so logs and pipes
stay clean; the library's default is silence.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Callable, Optional


class Progress:
    def __init__(self, enabled: bool = False, nodes: Optional[Callable[[], int]] = None):
        self.enabled = enabled
        self.nodes = nodes            # the BDD package's live node count, when there is one
        self._bar = None
        self._low = 0

    @classmethod
    def for_terminal(cls, quiet: bool) -> "Progress":
        return cls(enabled=not quiet and sys.stderr.isatty())

    @contextmanager
    def phase(self, name: str, unit: str = "layers", span: Optional[tuple[int, int]] = None):
        """A bar for one phase; ``unit`` is what ``layer``/``round`` count. With ``span`` =
        (lo, hi), the values the phase's layers will reach, the bar shows the value's place
        in that range instead of a count."""
        if not self.enabled:
            yield self
            return
        from tqdm import tqdm
        if span is not None:
            self._low = span[0]
            self._bar = tqdm(desc=name, total=max(span[1] - span[0], 1), unit=" values",
                             file=sys.stderr, leave=False)
        else:
            self._bar = tqdm(desc=name, unit=f" {unit}", file=sys.stderr, leave=False)
        self._span = span
        try:
            yield self
        finally:
            self._bar.close()
            self._bar = None

    def layer(self, value) -> None:
        """One more value layer done (``value`` is its value)."""
        if self._bar is None:
            return
        if self._span is not None:
            self._bar.n = min(value - self._low, self._bar.total)
            self._bar.set_postfix_str(self._note(f"value {value} of {self._span[0]}.."
                                                 f"{self._span[1]}"), refresh=False)
            self._bar.refresh()
        else:
            self._bar.update(1)
            self._bar.set_postfix_str(self._note(f"value {value}"), refresh=False)

    def round(self, *_) -> None:
        """One more round of a fixpoint iteration."""
        if self._bar is not None:
            self._bar.update(1)
            self._bar.set_postfix_str(self._note(""), refresh=False)

    def _note(self, text: str) -> str:
        if self.nodes is None:
            return text
        return ", ".join(t for t in (text, f"{self.nodes()} BDD nodes") if t)


SILENT = Progress()

"""Progress on stderr for long work: one bar per phase, advanced once per value layer.

Silent when the user asks (``--quiet``) or when stderr is not a terminal, so logs and pipes
stay clean; the library's default is silence.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager


class Progress:
    def __init__(self, enabled: bool = False):
        self.enabled = enabled
        self._bar = None

    @classmethod
    def for_terminal(cls, quiet: bool) -> "Progress":
        return cls(enabled=not quiet and sys.stderr.isatty())

    @contextmanager
    def phase(self, name: str):
        if not self.enabled:
            yield self
            return
        from tqdm import tqdm
        self._bar = tqdm(desc=name, unit=" layers", file=sys.stderr, leave=False)
        try:
            yield self
        finally:
            self._bar.close()
            self._bar = None

    def layer(self, value) -> None:
        """One more value layer done (``value`` is its value)."""
        if self._bar is not None:
            self._bar.update(1)
            self._bar.set_postfix_str(f"value {value}", refresh=False)


SILENT = Progress()

"""Typed errors: the library raises them, the command line turns them into messages and exit codes."""

from __future__ import annotations


class SymregError(Exception):
    """Anything the user can fix; the command line prints it in one sentence and exits 2."""


class ModelError(SymregError):
    """A world that breaks a rule of the model (built from Python, so without a file position)."""


class SpecError(SymregError):
    """An error in a ``.srg`` file, located at ``path:line:column`` (both 1-based)."""

    def __init__(self, message: str, path: str, line: int, column: int, source_line: str = ""):
        self.message, self.path, self.line, self.column = message, path, line, column
        self.source_line = source_line
        super().__init__(self.render())

    def render(self) -> str:
        text = f"{self.path}:{self.line}:{self.column}: error: {self.message}"
        if self.source_line:
            # one character per column (tabs and unprintable ones shown as one), and a window
            # of at most 120 columns around the spot on very long lines
            shown = "".join(c if c.isprintable() else " " if c == "\t" else "?"
                            for c in self.source_line)
            first = max(0, self.column - 80)
            text += f"\n    {shown[first:first + 120]}\n    {' ' * (self.column - 1 - first)}^"
        return text


class FileError(SymregError):
    """A file that cannot be read at all: ``path: error: message``, no position."""

    def __init__(self, message: str, path: str):
        self.message, self.path = message, path
        super().__init__(f"{path}: error: {message}")


class StrategyFileError(SymregError):
    """A strategy file that is not ours, not for this world, or damaged."""


class ResourceLimit(SymregError):
    """A time or memory limit the user set was reached."""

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

    def render(self, severity: str = "error") -> str:
        text = f"{self.path}:{self.line}:{self.column}: {severity}: {self.message}"
        if self.source_line:
            printable = self.source_line.expandtabs(1)[:200]
            text += f"\n    {printable}\n    {' ' * (self.column - 1)}^"
        return text


class StrategyFileError(SymregError):
    """A strategy file that is not ours, not for this world, or damaged."""


class ResourceLimit(SymregError):
    """A time or memory limit the user set was reached."""

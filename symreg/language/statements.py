"""A ``.srg`` file as statement records: what the parser yields and the checker reads.

Names and numbers stay lark tokens (strings that know their line and column), so that every
check can point at the spot; ``Source`` keeps the file's lines to quote under a message.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple, Optional, Union

from symreg.errors import SpecError
from symreg.language.facts import DoorValue

if TYPE_CHECKING:
    from lark import Token


class WorldDecl(NamedTuple):
    keyword: Token
    name: Token


class RegionDecl(NamedTuple):
    keyword: Token
    names: tuple[Token, ...]
    labels: tuple[Token, ...]
    at: Optional[tuple[Token, Token]]


class StartDecl(NamedTuple):
    keyword: Token
    region: Token


class DoorDecl(NamedTuple):
    """What a ``door`` line says of its door besides the passage it gates."""

    name: Token
    p_closed: Optional[Token]
    seen_at: tuple[Token, ...]


class EdgeDecl(NamedTuple):
    """An ``edge`` line, or a ``door`` line's passage (``door`` set)."""

    keyword: Token
    source: Token
    target: Token
    two_way: bool
    cost: Optional[Token]
    door: Optional[DoorDecl]


class OptionDecl(NamedTuple):
    brace: Token
    regions: tuple[Token, ...]


class SuccessorsDecl(NamedTuple):
    keyword: Token
    region: Token
    options: tuple[OptionDecl, ...]


class TaskDecl(NamedTuple):
    keyword: Token
    formula: Token   # with its quotes, so that columns inside it can be counted
    where_possible: bool


class Assignment(NamedTuple):
    """One fact of an environment: a door's value, or a pattern's number (a token) or set."""

    fact: Token
    value: Union[DoorValue, Token, OptionDecl]


class EnvironmentDecl(NamedTuple):
    keyword: Token
    name: Token
    default: Optional[DoorValue]
    assignments: tuple[Assignment, ...]


Statement = Union[WorldDecl, RegionDecl, StartDecl, EdgeDecl, SuccessorsDecl, TaskDecl,
                  EnvironmentDecl]


class Source:
    """A file's path and lines, for messages that quote the line (CRLF files too)."""

    def __init__(self, text: str, path: str):
        self.text, self.path = text, path
        self.lines = [line.removesuffix("\r") for line in text.split("\n")]

    def error(self, message: str, line: int, column: int) -> SpecError:
        source = self.lines[line - 1] if 0 < line <= len(self.lines) else ""
        return SpecError(message, self.path, line, column, source)

"""Reading ``.srg`` files (docs/language.md): lark's LALR parser turns the text into statement
records (``statements.py``), which the checker (``checker.py``) turns into a ``Spec``.

Every error is a ``SpecError`` at file:line:column. The library never writes to the terminal.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

import lark
from lark import Token, Transformer, v_args

from symreg.language.checker import check
from symreg.errors import FileError, SpecError
from symreg.language.facts import DoorValue
from symreg.model import Spec
from symreg.language.statements import (Assignment, DoorDecl, EdgeDecl, EnvironmentDecl,
                                        OptionDecl, RegionDecl, Source, StartDecl, Statement,
                                        SuccessorsDecl, TaskDecl, WorldDecl)

TERMINAL_WORDS = {"NAME": "a name", "INT": "an integer", "NUMBER": "a number",
                  "STRING": 'a quoted formula ("...")', "_NL": "end of line", "$END": "end of file"}


def load(path: str | Path) -> Spec:
    """Read and check one ``.srg`` file (one that cannot be read: FileError, no position)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise FileError(f"cannot read the file: {error.strerror}", str(path)) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b"\n") + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        raise SpecError("the file is not valid UTF-8 text", str(path), line, column) from None
    return parse(text, str(path), default_name=path.stem)


def parse(text: str, path: str = "<string>", default_name: str = "world") -> Spec:
    """Parse ``.srg`` text; ``path`` is only used in messages. A UTF-8 byte order mark is
    skipped (editors hide it, so columns are counted without it)."""
    source = Source(text.removeprefix("\ufeff"), path)
    return check(_statements(source), source, default_name)


def _statements(source: Source) -> list[Statement]:
    """The file's statements in file order, or its first syntax error."""
    text = source.text
    try:
        return _parser().parse(text if text.endswith("\n") else text + "\n")
    except lark.exceptions.VisitError as error:   # raised while lark builds its grammar, e.g.
        raise _cause(error) from None                # --timeout's alarm: not a syntax error
    except lark.exceptions.LarkError as error:
        raise _syntax_error(source, error) from None


def _grammar_text() -> str:
    """The installed copy of grammar/srg.lark, or the source tree's when run from a checkout."""
    try:
        return resources.files("symreg.grammar").joinpath("srg.lark").read_text()
    except ModuleNotFoundError:
        return (Path(__file__).resolve().parents[2] / "grammar" / "srg.lark").read_text()


@lru_cache(maxsize=1)
def _parser() -> lark.Lark:
    return lark.Lark(_grammar_text(), parser="lalr", lexer="contextual", transformer=_Records())


@v_args(inline=True)
class _Records(Transformer):
    """One record per statement, built while parsing (each method is a rule of
    grammar/srg.lark, its arguments the rule's children; ``None`` for an optional part left
    out, punctuation taken and dropped)."""

    def start(self, *statements):
        return list(statements)

    def world(self, keyword, name):
        return WorldDecl(keyword, name)

    def region(self, keyword, names, _colon, labels, at):
        return RegionDecl(keyword, names, labels or (), at)

    def at(self, _at, _lpar, x, _comma, y, _rpar):
        return x, y

    def start_region(self, keyword, region):
        return StartDecl(keyword, region)

    def edge(self, keyword, source, two_way, target, cost):
        return EdgeDecl(keyword, source, target, two_way, cost, None)

    def door(self, keyword, name, _colon, source, two_way, target, cost, p_closed, seen_at):
        return EdgeDecl(keyword, source, target, two_way, cost,
                        DoorDecl(name, p_closed, seen_at or ()))

    def arrow(self, token):
        return token.type == "TWOWAY"

    def cost(self, _cost, number):
        return number

    def seen(self, _seen, _at, names):
        return names

    def chance(self, _closed, _with, _probability, number):
        return number

    def successors(self, keyword, region, _colon, *options):
        return SuccessorsDecl(keyword, region, options[::2])

    def option(self, brace, names, _close):
        return OptionDecl(brace, names or ())

    def task(self, keyword, formula, possible):
        return TaskDecl(keyword, formula, possible is not None)

    def environment(self, keyword, name, default, _open, *body):
        assignments = tuple(a for a in body[:-1:2] if a is not None)   # None: `{ }`
        return EnvironmentDecl(keyword, name, default, assignments)

    def default(self, _default, value):
        return value

    def door_assignment(self, fact, value):
        return Assignment(fact, value)

    def pattern_index(self, fact, _equal, number):
        return Assignment(fact, number)

    def pattern_set(self, fact, _equal, option):
        return Assignment(fact, option)

    def door_value(self, token):
        return DoorValue(token.type == "OPEN")

    def names(self, *tokens):
        return tokens[::2]


def _syntax_error(source: Source, error: lark.exceptions.LarkError) -> SpecError:
    text, lines = source.text, source.lines
    if "\0" in text:
        offset = text.index("\0")
        line = text.count("\n", 0, offset) + 1
        return source.error("the file contains a NUL character", line,
                            offset - (text.rfind("\n", 0, offset) + 1) + 1)
    if isinstance(error, lark.UnexpectedCharacters):
        char = text[error.pos_in_stream]
        shown = repr(char) if not char.isprintable() else f"`{char}`"
        hint = "; names are ASCII letters, digits and `_`" if not char.isascii() else ""
        return source.error(f"unexpected character {shown}{hint}", error.line, error.column)
    if isinstance(error, lark.UnexpectedToken):
        token: Token = error.token
        expected = sorted({_word(t) for t in error.expected if t not in ("COMMENT", "WS")})
        found = "end of file" if token.type == "$END" else (
            "end of line" if token.type == "_NL" else f"`{token}`")
        if token.type == "$END":
            line, column = len(lines), len(lines[-1]) + 1
        else:
            line, column = token.line, token.column
        return source.error(f"expected {_one_of(expected)}, found {found}", line, column)
    return source.error(f"cannot parse the file: {error}", 1, 1)


def _word(terminal: str) -> str:
    """How a message names a terminal of the grammar."""
    if terminal in TERMINAL_WORDS:
        return TERMINAL_WORDS[terminal]
    pattern = _parser().get_terminal(terminal).pattern
    return f"`{pattern.value}`" if pattern.type == "str" else terminal.lower()


def _cause(error: lark.exceptions.VisitError) -> BaseException:
    """What a callback raised, through lark's nested transformers (its grammar is built by
    transformers that call transformers)."""
    while isinstance(error, lark.exceptions.VisitError):
        error = error.orig_exc
    return error


def _one_of(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]

"""The documents: every one the code, the grammar and the tests refer to exists, with the
section named where one is, and the language reference lists every message reading a spec
can give."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = re.compile(r'(docs/[a-z_]+\.md)(?:, "([^"]+)")?')


def references():
    for folder in ("symreg", "grammar", "tests"):
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in (".py", ".lark") and path.name != "test_docs.py":
                for match in REFERENCE.finditer(path.read_text(encoding="utf-8")):
                    yield path.relative_to(ROOT), match.group(1), match.group(2)


def test_every_cited_document_and_section_exists():
    found = list(references())
    assert len(found) >= 16
    for source, document, section in found:
        target = ROOT / document
        assert target.is_file(), f"{source} cites {document}, which does not exist"
        if section:
            headings = [line.lstrip("#").strip() for line in target.read_text().splitlines()
                        if line.startswith("#")]
            assert section in headings, f"{source} cites a section {section!r} of {document}"


def parser_messages():
    """The literal pieces (of at least 8 characters) of every message reading a spec reports:
    the parser's ``error``, ``at`` and ``undeclared`` calls and the ``SpecError`` and
    ``TaskError`` it and the task translation raise."""
    for module in ("parser.py", "automaton.py"):
        tree = ast.parse((ROOT / "symreg" / module).read_text(encoding="utf-8"))
        for call in ast.walk(tree):
            if not isinstance(call, ast.Call) or not call.args:
                continue
            func = call.func
            if isinstance(func, ast.Attribute) and func.attr in ("at", "undeclared"):
                message = call.args[1]
            elif ((isinstance(func, ast.Attribute) and func.attr == "error")
                  or (isinstance(func, ast.Name) and func.id in ("SpecError", "TaskError"))):
                message = call.args[0]
            else:
                continue
            parts = message.values if isinstance(message, ast.JoinedStr) else [message]
            for part in parts:
                if isinstance(part, ast.Constant) and isinstance(part.value, str):
                    if len(part.value.strip()) >= 8:
                        yield f"{module}:{call.lineno}", part.value


def test_language_reference_lists_every_parser_message():
    text = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    pieces = list(parser_messages())
    assert len(pieces) >= 25
    missing = [(line, piece) for line, piece in pieces if piece not in text]
    assert not missing, f"messages not in docs/language.md: {missing}"

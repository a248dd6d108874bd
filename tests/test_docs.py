"""Every document the code, the grammar and the tests refer to exists in the repository, with
the section named where one is."""

from __future__ import annotations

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

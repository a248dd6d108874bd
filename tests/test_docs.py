"""The documents: every repository path the code, the grammar, the tests and the documents cite
exists (with the section named, where one is), every link between documents leads to a file and
a heading that exist, the module map of docs/design.md is the code's, and the language
reference lists every message reading a spec can give."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from symreg.engines.base import Limits
from symreg.language.parser import load, parse

ROOT = Path(__file__).resolve().parent.parent
TOP = ("docs", "symreg", "tests", "specs", "maps", "grammar", "benchmarks", ".ci")
PATH = re.compile(r'(?<![\w./-])((?:%s)/[\w./*-]*[\w/*])(?:, "([^"]+)")?'
                  % "|".join(re.escape(top) for top in TOP))
"""A repository path: a top folder, then names of letters, digits, ``_``, ``-``, ``.`` and ``/``
(``*`` in a glob), and optionally the section of a document cited after it."""
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
DOCUMENTS = ("README.md", "BENCHMARKS.md", *sorted(
    str(p.relative_to(ROOT)) for p in (ROOT / "docs").rglob("*.md")))


def sources() -> list[Path]:
    code = [p for folder in ("symreg", "grammar", "tests") for p in sorted((ROOT / folder).rglob("*"))
            if p.suffix in (".py", ".lark") and p.name != "test_docs.py"]
    return code + [ROOT / name for name in DOCUMENTS]


def headings(document: Path) -> list[str]:
    """The document's headings, outside code blocks."""
    found, fenced = [], False
    for line in document.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif line.startswith("#") and not fenced:
            found.append(line.lstrip("#").strip())
    return found


def anchor(heading: str) -> str:
    """The fragment GitHub gives a heading: lower case, punctuation other than ``-`` and ``_``
    dropped, spaces as ``-``."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


def problems(source: str, text: str, folder: Path) -> list[str]:
    """What is wrong with one file's citations: repository paths that do not exist, sections
    that are no heading of their document, links (relative to ``folder``) to no file or to no
    heading of it."""
    found = []
    for match in PATH.finditer(text):
        cited, section = match.groups()
        hits = list(ROOT.glob(cited)) if "*" in cited else [ROOT / cited]
        if not any(hit.exists() for hit in hits):
            found.append(f"{source} cites {cited}, which does not exist")
        elif section and " ".join(section.split()) not in headings(ROOT / cited):
            found.append(f"{source} cites a section {section!r} of {cited}")
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue  # a web address
        file, _, fragment = target.partition("#")
        document = (folder / file) if file else None
        if document is not None and not document.exists():
            found.append(f"{source} links to {target}, which does not exist")
        elif fragment and document is not None and document.suffix == ".md":
            if fragment not in {anchor(h) for h in headings(document)}:
                found.append(f"{source} links to {target}, a heading it does not have")
    return found


def test_every_cited_path_section_and_link_exists():
    found, wrong = 0, []
    for path in sources():
        text = path.read_text(encoding="utf-8")
        found += len(PATH.findall(text)) + len(LINK.findall(text))
        wrong += problems(str(path.relative_to(ROOT)), text, path.parent)
    assert found >= 100
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("text, wrong", [
    ("see docs/no-such-page.md", "docs/no-such-page.md"),        # a '-' in the name
    ("in docs/bench/no_such/table.csv", "docs/bench/no_such/table.csv"),  # a '/' in the name
    ("`maps/room-64-64-99.map`", "maps/room-64-64-99.map"),
    ('docs/design.md, "No such section"', "No such section"),
    ("[usage](docs/usage.md#no-such-heading)", "docs/usage.md#no-such-heading"),
    ("[gone](docs/gone.md)", "docs/gone.md"),
])
def test_a_wrong_citation_is_reported(text, wrong):
    reported = problems("x.md", text, ROOT)
    assert reported and all(wrong in line for line in reported)


def test_a_right_citation_is_not_reported():
    text = ('docs/real-maps.md, "Plots"; `docs/bench/archive/*.csv`; maps/room-64-64-8.map; '
            "[engines](docs/usage.md#engines), [the json](docs/usage.md#solve---json).")
    assert problems("x.md", text, ROOT) == []


def module_map() -> list[str]:
    text = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    return re.findall(r"^\| `([\w/]+\.py)` \|", text[text.index("## Module map"):], re.M)


def imported(module: str) -> set[str]:
    """The modules of symreg that ``module`` (a path under symreg/) imports, those imported
    only for type checking and inside functions included: a circle drawn by annotations is
    still a circle to a reader."""
    tree = ast.parse((ROOT / "symreg" / module).read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "symreg":
            base = Path(*node.module.split(".")[1:])
            packages = [base] if base.parts else []   # (the front door's names aside, as before)
            for target in packages + [base / a.name for a in node.names]:
                for candidate in ((target.parent / f"{target.name}.py",) if target.name
                                  else ()) + (target / "__init__.py",):
                    if (ROOT / "symreg" / candidate).is_file():
                        out.add(candidate.as_posix())
                        break
    return out - {module}


def test_the_module_map_is_the_code():
    rows = module_map()
    modules = sorted(p.relative_to(ROOT / "symreg").as_posix()
                     for p in (ROOT / "symreg").rglob("*.py"))
    assert sorted(rows) == modules, "docs/design.md's module map and symreg/ list other modules"
    floor = {module: i for i, module in enumerate(rows)}
    upward = [f"{m} imports {t}" for m in rows for t in sorted(imported(m)) if floor[t] > floor[m]]
    assert not upward, f"imports of a module below in the map: {upward}"


def parser_messages():
    """The literal pieces (of at least 8 characters) of every message reading a spec reports:
    the parser's ``error``, ``at`` and ``undeclared`` calls and the ``SpecError`` and
    ``TaskError`` it and the task translation raise."""
    for module in ("language/parser.py", "language/checker.py", "automaton.py"):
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


def documented_json_fields() -> set[str]:
    text = (ROOT / "docs" / "usage.md").read_text(encoding="utf-8")
    table = text[text.index("## solve --json"):].split("\n## ")[0]
    return {name for row in table.splitlines() if row.startswith("| `")
            for name in re.findall(r"`(\w+)`", row.split(" | ")[0])}


def test_every_field_of_solve_json_is_documented():
    """The JSON of solve is the documented schema: every key the solutions of every engine,
    method and limit print, and every statistic an engine may set, has its row in
    docs/usage.md, and no row names a key that does not exist."""
    from symreg.api import make_engine
    from symreg.result import KNOWN_STATS
    from symreg.worlds.ctp import to_world
    from symreg.worlds.generate import as_spec, delaunay
    specs = [load(ROOT / "specs" / "motivating.srg"), as_spec(to_world(delaunay(6, seed=0))),
             parse('region a\nregion b : goal\nstart a\ndoor d : a -> b cost 1\n'
                   'task "F goal"\n', "trap.srg")]
    printed = set()
    for spec in specs:
        for engine in ("explicit", "symbolic", "search"):
            solver = make_engine(spec, engine)
            for method in ("exact", "paper", "optimistic"):
                if method != "paper" or not spec.world.where_possible:
                    printed |= set(solver.solve(method).to_json())
            printed |= set(solver.solve("exact", "none", Limits(tests=3)).to_json())
    documented = documented_json_fields()
    assert printed - documented == set(), "printed by solve --json, not in docs/usage.md"
    assert set(KNOWN_STATS) - documented == set()
    assert documented - printed - set(KNOWN_STATS) <= {   # printed by worlds not solved here
        "claim", "stopped", "regret_evaluated", "failure", "expected_cost_reason",
        "expected_cost_ci95", "expected_cost_samples", "expected_cost_seed"}


def test_the_solve_reference_lists_every_option_of_solve():
    """docs/usage.md's table of solve's options names each option `symreg solve` takes."""
    from symreg.cli.arguments import parser
    sub = next(a for a in parser()._actions if a.dest == "==SUPPRESS==" or a.choices)
    solve = sub.choices["solve"]
    flags = {s for a in solve._actions for s in a.option_strings if s.startswith("--")}
    text = (ROOT / "docs" / "usage.md").read_text(encoding="utf-8")
    section = text[text.index("### solve"):text.index("### simulate")]
    assert {f for f in flags - {"--help"} if f"`{f}" not in section} == set()

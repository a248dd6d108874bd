"""Printing and parsing are inverse; no input, however broken, makes the parser or CLI crash.

Random valid worlds (tests/worlds.py) printed by ``to_srg`` parse back to an equal World. Random
text, random bytes and random damage to valid files either load or give a located SpecError;
through ``symreg check`` they exit 0/1/2 with ``path:line:col: error: ...`` and no traceback.
"""

from __future__ import annotations

import contextlib
import io
import re
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from symreg.language import parser
from symreg.cli import main
from symreg.errors import SpecError
from symreg.model import Door, Edge, Region, World
from symreg.language.printer import to_srg
from worlds import world_and_text, worlds

SETTINGS = settings(max_examples=200)
SPECS = sorted((Path(__file__).resolve().parent.parent / "specs").glob("*.srg"))

# Words of the language and a few troublemakers, for text that gets past the lexer.
TOKENS = ("world", "region", "start", "edge", "door", "successors", "task", "environment",
          "default", "open", "closed", "cost", "seen", "at", "->", "<->", ":", ",", "|", "=",
          "(", ")", "{", "}", "r0", "r1", "d0", "a", "b", "0", "3", "-1", "1.5", "1e9", '"F a"',
          '"G a"', '"F (a"', '"', "#", "\n", " ", "\t", "\r", "\x00", "é")


@SETTINGS
@given(world_and_text())
def test_print_parse_round_trip(world_text):
    world, text = world_text
    spec = parser.parse(text)
    assert spec.world == world
    assert to_srg(spec.world) == text


KEYWORDS = ("open", "closed", "at", "cost", "seen", "region", "world", "default", "start",
            "task", "edge")


@SETTINGS
@given(worlds(region_names=KEYWORDS + ("r0", "r1"), door_names=("door", "environment",
                                                                  "successors", "d0"),
              labels=("a", "b", "open", "at", "seen")))
def test_round_trip_with_keywords_as_names(world):
    """Keywords are ordinary names wherever the grammar expects a name."""
    assert parser.parse(to_srg(world)).world == world


@pytest.mark.parametrize("path", SPECS, ids=lambda p: p.name)
def test_specs_round_trip(path):
    world = parser.load(path).world
    assert parser.parse(to_srg(world)).world == world


def test_printer_format():
    world = World("demo", (Region("x", frozenset({"b", "a"}), (1.5, -2.0)), Region("y")), "x",
                  (Edge("x", "y", 2), Edge("y", "x", 3, "d"), Edge("x", "x", 0, "d")),
                  (Door("d", frozenset({"y", "x"})),), (), "F a")
    assert to_srg(world) == ("world demo\n"
                             "region x : a, b at (1.5, -2.0)\n"
                             "region y\n"
                             "start x\n"
                             "edge x -> y cost 2\n"
                             "door d : y -> x cost 3 seen at x, y\n"
                             "door d : x -> x cost 0\n"
                             'task "F a"\n')


def test_printer_refuses_what_srg_cannot_say():
    with pytest.raises(ValueError, match="gates no edge"):
        to_srg(World("w", (Region("x"),), "x", (), (Door("d"),)))
    with pytest.raises(ValueError, match="identifier"):
        to_srg(World("w", (Region("a b"),), "a b", ()))
    with pytest.raises(ValueError, match="quoted"):
        to_srg(World("w", (Region("x"),), "x", (), task='F "x"'))


# ----- robustness ---------------------------------------------------------------------------

def check_file(path: Path) -> None:
    """``parser.load`` raises only SpecError; ``symreg check`` exits 0/1/2 without a traceback."""
    try:
        parser.load(path)
    except SpecError as error:
        lines = path.read_bytes().split(b"\n")
        assert 1 <= error.line <= len(lines), error
        assert error.column >= 1, error
        assert "__ANON" not in error.message
    code, err = run_check(path)
    assert code in (0, 1, 2)
    assert "Traceback" not in err
    if code == 2:
        assert re.match(rf"{re.escape(str(path))}:\d+:\d+: error: \S", err), err


def run_check(path: Path) -> tuple[int, str]:
    """``symreg check path`` (hypothesis cannot use the function-scoped ``cli`` fixture)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["check", str(path)])
    return code, err.getvalue()


@pytest.fixture(scope="module")
def scratch():
    with tempfile.TemporaryDirectory() as folder:
        yield Path(folder) / "fuzz.srg"


@SETTINGS
@given(st.text(max_size=300))
def test_random_text(scratch, text):
    scratch.write_text(text, encoding="utf-8")
    check_file(scratch)


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes(scratch, data):
    scratch.write_bytes(data)
    check_file(scratch)


@SETTINGS
@given(st.lists(st.sampled_from(TOKENS), max_size=40))
def test_random_token_soup(scratch, tokens):
    scratch.write_text(" ".join(tokens), encoding="utf-8")
    check_file(scratch)


NAMES = ("r0", "r1", "r2", "r7", "d0", "d1", "d9", "env1", "a", "b", "fire", "1", "-2", "0.5")


@st.composite
def damaged(draw):
    """A valid world's text, damaged a few times: lines dropped, doubled or swapped, a name
    replaced by another (maybe undeclared) one, characters deleted or a token inserted."""
    text = to_srg(draw(worlds()))
    for _ in range(draw(st.integers(1, 3))):
        lines = text.split("\n")
        j, k = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
        how = draw(st.sampled_from(["drop", "double", "swap", "rename", "rename", "delete",
                                    "insert"]))
        if how == "drop":
            del lines[j]
        elif how == "double":
            lines.insert(k, lines[j])
        elif how == "swap":
            lines[j], lines[k] = lines[k], lines[j]
        elif how == "rename":
            words = list(re.finditer(r"\b[A-Za-z_0-9.]+\b", lines[j]))
            if words:
                w = words[draw(st.integers(0, len(words) - 1))]
                lines[j] = lines[j][:w.start()] + draw(st.sampled_from(NAMES)) + lines[j][w.end():]
        text = "\n".join(lines)
        i = draw(st.integers(0, len(text)))
        if how == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 8)):]
        elif how == "insert":
            text = text[:i] + draw(st.sampled_from(TOKENS)) + " " + text[i:]
    return text


@SETTINGS
@given(damaged())
def test_damaged_worlds(scratch, text):
    scratch.write_text(text, encoding="utf-8")
    check_file(scratch)

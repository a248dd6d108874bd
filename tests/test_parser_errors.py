"""Every error of docs/language.md: its words, exact line and column, the caret, the CLI's exit 2.

Each test gives a small .srg text, the expected position, the text the caret must point at and
key words of the message; ``expect_error`` checks the library (``parser.parse`` raises SpecError)
and the command line (``symreg check`` exits 2 with ``path:line:col: error: ...`` and no traceback).
"""

from __future__ import annotations

import json

import pytest

from symreg.language import parser
from symreg.errors import SpecError
from symreg.language.parser import parse

from helpers import MOTIVATING


def shown(line: str) -> str:
    """A source line as an error message shows it: one character per column."""
    return "".join(c if c.isprintable() else " " if c == "\t" else "?" for c in line)


@pytest.fixture
def expect_error(srg_file, cli):
    def check(text: str, line: int, column: int, points_at: str, *words: str) -> str:
        with pytest.raises(SpecError) as info:
            parse(text, "spec.srg")
        error = info.value
        assert (error.line, error.column) == (line, column), str(error)
        source = text.split("\n")[line - 1]
        assert source[column - 1:].startswith(points_at), (source, column, points_at)
        for word in words:
            assert word in error.message, (word, error.message)
        assert "__ANON" not in error.message
        assert str(error).split("\n") == [f"spec.srg:{line}:{column}: error: {error.message}",
                                          "    " + shown(source),
                                          "    " + " " * (column - 1) + "^"]
        path = srg_file(text)
        run = cli("check", path)
        assert run.code == 2
        assert run.out == ""
        assert run.err == f"{str(error).replace('spec.srg', str(path), 1)}\n"
        assert "Traceback" not in run.err
        return error.message
    return check


# ----- syntax -------------------------------------------------------------------------------

def test_syntax_missing_arrow(expect_error):
    message = expect_error("region a, b\nstart a\nedge a b cost 1\n", 3, 8, "b",
                           "expected", "`->`", "`<->`", "found `b`")
    assert message == "expected `->` or `<->`, found `b`"


def test_syntax_unquoted_task(expect_error):
    expect_error("region a\nstart a\ntask F a\n", 3, 6, "F",
                 'expected a quoted formula ("...")', "found `F`")


def test_syntax_end_of_line(expect_error):
    expect_error("region a :\n", 1, 11, "", "expected a name", "found end of line")


def test_syntax_misspelled_statement(expect_error):
    message = expect_error("region a\nregoin b\n", 2, 1, "regoin", "found `regoin`")
    for keyword in ("world", "region", "start", "edge", "door", "successors", "task",
                    "environment"):
        assert f"`{keyword}`" in message


def test_syntax_trailing_token(expect_error):
    expect_error("region a\n  start a extra\n", 2, 11, "extra", "expected end of line",
                 "found `extra`")


def test_syntax_door_value(expect_error):
    expect_error("region a\nstart a\nenvironment e { d ajar }\n", 3, 19, "ajar",
                 "`open`", "`closed`", "`=`", "found `ajar`")


def test_syntax_unexpected_character(expect_error):
    expect_error("region a$\n", 1, 9, "$", "unexpected character `$`")


def test_syntax_nul_character(expect_error):
    expect_error("region a\nstart a\x00\n", 2, 8, "\x00", "NUL")


def test_syntax_invalid_utf8(srg_file, cli):
    path = srg_file(b"region a\nstart \xff\n")
    with pytest.raises(SpecError) as info:
        parser.load(path)
    assert (info.value.line, info.value.column) == (2, 7)
    assert "UTF-8" in info.value.message
    run = cli("check", path)
    assert run.code == 2 and run.err.startswith(f"{path}:2:7: error: ")
    assert "Traceback" not in run.err


def test_no_terminal_is_anonymous():
    """Every terminal of the grammar has a readable name in messages (no `__ANON_0`)."""
    for terminal in parser._parser().terminals:
        word = parser._word(terminal.name)
        assert "__" not in word and "ANON" not in word, (terminal.name, word)


def test_missing_file(cli, tmp_path):
    run = cli("check", tmp_path / "nope.srg")
    assert run.code == 2 and "cannot read the file" in run.err and "Traceback" not in run.err


# ----- names --------------------------------------------------------------------------------

def test_undeclared_region_with_suggestion(expect_error):
    expect_error("region alpha\nstart alpa\n", 2, 7, "alpa",
                 "region `alpa` is not declared", "did you mean `alpha`?")


def test_undeclared_edge_end(expect_error):
    expect_error('region base, b\nstart base\nedge bse -> b cost 1\ntask "true"\n', 3, 6, "bse",
                 "`bse` is not declared", "did you mean `base`?")


def test_undeclared_seen_at(expect_error):
    expect_error('region a, b\nstart a\ndoor d : a -> b cost 1 seen at bb\ntask "true"\n',
                 3, 32, "bb", "`bb` is not declared", "`b`")


def test_undeclared_without_close_name(expect_error):
    message = expect_error("region a\nstart zzzz\n", 2, 7, "zzzz", "`zzzz` is not declared")
    assert "did you mean" not in message


def test_duplicate_region(expect_error):
    expect_error("region a\nregion b, a\n", 2, 11, "a", "region `a`", "declared twice")


def test_duplicate_environment(expect_error):
    expect_error('region a\nstart a\ntask "true"\nenvironment e {}\nenvironment e {}\n',
                 5, 13, "e", "environment `e`", "declared twice", "line 4")


def test_door_named_like_region(expect_error):
    expect_error('region a, b\nstart a\ndoor a : a -> b cost 1\ntask "true"\n', 3, 6, "a",
                 "`a` names both a region and a door")


def test_environment_may_share_a_door_name():
    """The motivating example names an environment `wall` like its door: it must parse."""
    spec = parse(MOTIVATING.read_text(encoding="utf-8"), "motivating.srg")
    assert [e.name for e in spec.world.environments] == ["no_wall", "wall"]
    assert [d.name for d in spec.world.doors] == ["wall"]


# ----- costs --------------------------------------------------------------------------------

def test_negative_cost(expect_error):
    expect_error("region a\nstart a\nedge a -> a cost -1\n", 3, 18, "-1",
                 "cost `-1` is negative", "non-negative integer")


def test_fractional_cost(expect_error):
    expect_error("region a\nstart a\nedge a -> a cost 1.5\n", 3, 18, "1.5",
                 "cost `1.5` is not an integer", "non-negative integer")


def test_fractional_door_cost(expect_error):
    expect_error("region a, b\nstart a\ndoor d : a -> b cost 2.0\n", 3, 22, "2.0",
                 "not an integer")


def test_missing_cost(expect_error):
    expect_error("region a, b\nstart a\nedge a -> b\n", 3, 11, "b", "no cost", "`cost N`")


# ----- start --------------------------------------------------------------------------------

def test_start_missing(expect_error):
    expect_error('region a\ntask "true"\n', 1, 1, "region", "`start` is missing")


def test_start_repeated(expect_error):
    expect_error("region a\nstart a\nstart a\n", 3, 1, "start", "`start` is given twice",
                 "line 2")


# ----- passages -----------------------------------------------------------------------------

def test_edge_declared_twice(expect_error):
    expect_error("region a, b\nstart a\nedge a -> b cost 1\nedge a -> b cost 2\n", 4, 6, "a",
                 "a -> b", "declared twice", "line 3")


def test_edge_declared_twice_as_door(expect_error):
    expect_error("region a, b\nstart a\nedge a -> b cost 1\ndoor d : a -> b cost 2\n",
                 4, 10, "a", "a -> b", "declared twice", "line 3")


def test_edge_declared_twice_via_two_way(expect_error):
    expect_error("region a, b\nstart a\nedge a -> b cost 1\nedge b <-> a cost 2\n", 4, 6, "b",
                 "a -> b", "declared twice", "line 3")


def test_two_way_door_twice(expect_error):
    expect_error("region a, b\nstart a\ndoor d : a <-> b cost 1\nedge b -> a cost 1\n",
                 4, 6, "b", "b -> a", "declared twice", "line 3")


def test_two_way_self_loop_is_one_loop():
    """`edge a <-> a` is a loop, not a passage declared twice with itself (a fixed bug)."""
    world = parse('region a\nstart a\nedge a <-> a cost 1\ntask "true"\n').world
    assert [(e.source, e.target, e.cost) for e in world.edges] == [("a", "a", 1)]


# ----- successor patterns -------------------------------------------------------------------

def test_successors_over_door(expect_error):
    expect_error("region a, b\nstart a\ndoor d : a -> b cost 2\nsuccessors a : {b}\n",
                 4, 12, "a", "`a` has successor patterns", "b", "door")


def test_successors_out_edge_in_no_set(expect_error):
    expect_error("region a, b, c\nstart a\nedge a -> b cost 2\nedge a -> c cost 1\n"
                 "successors a : {b}\n", 5, 12, "a", "a -> c", "none of", "never be used")


def test_successors_region_without_edge(expect_error):
    expect_error("region a, b, c\nstart a\nedge a -> b cost 2\nsuccessors a : {b} | {c}\n",
                 4, 23, "c", "`c`", "no edge a -> c")


def test_successors_twice(expect_error):
    expect_error("region a, b\nstart a\nedge a -> b cost 2\nsuccessors a : {b}\n"
                 "successors a : {} | {b}\n", 5, 12, "a", "two `successors`")


# ----- task ---------------------------------------------------------------------------------

def test_task_missing(expect_error):
    expect_error("region a\nstart a\n", 1, 1, "region", "`task` is missing")


def test_task_repeated(expect_error):
    expect_error('region a\nstart a\ntask "true"\ntask "F a"\n', 4, 1, "task",
                 "`task` is given twice", "line 3")


def test_task_unparsable_trailing(expect_error):
    # Spot: "syntax error, unexpected atomic proposition" at the `b` inside the quotes.
    expect_error('region a : a\nstart a\ntask "F a b"\n', 3, 11, "b",
                 "cannot parse the task", "syntax error", "unexpected atomic proposition")


def test_task_unparsable_end(expect_error):
    # The position is just after the formula: on the closing quote.
    expect_error('region a : a\nstart a\ntask "a U"\n', 3, 10, '"',
                 "cannot parse the task", "unexpected end of formula")


def test_task_unparsable_operator(expect_error):
    expect_error('region a : a\nstart a\n  task   "a & & a"\n', 3, 15, "& a",
                 "cannot parse the task", "unexpected short and operator")


def test_task_empty(expect_error):
    expect_error('region a\nstart a\ntask ""\n', 3, 7, '"', "cannot parse the task",
                 "empty input")


@pytest.mark.parametrize("formula, cls", [("G !fire", "safety"), ("GF fire", "recurrence"),
                                          ("FG fire", "persistence"),
                                          ("GF fire -> GF a", "reactivity"),
                                          ("F a & G F fire", "recurrence")])
def test_task_not_co_safe(expect_error, formula, cls):
    message = expect_error(f'region x : fire, a\nstart x\ntask "{formula}"\n', 3, 7,
                           formula[0], f"`{formula}` is a {cls} property", "co-safety")
    assert message.startswith(f"`{formula}` is a {cls} property")


def test_task_obligation():
    """An obligation that is not a guarantee (F a | G b) is refused and named as such."""
    with pytest.raises(SpecError, match="`F a | G b` is an obligation property"):
        parse('region x : a, b\nstart x\ntask "F a | G b"\n')


def test_unused_proposition_is_an_error(srg_file, cli):
    """A task proposition that labels no region is a spec error at the proposition (it used
    to be a warning, and `solve` then said the task cannot be done)."""
    text = 'region a : fire\nregion b : waters\nstart a\nedge a -> b cost 1\n' \
           'task "F fire & F water"\n'
    with pytest.raises(SpecError) as caught:
        parse(text, "spec.srg")
    error = caught.value
    assert (error.line, error.column) == (5, 18)
    assert error.message == "the proposition `water` of the task labels no region; did you " \
                            "mean `waters`?"
    path = srg_file(text)
    for command in ("check", "solve"):
        run = cli(command, path)
        assert run.code == 2, run.out + run.err
        assert run.err.startswith(f"{path}:5:18: error: the proposition `water` of the task")
        assert "Traceback" not in run.err


def test_used_propositions_are_no_error():
    spec = parse('region a : fire\nregion b : water\nstart a\ntask "F fire & F water"\n')
    assert set(spec.automaton.aps) == {"fire", "water"}


# ----- environments -------------------------------------------------------------------------

ENV_WORLD = """\
region a, b, c
start a
door d : a -> b cost 1
door e : a -> c cost 1
edge b -> a cost 1
edge b -> c cost 1
successors b : {a} | {c}
task "true"
"""


def test_environment_leaves_door_and_pattern_unset(expect_error):
    message = expect_error(ENV_WORLD + "environment x { d open }\n", 9, 13, "x",
                           "environment `x` leaves", "`e`", "`b`", "unset")
    assert "`d`" not in message


def test_environment_default_still_leaves_pattern(expect_error):
    message = expect_error(ENV_WORLD + "environment x default closed { d open }\n", 9, 13, "x",
                           "environment `x` leaves `b` unset")
    assert "`e`" not in message


def test_environment_complete():
    world = parse(ENV_WORLD + "environment x default closed { d open, b = {c} }\n"
                              "environment y { d closed, e open, b = 1 }\n").world
    assert [f.name for f in world.facts] == ["d", "e", "b"]
    assert [e.values for e in world.environments] == [(1, 0, 1), (0, 1, 0)]


def test_environment_unknown_door(expect_error):
    expect_error('region a, b\nstart a\ndoor door1 : a -> b cost 1\ntask "true"\n'
                 "environment x { door2 open }\n", 5, 17, "door2",
                 "`door2` is not declared", "did you mean `door1`?")


def test_environment_pattern_index_out_of_range(expect_error):
    expect_error(ENV_WORLD + "environment x { d open, e open, b = 3 }\n", 9, 37, "3",
                 "2 successor sets", "pattern 3 does not exist")


def test_environment_unknown_set(expect_error):
    expect_error(ENV_WORLD + "environment x { d open, e open, b = {a, c} }\n", 9, 37, "{",
                 "{a, c}", "not one of", "`b`")


def test_environment_door_given_as_pattern(expect_error):
    expect_error(ENV_WORLD + "environment x { d = 1, e open, b = 1 }\n", 9, 17, "d",
                 "`d` is a door", "`open` or `closed`")


def test_environment_fact_twice(expect_error):
    expect_error(ENV_WORLD + "environment x { d open, d closed, e open, b = 1 }\n", 9, 25, "d",
                 "`d` is given twice", "environment `x`")


@pytest.mark.parametrize("where", ["cost", "pattern index"])
def test_integers_too_long_to_print(srg_file, cli, where):
    """Python refuses to turn more than 4300 digits into an int: a located error instead."""
    digits = "9" * 5000
    cost, index = (digits, "1") if where == "cost" else ("1", digits)
    text = (f"region a\nregion b : t\nstart a\nedge a -> b cost {cost}\nsuccessors a : {{b}}\n"
            f"task \"F t\"\nenvironment e {{ a = {index} }}\n")
    with pytest.raises(SpecError) as info:
        parse(text, "spec.srg")
    assert (info.value.line, info.value.message) == (
        4 if where == "cost" else 7, f"{where} `{'9' * 20}...` has 5000 digits; at most 1000 "
                                     "are allowed")
    run = cli("check", srg_file(text))
    assert run.code == 2 and "Traceback" not in run.err and "5000 digits" in run.err


def test_short_names_one_character_off_get_a_suggestion(expect_error):
    expect_error("region r0, r1, r2, r3, r4, r5\nstart r6\n", 2, 7, "r6",
                 "region `r6` is not declared; did you mean `r5`?")


def test_non_ascii_names_say_what_names_are(expect_error):
    expect_error("region café\n", 1, 11, "é",
                 "unexpected character `é`; names are ASCII letters, digits and `_`")


def test_duplicate_successor_sets(expect_error):
    expect_error("region a, b, c\nstart a\nedge a -> b cost 1\nedge a -> c cost 1\n"
                 "successors a : {b, c} | {c, b}\ntask \"F a\"\n", 5, 25, "{c, b}",
                 "the successor set {b, c} of `a` is given twice")


def test_byte_order_mark_and_crlf(srg_file, cli):
    """A UTF-8 BOM is skipped; CRLF lines are echoed without their carriage return."""
    good = "region a\r\nregion b : t\r\nstart a\r\nedge a -> b cost 1\r\ntask \"F t\"\r\n"
    run = cli("check", srg_file(b"\xef\xbb\xbf" + good.encode()))
    assert run.code == 0, run.err
    run = cli("check", srg_file(b"\xef\xbb\xbf" + good.replace("-> b", "-> c").encode()))
    assert run.code == 2
    assert run.err.split("\n")[1:] == ["    edge a -> c cost 1", "              ^", ""]


def test_check_reports_every_file(srg_file, cli):
    good = srg_file("region a\nregion b : t\nstart a\ndoor d : a -> b cost 1\ntask \"F t\"\n",
                    "good.srg")
    bad = srg_file("region a\nstart b\ntask \"F a\"\n", "bad.srg")
    run = cli("check", good, bad, good)
    assert run.code == 2
    assert run.out.splitlines() == [f"{good}: world good: 2 regions, 1 edge, 1 door, 0 patterns; "
                                    "task 'F t' (guarantee, 2 DFA states); 2 knowledge bits, "
                                    "2 possible environments"] * 2
    assert run.err.startswith(f"{bad}:2:7: error: region `b` is not declared")
    run = cli("check", "--json", good, bad)
    assert run.code == 2
    assert [(r["spec"], "error" in r) for r in json.loads(run.out)] == [(str(good), False),
                                                                       (str(bad), True)]
    alone = cli("check", "--json", bad)        # one file that fails: its object all the same
    assert alone.code == 2 and json.loads(alone.out)["spec"] == str(bad)
    assert json.loads(alone.out)["error"].startswith(f"{bad}:2:7: error:")
    assert cli("check", good, good).code == 0

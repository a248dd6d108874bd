"""The task DFA (symreg.automaton): acceptance on hand-made traces, refused formulas, `symreg dfa`.

A trace is the list of label sets L(x0) L(x1) ... (the start's labels count); the DFA accepts a
trace when it is a good prefix of the formula: every infinite continuation satisfies it. The
expected answers come from the formulas' meaning, written out below as plain Python predicates.
"""

from __future__ import annotations

from itertools import product

import pytest

import spot
from spot import buddy

from symreg.automaton import TaskError, translate

A, B, AB, NONE = frozenset("a"), frozenset("b"), frozenset("ab"), frozenset()
FIRE, EXT = frozenset({"fire"}), frozenset({"extinguisher"})
BOTH = FIRE | EXT


def accepts(formula: str, trace) -> bool:
    aut = translate(formula)
    return aut.run(trace) in aut.accepting


@pytest.mark.parametrize("trace, expected", [
    ([], False), ([NONE], False), ([A], True), ([NONE, B, A], True), ([A, NONE], True),
    ([B, B, B], False), ([frozenset({"a", "zzz"})], True)])
def test_eventually(trace, expected):
    assert accepts("F a", trace) is expected


@pytest.mark.parametrize("trace, expected", [
    ([EXT], False),                         # extinguisher, but no fire yet
    ([EXT, FIRE], True),
    ([BOTH], True),                         # both at once: the until is met at position 0
    ([NONE, EXT, NONE, FIRE], True),
    ([NONE, BOTH], True),
    ([FIRE], False),                        # fire first: the until is violated for good
    ([FIRE, EXT, FIRE], False),
    ([NONE, FIRE, EXT, FIRE], False),
    ([NONE, NONE], False)])
def test_firefighting_task(trace, expected):
    assert accepts("(!fire U extinguisher) & F fire", trace) is expected


def test_firefighting_violation_is_a_sink():
    aut = translate("(!fire U extinguisher) & F fire")
    q = aut.run([FIRE])
    for letter in (NONE, FIRE, EXT, BOTH):
        assert aut.step(q, letter) == q and q not in aut.accepting


@pytest.mark.parametrize("trace, expected", [
    ([A, B], True), ([B, A], True), ([AB], True), ([A, A], False), ([NONE, B, NONE], False),
    ([NONE, B, NONE, A], True)])
def test_both_eventually(trace, expected):
    assert accepts("F a & F b", trace) is expected


@pytest.mark.parametrize("trace, expected", [
    ([A], False), ([A, NONE], False), ([NONE, A], True), ([A, A], True), ([NONE, NONE, A], False),
    ([], False)])
def test_next(trace, expected):
    assert accepts("X a", trace) is expected


@pytest.mark.parametrize("trace, expected", [
    ([B], True), ([A, A, B], True), ([A, NONE, B], False), ([NONE], False), ([A], False),
    ([A, AB], True), ([NONE, B], False)])
def test_until(trace, expected):
    assert accepts("a U b", trace) is expected


def test_true_accepts_the_empty_trace():
    aut = translate("true")
    assert aut.initial in aut.accepting
    assert accepts("true", []) and accepts("true", [A, B])


def test_false_accepts_nothing():
    aut = translate("false")
    assert aut.accepting == frozenset()
    assert not accepts("false", []) and not accepts("false", [A, AB, B])


# The meaning of each formula as a good-prefix predicate on a finite trace.
ORACLES = {
    "F a": lambda t: any("a" in s for s in t),
    "F a & F b": lambda t: any("a" in s for s in t) and any("b" in s for s in t),
    "F a | F b": lambda t: any("a" in s or "b" in s for s in t),
    "X a": lambda t: len(t) >= 2 and "a" in t[1],
    "X F a": lambda t: any("a" in s for s in t[1:]),
    "a": lambda t: len(t) >= 1 and "a" in t[0],
    "a U b": lambda t: any("b" in t[i] and all("a" in s for s in t[:i]) for i in range(len(t))),
    "(!b U a) & F b": lambda t: (any("a" in t[i] and all("b" not in s for s in t[:i])
                                     for i in range(len(t))) and any("b" in s for s in t)),
    "F(a & F b)": lambda t: any("a" in t[i] and any("b" in s for s in t[i:])
                                for i in range(len(t))),
    "true": lambda t: True,
    "false": lambda t: False,
}


@pytest.mark.parametrize("formula", sorted(ORACLES))
def test_all_short_traces(formula):
    """Every trace of length <= 4 over {a, b}: the DFA agrees with the formula's meaning."""
    aut, oracle = translate(formula), ORACLES[formula]
    for n in range(5):
        for trace in product((NONE, A, B, AB), repeat=n):
            assert (aut.run(trace) in aut.accepting) is oracle(list(trace)), (formula, trace)


@pytest.mark.parametrize("formula", sorted(ORACLES))
def test_accepting_state_is_single_and_absorbing(formula):
    aut = translate(formula)
    assert len(aut.accepting) <= 1
    assert 0 <= aut.initial < aut.num_states
    for q in aut.accepting:
        for letter in (NONE, A, B, AB):
            assert aut.step(q, letter) == q


def test_eventually_is_two_states():
    aut = translate("F a")
    assert aut.num_states == 2 and aut.aps == ("a",)


@pytest.mark.parametrize("formula, cls", [
    ("G a", "safety"), ("a W b", "safety"), ("GF a", "recurrence"), ("FG a", "persistence"),
    ("F a | G b", "obligation"), ("GF a -> GF b", "reactivity")])
def test_non_guarantee_refused(formula, cls):
    with pytest.raises(TaskError) as info:
        translate(formula)
    assert f"`{formula}` is" in info.value.message and f" {cls} property" in info.value.message


def test_unparsable_offset():
    with pytest.raises(TaskError) as info:
        translate("F a b")
    assert info.value.offset == 4 and "syntax error" in info.value.message


def test_dfa_command_prints_hoa(srg_file, cli):
    path = srg_file('region r0\nregion r1 : target\nstart r0\nedge r0 -> r1 cost 1\n'
                    'task "F target"\n')
    run = cli("dfa", path)
    assert run.code == 0 and run.err == ""
    assert run.out.startswith("HOA: v1")
    assert 'AP: 1 "target"' in run.out and "--BODY--" in run.out and "--END--" in run.out


def test_obligation_messages_name_the_class_and_suggest_a_rewrite():
    with pytest.raises(TaskError) as info:
        translate("F (printer & F kitchen) & G !server")
    message = info.value.message
    assert "is an obligation property" in message and "no finite path" not in message
    assert message.endswith("to keep `!server` only until the task is done, write "
                            "`!server U (printer & !server & (!server U (kitchen & !server)))`")
    with pytest.raises(TaskError) as info:
        translate("G !fire")
    assert "a finite path can break it but never fulfil it" in info.value.message
    assert "write" not in info.value.message


@pytest.mark.parametrize("task, psi, g", [
    ("F (a & F b) & G !c", "F (a & F b)", lambda l: "c" not in l),
    ("(a U b) & X c & G !a", "(a U b) & X c", lambda l: "a" not in l),
    ("(F a | X X b) & G !c & G !b", "F a | X X b", lambda l: not l & {"b", "c"}),
])
def test_suggested_rewrite_means_psi_with_g_until_done(task, psi, g):
    """On every trace of up to 4 letters: the rewrite is fulfilled exactly when some prefix
    fulfils psi with g true at each of its positions."""
    import itertools
    import re
    with pytest.raises(TaskError) as info:
        translate(task)
    rewrite = translate(re.search(r"write `(.*)`$", info.value.message).group(1))
    goal = translate(psi)
    letters = [frozenset(s) for n in range(4) for s in itertools.combinations("abc", n)]
    for length in range(1, 5):
        for trace in itertools.product(letters, repeat=length):
            expected = any(goal.run(trace[:n]) in goal.accepting and all(map(g, trace[:n]))
                           for n in range(1, length + 1))
            assert (rewrite.run(trace) in rewrite.accepting) == expected, trace


@pytest.mark.parametrize("formula", ["F (a & F b)", "(!a U b) & F c", "F a & F b & F c", "true",
                                     "a", "X X a | F (b & X c)"])
def test_printed_hoa_uses_the_strategy_numbering(formula):
    """`symreg dfa` and the exports' task stages qN are one numbering: state N of the HOA
    steps like stage N of the automaton the strategies use, on every letter."""
    import itertools
    aut = translate(formula)
    hoa = spot.automaton(aut.hoa + "\n")
    assert hoa.num_states() == aut.num_states and hoa.get_init_state_number() == aut.initial
    d = hoa.get_dict()
    for q in range(aut.num_states):
        assert hoa.state_is_accepting(q) == (q in aut.accepting)
        for n in range(len(aut.aps) + 1):
            for letter in itertools.combinations(aut.aps, n):
                minterm = buddy.bddtrue
                for ap in hoa.ap():
                    v = d.varnum(ap)
                    minterm &= (buddy.bdd_ithvar(v) if ap.ap_name() in letter
                                else buddy.bdd_nithvar(v))
                (dst,) = [e.dst for e in hoa.out(q) if (e.cond & minterm) != buddy.bddfalse]
                assert dst == aut.step(q, frozenset(letter)), (q, letter)

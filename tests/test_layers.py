"""The symbolic layer functions: they refuse a reveal mode they do not know (a typo used to mean
"none", planning in a fixed world, silently)."""

from __future__ import annotations

import pytest

from symreg.language.parser import load
from symreg.engines.symbolic import SymbolicEngine
from symreg.engines.symbolic.layers import extract, value_layers

from helpers import MOTIVATING


@pytest.fixture(scope="module")
def engine():
    return SymbolicEngine(load(MOTIVATING))


@pytest.mark.parametrize("call", [
    lambda e: value_layers(e.arena, lambda c: e.enc.accepting, [0], reveal="al"),
    lambda e: extract(e.arena, value_layers(e.arena, lambda c: e.enc.accepting, [0]),
                      reveal="any"),
    lambda e: e.arena.pre(e.enc.accepting, 0, reveal="ALL"),
], ids=["value_layers", "extract", "pre"])
def test_unknown_reveal_mode_is_refused(engine, call):
    with pytest.raises(ValueError, match="unknown reveal mode"):
        call(engine)


@pytest.mark.parametrize("reveal", ["all", "some", "none"])
def test_every_mode_gives_layers_over_current_variables(engine, reveal):
    layers = value_layers(engine.arena, lambda c: engine.enc.accepting, [0], reveal=reveal)
    assert layers.values[0] == 0 and layers.final != engine.bdd.false
    for u in layers.sets:
        assert engine.bdd.support(u) <= engine.arena.current_vars

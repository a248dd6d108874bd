"""A hidden fact's value as a person writes it: one reading for the language's ``environment``
statements and the command line's ``--set``/``--default``.

The two front ends word their errors differently (a file points at a token, the command line
quotes the text), so these functions only say whether a value fits; the callers say why not.
"""

from __future__ import annotations

from typing import NamedTuple, Optional, Sequence, Union

from symreg.model import CLOSED, DOOR_VALUES, OPEN, Environment, Fact, format_option

MAX_DIGITS = 1000   # Python prints ints of up to 4300 digits: numbers and their sums stay below


class DoorValue(NamedTuple):
    open: bool
    kind = "door"


class PatternNumber(NamedTuple):
    """A successor set by its 1-based place in its ``successors`` statement."""

    number: int
    kind = "pattern"


class PatternSet(NamedTuple):
    regions: frozenset[str]
    kind = "pattern"


FactValue = Union[DoorValue, PatternNumber, PatternSet]


def read_value(text: str) -> Optional[FactValue]:
    """The command line's spelling: ``open``/``closed``, a number, or a set ``{a, b}``."""
    if text in DOOR_VALUES:
        return DoorValue(text == "open")
    if text.isdecimal():   # not isdigit: int() refuses "²"
        return PatternNumber(int(text)) if len(text) <= MAX_DIGITS else None
    if text.startswith("{"):
        return PatternSet(frozenset(text.strip("{}").replace(",", " ").split()))
    return None


def value_index(fact: Fact, value: FactValue) -> Optional[int]:
    """The value's index in the fact's domain; None when it is no value of this fact."""
    if value.kind != fact.kind:
        return None
    if isinstance(value, DoorValue):
        return OPEN if value.open else CLOSED
    if isinstance(value, PatternNumber):
        return value.number - 1 if 1 <= value.number <= len(fact.domain) else None
    option = format_option(value.regions)
    return fact.domain.index(option) if option in fact.domain else None


class Values:
    """An environment's fact values, given one by one over a default for the doors (an
    ``environment`` statement with ``default``, or ``--set`` with ``--default``)."""

    def __init__(self, facts: Sequence[Fact], default: Optional[DoorValue]):
        self.facts = facts
        self.values: dict[int, int] = {} if default is None else {
            i: value_index(f, default) for i, f in enumerate(facts) if f.kind == "door"}

    def give(self, i: int, value: FactValue) -> bool:
        """Set fact ``i``; False (and nothing set) when the value does not fit it."""
        index = value_index(self.facts[i], value)
        if index is not None:
            self.values[i] = index
        return index is not None

    def unset(self) -> list[str]:
        return [f.name for i, f in enumerate(self.facts) if i not in self.values]

    def environment(self, name: str) -> Environment:
        return Environment(name, tuple(self.values[i] for i in range(len(self.facts))))

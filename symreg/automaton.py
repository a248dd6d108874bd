"""The task automaton: a co-safe LTL formula as a deterministic, complete DFA (through Spot).

Spot gives a deterministic terminal Buchi automaton; its *final* states are those whose every
reachable non-trivial SCC is accepting (their language is universal), which is exactly the set
of states reached by good prefixes. All final states are merged into one absorbing state.
Convention (DESIGN.md): the label of the region being entered is read, and the start's too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import spot
from spot import buddy

from .errors import SymregError

ACCEPTED_CLASSES = {"B", "G"}
CLASS_NAMES = {"B": "guarantee", "G": "guarantee", "S": "safety", "O": "obligation",
               "R": "recurrence", "P": "persistence", "T": "reactivity"}


class TaskError(SymregError):
    """A task formula that does not parse or is not a co-safety property; ``offset`` is 0-based."""

    def __init__(self, message: str, offset: int = 0):
        self.message, self.offset = message, offset
        super().__init__(message)


def parse_formula(text: str) -> spot.formula:
    try:
        return spot.formula(text)
    except SyntaxError as error:
        # Spot echoes the formula as ">>> text", then a caret line, then its message.
        lines = str(error).strip("\n").split("\n")
        offset = lines[1].index("^") - 4 if len(lines) > 2 and "^" in lines[1] else 0
        message = lines[2] if len(lines) > 2 else lines[-1]
        raise TaskError(f"cannot parse the task: {message}", max(offset, 0)) from None


@dataclass(frozen=True)
class TaskAutomaton:
    """DFA over sets of atomic propositions; states 0..n-1, ``accepting`` is absorbing."""

    formula: str
    aps: tuple[str, ...]
    initial: int
    accepting: frozenset[int]
    hoa: str = field(repr=False)
    _spot_state: tuple[int, ...] = field(repr=False)   # our state -> a Spot state it stands for
    _aut: object = field(repr=False, compare=False)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def num_states(self) -> int:
        return len(self._spot_state)

    @cached_property
    def _ours(self) -> dict[int, int]:
        ours = {s: q for q, s in enumerate(self._spot_state)}
        final = self._spot_state[min(self.accepting)] if self.accepting else None
        for s in range(self._aut.num_states()):
            if s not in ours:  # a merged final state
                ours[s] = ours[final]
        return ours

    def step(self, q: int, labels: frozenset[str]) -> int:
        """delta(q, L) for a region's label set (labels outside the task's propositions are ignored)."""
        letter = frozenset(labels) & frozenset(self.aps)
        key = (q, letter)
        if key not in self._cache:
            self._cache[key] = self._compute_step(q, letter)
        return self._cache[key]

    def _compute_step(self, q: int, letter: frozenset[str]) -> int:
        if q in self.accepting:
            return q
        aut = self._aut
        d = aut.get_dict()
        minterm = buddy.bddtrue
        for ap in aut.ap():
            var = d.varnum(ap)
            minterm &= buddy.bdd_ithvar(var) if ap.ap_name() in letter else buddy.bdd_nithvar(var)
        for e in aut.out(self._spot_state[q]):
            if (e.cond & minterm) != buddy.bddfalse:
                return self._ours[e.dst]
        raise AssertionError("the automaton was checked to be complete")

    def run(self, label_sets) -> int:
        """The state after reading a trace, starting from the initial state."""
        q = self.initial
        for labels in label_sets:
            q = self.step(q, labels)
        return q


def translate(text: str) -> TaskAutomaton:
    """Parse, classify and translate a task; raise TaskError unless it is a guarantee property."""
    f = parse_formula(text)
    cls = spot.mp_class(f)
    if cls not in ACCEPTED_CLASSES:
        name = CLASS_NAMES[cls]
        article = "an" if name[0] in "aeiou" else "a"
        raise TaskError(f"`{text}` is {article} {name} property, not a co-safety (guarantee) "
                        "property, so no finite path can satisfy it")
    aut = spot.translate(f, "deterministic", "complete")
    if not (aut.is_deterministic() and spot.is_complete(aut) and spot.is_terminal_automaton(aut)):
        raise TaskError(f"Spot did not give a deterministic complete terminal automaton for `{text}`")
    final = _final_states(aut)
    order = [s for s in _reachable(aut) if s not in final]
    accepting: frozenset[int] = frozenset()
    if final:
        accepting = frozenset({len(order)})
        order.append(min(final))
    init = aut.get_init_state_number()
    initial = len(order) - 1 if init in final else order.index(init)
    return TaskAutomaton(str(f), tuple(ap.ap_name() for ap in aut.ap()), initial, accepting,
                         aut.to_str("hoa"), tuple(order), aut)


def _reachable(aut) -> list[int]:
    init = aut.get_init_state_number()
    seen, todo = [init], [init]
    while todo:
        for e in aut.out(todo.pop()):
            if e.dst not in seen:
                seen.append(e.dst)
                todo.append(e.dst)
    return sorted(seen)


def _final_states(aut) -> set[int]:
    """States whose every reachable non-trivial SCC is accepting: their language is universal."""
    si = spot.scc_info(aut)
    n = si.scc_count()
    bad = [not si.is_trivial(c) and not si.is_accepting_scc(c) for c in range(n)]
    # Spot numbers SCCs in reverse topological order: successors have smaller numbers.
    for c in range(n):
        if not bad[c]:
            bad[c] = any(bad[d] for d in si.succ(c))
    return {s for s in range(aut.num_states()) if not bad[si.scc_of(s)]}

"""The task automaton: a co-safe LTL formula as a deterministic, complete DFA (through Spot).

Spot gives a deterministic terminal Buchi automaton; its *final* states are those whose every
reachable non-trivial SCC is accepting (their language is universal), which is exactly the set
of states reached by good prefixes. All final states are merged into one absorbing state.
Convention (docs/design.md): the label of the region being entered is read, and the start's too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import spot
from spot import buddy

from symreg.errors import SymregError

ACCEPTED_CLASSES = {"B", "G"}
CLASS_NAMES = {"B": "guarantee", "G": "guarantee", "S": "safety", "O": "obligation",
               "R": "recurrence", "P": "persistence", "T": "reactivity"}


WHY_NOT = {"S": "a finite path can break it but never fulfil it",
           "O": "a finite path can fulfil its guarantee part but never its safety part, "
                "which constrains the whole infinite future",
           "R": "no finite path can satisfy it", "P": "no finite path can satisfy it",
           "T": "no finite path can satisfy it"}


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
    hoa: str = field(repr=False)           # in our state numbering (``_renumbered``)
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
        rewrite = _until_done(f)
        hint = (f"; to keep `{rewrite[0]}` only until the task is done, write `{rewrite[1]}`"
                if rewrite else "")
        raise TaskError(f"`{text}` is {article} {name} property, not a co-safety (guarantee) "
                        f"property: {WHY_NOT[cls]}{hint}")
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
    hoa = _renumbered(aut, order, final, initial).to_str("hoa")
    return TaskAutomaton(str(f), tuple(ap.ap_name() for ap in aut.ap()), initial, accepting,
                         hoa, tuple(order), aut)


def _renumbered(aut, order: list[int], final: set[int], initial: int):
    """Spot's automaton in our numbering (state q is ``order[q]``, the final states merged
    into the last), named q0, q1, ...: what `symreg dfa` prints is what exports label."""
    ours = {s: q for q, s in enumerate(order)}
    ours.update({s: len(order) - 1 for s in final})
    out = spot.make_twa_graph(aut.get_dict())
    out.copy_ap_of(aut)
    out.set_buchi()
    out.new_states(len(order))
    out.set_init_state(initial)
    for q, s in enumerate(order):
        if s in final:
            out.new_edge(q, q, buddy.bddtrue, [0])
        else:
            for e in aut.out(s):
                out.new_edge(q, ours[e.dst], e.cond)
    out.merge_edges()
    out.set_state_names([f"q{q}" for q in range(len(order))])
    return out


def _until_done(f: spot.formula) -> tuple[str, str] | None:
    """For ``psi & G g`` (g propositional, psi co-safe): (g, a co-safe formula that holds
    exactly when a prefix fulfils psi with g true at each of its positions), else None."""
    if f.kind() != spot.op_And:
        return None
    always = [c[0] for c in f if c.kind() == spot.op_G and c[0].is_boolean()]
    rest = [c for c in f if not (c.kind() == spot.op_G and c[0].is_boolean())]
    if not always or not rest:
        return None
    g = spot.formula.And(always)
    rewritten = _guarded(spot.formula.And(rest), g)
    if rewritten is None or spot.mp_class(rewritten) not in ACCEPTED_CLASSES:
        return None
    return str(g), str(rewritten)


def _guarded(f: spot.formula, g: spot.formula) -> spot.formula | None:
    """T(f) for the positive co-safe fragment: g holds up to where f is fulfilled."""
    F = spot.formula
    if f.is_boolean():
        return F.And([f, g])
    kind = f.kind()
    parts = [_guarded(c, g) for c in f] if kind in (spot.op_And, spot.op_Or) else []
    if None in parts:
        return None
    if kind == spot.op_And:
        return F.And(parts)
    if kind == spot.op_Or:
        return F.Or(parts)
    if kind == spot.op_X:
        inner = _guarded(f[0], g)
        return None if inner is None else F.And([g, F.X(inner)])
    if kind == spot.op_F:
        inner = _guarded(f[0], g)
        return None if inner is None else F.U(g, inner)
    if kind == spot.op_U and f[0].is_boolean():
        inner = _guarded(f[1], g)
        return None if inner is None else F.U(F.And([f[0], g]), inner)
    return None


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

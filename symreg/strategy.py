"""Strategies as files and as controllers: save once, run on the robot, read it.

A strategy file is JSON (never pickle): a format version, a hash of the world's model, the
BDD variable layout, the method (and its tie-break when it is not "none", so that those files
are as before) and its exactly evaluated values, everything a controller needs to track the
task stage without Spot (regions, labels, hidden facts, the automaton's step table), and three
BDDs as a node table: ``moves`` S(x, q, K, x'), ``stop`` (accepting vertices) and ``reachable``
(the vertices the strategy visits in some world; the exported diagram leaves the rest out); a
task where possible adds ``impossible``, the visited vertices where the robot stops knowing the
task impossible. An anytime answer past what a table can hold adds ``rule``: the exploration
rule (``symreg.explore``) decides wherever ``moves`` has none, and ``moves`` is the table of
proven moves near the start. Node tables are built by Shannon expansion in the layout's variable
order, so a file does not depend on the BDD package or on how it reordered.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from symreg.vocabulary import TIE_BREAKS, TIED_METHODS
from symreg.errors import StrategyFileError, SymregError
from symreg.runtime.files import write_atomic
from symreg.explore import NAME as EXPLORE, Explore
from symreg.model import OPEN, World
from symreg.engines.symbolic.arena import SymbolicArena
from symreg.bdd.backend import Backend
from symreg.bdd.encoding import Encoding, Layout, code

FORMAT = "symreg-strategy"
VERSION = 2
MAX_FILE_BYTES = 256 * 1024 * 1024


def _model(world: World) -> dict:
    """Everything a strategy depends on (not the world's name or its named environments): the
    objective too, where the task is owed only where possible (a file solved for the task owed
    everywhere keeps the digest it had before objectives were part of it)."""
    return {
        "regions": [[r.name, sorted(r.labels)] for r in world.regions],
        "start": world.start,
        "edges": [[e.source, e.target, e.cost, e.door] for e in world.edges],
        "doors": [[d.name, sorted(d.seen_at)] for d in world.doors],
        "patterns": [[p.region, [sorted(o) for o in p.options]] for p in world.patterns],
        "task": world.task,
        **({"objective": world.objective.name} if world.where_possible else {}),
    }


def _sha256(data) -> str:
    """Of canonical JSON: stable across runs and PYTHONHASHSEED values."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def model_hash(world: World) -> str:
    return _sha256(_model(world))


def model_parts(world: World) -> dict[str, str]:
    """A hash per part of the model, to say what changed when a file's world did."""
    return {part: _sha256(value) for part, value in _model(world).items()}


PART_NAMES = {"regions": "regions", "start": "start region", "edges": "edges", "doors": "doors",
              "patterns": "successor patterns", "task": "task"}
EVERYWHERE = "everywhere"   # the objective a file without one was solved for
CERTIFICATE = {"optimal": bool, "lower_bound": int, "gap": (int, float, type(None)),
               "stopped": str, "regret_evaluated": bool}
"""An anytime solve's fields in a file's values (``result.Certificate.to_json``)."""


def content_digest(doc: dict) -> str:
    """A hash of a strategy file's content (all but the digest itself): an edit shows."""
    return _sha256({key: value for key, value in doc.items() if key != "digest"})


# ----- BDDs as node tables ----------------------------------------------------------------
def to_nodes(bdd, roots: dict, order: list[str]) -> tuple[list, dict]:
    """Node table [[var index, low, high], ...]; ids 0 and 1 are false and true. The
    manager's variable order must be ``order``. Iterative (a recursive closure would keep
    the BDDs in a reference cycle, which CUDD dislikes at interpreter exit)."""
    index = {v: i for i, v in enumerate(order)}
    nodes: list = []
    ids = {bdd.false: 0, bdd.true: 1}
    for name in sorted(roots):      # canonical: the same table whatever order roots come in
        stack = [roots[name]]
        while stack:
            u = stack[-1]
            if u in ids:
                stack.pop()
                continue
            var = bdd.top_var(u)
            low, high = bdd.let({var: False}, u), bdd.let({var: True}, u)
            missing = [w for w in (low, high) if w not in ids]
            if missing:
                stack.extend(missing)
                continue
            stack.pop()
            nodes.append([index[var], ids[low], ids[high]])
            ids[u] = len(nodes) + 1
    return nodes, {name: ids[u] for name, u in roots.items()}


def from_nodes(bdd, nodes: list, roots: dict, order: list[str]) -> dict:
    """The BDDs of a node table (checked by ``read``) in ``bdd``, which declares ``order``."""
    built = [bdd.false, bdd.true]
    for var, low, high in nodes:
        built.append(bdd.manager.ite(bdd.var(order[var]), built[high], built[low]))
    return {name: built[i] for name, i in roots.items()}


# ----- writing ------------------------------------------------------------------------------
def save(solution, engine, path: str | Path) -> None:
    """Write the solution's strategy (from any engine) as a strategy file."""
    write_atomic(path, dumps(solution, engine))


def dumps(solution, engine) -> str:
    """The strategy file's text; the BDDs live in the strategy's own encoding when it has
    one (symbolic), else in a fresh encoding of the engine's world (no engine is built)."""
    if solution.strategy is None:
        raise SymregError(f"there is no strategy to save: {solution.reason}")
    world, dfa = engine.spec.world, engine.spec.automaton
    enc = solution.strategy.encoding or Encoding(world, dfa, Backend())
    moves = solution.strategy.relation(enc)
    order = list(enc.layout.order)
    if solution.strategy.rule is not None:     # (only where possible) its table's vertices
        reachable, impossible = solution.strategy.visited(enc)
    else:
        arena = SymbolicArena(enc)
        reachable = arena.reachable(enc.initial, moves)
        impossible = arena.stopping & reachable if world.where_possible else None
    enc.bdd.restore_order(order)
    roots = {"moves": moves & reachable, "stop": enc.accepting, "reachable": reachable}
    if world.where_possible:
        roots["impossible"] = impossible
    nodes, roots = to_nodes(enc.bdd, roots, order)
    doc = {
        "format": FORMAT, "version": VERSION,
        "world": world.name, "model_hash": model_hash(world), "model_parts": model_parts(world),
        "method": solution.method,
        **({"objective": world.objective.name} if world.where_possible else {}),
        **({"tie_break": solution.tie_break} if solution.tie_break not in (None, "none") else {}),
        "values": {**{k: solution.to_json().get(k) for k in
                      ("regret", "worst_case_cost", "best_case_cost", "claimed_regret")},
                   **(solution.certificate.to_json() if solution.certificate else {})},
        "layout": enc.layout.to_json(),
        "regions": [[r.name, sorted(r.labels)] for r in world.regions],
        "start": world.start,
        "facts": [[f.name, f.kind, list(f.domain), sorted(f.revealed_at)] for f in world.facts],
        "stages": {"initial": dfa.initial, "accepting": sorted(dfa.accepting),
                   "step": [[dfa.step(q, r.labels) for r in world.regions]
                            for q in range(dfa.num_states)]},
        "bdd": {"nodes": nodes, "roots": roots},
    }
    if solution.strategy.rule is not None:
        doc["rule"] = solution.strategy.rule.to_json()
    doc["digest"] = content_digest(doc)
    return json.dumps(doc, sort_keys=True, separators=(",", ":")) + "\n"


# ----- reading ------------------------------------------------------------------------------
@dataclass
class StrategyFile:
    """A strategy file that ``read`` checked whole: schema, cross-references, digest."""

    doc: dict
    path: str

    @property
    def method(self) -> str:
        return self.doc["method"]

    @property
    def tie_break(self) -> Optional[str]:
        """How ties among the value-attaining strategies were broken; a file without the
        field was made with none (the canonical strategy), as every file before it was."""
        return self.doc.get("tie_break", "none" if self.method in TIED_METHODS else None)

    @property
    def layout(self) -> Layout:
        return Layout.from_json(self.doc["layout"])

    def bdds(self, backend: str = "cudd") -> tuple:
        """(a fresh manager of ``backend`` in the layout's order, {"moves", "stop", "reachable"});
        refused if a move leads to a region code the file does not list."""
        layout = self.layout
        bdd = Backend(backend)
        bdd.declare(layout.order)
        roots = from_nodes(bdd, self.doc["bdd"]["nodes"], self.doc["bdd"]["roots"],
                           list(layout.order))
        listed = bdd.false
        for i in range(len(self.doc["regions"])):
            listed |= code(bdd, layout.xp, i)
        if roots["moves"] & ~listed != bdd.false:
            raise StrategyFileError(f"{self.path} is damaged: a move leads to a region it does "
                                    "not list")
        return bdd, roots

    @property
    def objective(self) -> str:
        """What the task was owed when the strategy was solved (``model.Objective.name``)."""
        return self.doc.get("objective", EVERYWHERE)

    def check_world(self, world: World) -> None:
        if self.doc["model_hash"] == model_hash(world):
            return
        made_for = self.doc["world"]
        if made_for != world.name:
            raise StrategyFileError(f"{self.path} was made for another world ({made_for!r}), "
                                    f"not for {world.name!r}")
        now = model_parts(world)
        changed = [PART_NAMES[part] for part in PART_NAMES
                   if self.doc["model_parts"].get(part) != now[part]]
        if not changed and self.objective != world.objective.name:
            give = ("give --where-possible" if self.objective != EVERYWHERE
                    else "leave out --where-possible")
            raise StrategyFileError(
                f"{self.path} was solved with the task owed {self.objective}, but the spec owes "
                f"it {world.objective.name}; {give} to run it, or solve again")
        raise StrategyFileError(f"the world {made_for!r} changed since {self.path} was made "
                                f"(its {_and(changed)} differ); solve it again")


SCHEMA = {"format": str, "version": int, "world": str, "model_hash": str, "model_parts": dict,
          "method": str, "values": dict, "layout": dict,
          "regions": list, "start": str, "facts": list, "stages": dict, "bdd": dict,
          "digest": str}
ROOTS = ("moves", "reachable", "stop")
ROOTS_WHERE_POSSIBLE = ("impossible", *ROOTS)


def read(path: str | Path) -> StrategyFile:
    """Read and check a strategy file whole: size, JSON, version, schema, the content digest
    and every cross-reference (not yet the world: ``StrategyFile.check_world``)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise StrategyFileError(f"{path} is {size} bytes, more than a strategy file may be "
                                    f"({MAX_FILE_BYTES})")
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise StrategyFileError(f"cannot read the strategy file {path}: "
                                f"{getattr(error, 'strerror', None) or error}") from None
    try:
        doc = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as error:
        where = (f" at line {error.lineno} column {error.colno}"
                 if isinstance(error, json.JSONDecodeError) else "")
        raise StrategyFileError(f"{path} is not a strategy file: invalid JSON{where} "
                                "(truncated or edited?)") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise StrategyFileError(f"{path} is not a symreg strategy file")
    if doc.get("version") != VERSION:
        raise StrategyFileError(f"{path} has strategy format version {doc.get('version')!r}; "
                                f"this symreg reads version {VERSION}")
    for key, kind in SCHEMA.items():
        if not isinstance(doc.get(key), kind):
            raise StrategyFileError(f"{path} is damaged: field {key!r} is missing or has the "
                                    "wrong type")
    if doc["digest"] != content_digest(doc):
        raise StrategyFileError(f"{path} was changed after symreg wrote it (its content does "
                                "not match its digest); solve again to get a valid file")
    problem = _inconsistency(doc)
    if problem:
        raise StrategyFileError(f"{path} is damaged: {problem}")
    return StrategyFile(doc, str(path))


def _inconsistency(doc: dict) -> Optional[str]:
    if doc.get("objective", EVERYWHERE) not in (EVERYWHERE, "where possible"):
        return f"its objective {doc['objective']!r} is neither {EVERYWHERE!r} nor 'where possible'"
    return _cross_references(doc)


def _cross_references(doc: dict) -> Optional[str]:
    """What in a strategy file's content does not fit together, or None."""
    def names(x) -> bool:
        return isinstance(x, list) and all(isinstance(n, str) for n in x)

    def index(x, n: int) -> bool:
        return type(x) is int and 0 <= x < n

    def fits(bits, n: int) -> bool:  # enough bits to number n things
        return names(bits) and 2 ** len(bits) >= n

    regions = doc["regions"]
    if not regions or not all(isinstance(r, list) and len(r) == 2 and isinstance(r[0], str)
                              and names(r[1]) for r in regions):
        return "its regions are not a list of [name, labels]"
    region_names = [name for name, _ in regions]
    if len(set(region_names)) != len(region_names):
        return "a region is listed twice"
    if doc["start"] not in region_names:
        return f"its start {doc['start']!r} is not one of its regions"
    facts = doc["facts"]
    if not all(isinstance(f, list) and len(f) == 4 and isinstance(f[0], str)
               and f[1] in ("door", "pattern") and names(f[2]) and len(f[2]) >= 1
               and names(f[3]) for f in facts):
        return "its facts are not a list of [name, kind, values, revealed at]"
    for name, _, _, where in facts:
        if not set(where) <= set(region_names):
            return f"fact {name!r} is revealed at a region the file does not list"
    stages = doc["stages"]
    step, initial, accepting = stages.get("step"), stages.get("initial"), stages.get("accepting")
    n = len(step) if isinstance(step, list) else 0
    if not (n and all(isinstance(row, list) and len(row) == len(regions)
                      and all(index(q, n) for q in row) for row in step)
            and index(initial, n) and isinstance(accepting, list)
            and all(index(q, n) for q in accepting)):
        return "its task stages (initial, accepting, step table) do not fit its regions"
    layout = doc["layout"]
    keys = ("x", "xp", "q", "qp", "known", "value", "order")
    if not (set(layout) == set(keys) and all(names(layout[k]) for k in keys if k != "value")
            and isinstance(layout["value"], list) and len(layout["value"]) == len(facts)
            and len(layout["known"]) == len(facts)
            and all(fits(bits, len(f[2])) for bits, f in zip(layout["value"], facts))
            and fits(layout["x"], len(regions)) and len(layout["xp"]) == len(layout["x"])
            and fits(layout["q"], n) and len(layout["qp"]) == len(layout["q"])):
        return "its variable layout does not fit its regions, stages and facts"
    variables = [v for k in keys[:5] for v in layout[k]] + [v for bits in layout["value"]
                                                            for v in bits]
    if sorted(layout["order"]) != sorted(variables) or len(set(variables)) != len(variables):
        return "its variable order is not an order of its layout's variables"
    nodes, roots = doc["bdd"].get("nodes"), doc["bdd"].get("roots")
    if not isinstance(nodes, list) or not all(
            isinstance(u, list) and len(u) == 3 and index(u[0], len(variables))
            and index(u[1], i + 2) and index(u[2], i + 2) for i, u in enumerate(nodes)):
        return "its BDD node table is malformed"
    if not (isinstance(roots, dict) and tuple(sorted(roots)) in (ROOTS, ROOTS_WHERE_POSSIBLE)
            and all(index(r, len(nodes) + 2) for r in roots.values())):
        return "its BDD roots are malformed"
    if "tie_break" in doc and (doc["tie_break"] not in TIE_BREAKS
                               or doc["method"] not in TIED_METHODS):
        return f"its tie-break {doc['tie_break']!r} is not one a {doc['method']} strategy has"
    if "rule" in doc:
        problem = _rule_problem(doc["rule"], facts, len(regions))
        if problem:
            return problem
    values = doc["values"]
    if not all(v is None or type(v) in (int, float) or v in ("inf", "-inf")
               for k, v in values.items() if k not in CERTIFICATE):
        return "its values are not numbers"
    if not all(isinstance(values[k], CERTIFICATE[k]) for k in values if k in CERTIFICATE):
        return "its certificate (optimal, lower bound, gap, why it stopped) is malformed"
    return None


def _rule_problem(rule, facts: list, regions: int) -> Optional[str]:
    """What does not fit in a file's exploration rule (``symreg.explore``), or None."""
    doors = len(facts)
    if not (isinstance(rule, dict) and rule.get("name") == EXPLORE
            and all(kind == "door" for _, kind, _, _ in facts)
            and isinstance(rule.get("out"), list) and len(rule["out"]) == regions
            and all(isinstance(ps, list) and all(
                isinstance(p, list) and len(p) == 3 and all(type(n) is int for n in p)
                and 0 <= p[0] < regions and p[1] >= 0
                and (p[2] == 0 or (p[2] & (p[2] - 1) == 0 and 0 < p[2] < 1 << doors))
                for p in ps) for ps in rule["out"])):
        return f"its rule is not the {EXPLORE!r} rule over its regions and doors"
    return None


def _and(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


class ControllerError(SymregError):
    """An observation that contradicts what the controller knows, or a misuse."""


class StrategyStuck(ControllerError):
    """The strategy has no move where the task is not done: a method that does not guarantee
    the task (``optimistic``) may leave the robot there."""


class Controller:
    """Runs a strategy file on a robot: ``observe`` what is seen, ask ``next`` where to go.

    ``next()`` returns the next region's name, or None when the robot should stop: the task
    is done, or (a task where possible) what it has seen rules the task out; ``stop_reason``
    says which. Observations that contradict the controller's knowledge are refused.
    """

    def __init__(self, file: StrategyFile, backend: str = "cudd"):
        doc = file.doc
        self.file = file
        self.regions = [name for name, _ in doc["regions"]]
        self.facts = [(name, kind, list(domain), set(where))
                      for name, kind, domain, where in doc["facts"]]
        self.layout = file.layout
        self.step_table = doc["stages"]["step"]
        self.accepting = set(doc["stages"]["accepting"])
        self.stage = doc["stages"]["initial"]
        self.bdd, roots = file.bdds(backend)
        self.moves = roots["moves"]
        self.impossible = roots.get("impossible", self.bdd.false)
        self.rule = None    # the exploration rule, wherever the moves table has no move
        if "rule" in doc:
            seen = [sum(1 << f for f, fact in enumerate(self.facts) if name in fact[3])
                    for name in self.regions]
            self.rule = Explore.from_json(doc["rule"], seen, self.step_table, self.accepting)
        self.stop_reason: Optional[str] = None
        self.region: Optional[str] = None
        self.knowledge: list = [None] * len(self.facts)
        self.expected: Optional[str] = doc["start"]

    @classmethod
    def from_file(cls, path: str | Path, backend: str = "cudd") -> "Controller":
        return cls(read(path), backend)

    def observe(self, region: str, revealed: dict[str, str] | None = None) -> None:
        """The robot is in ``region`` and sees ``revealed`` (fact name -> value name, e.g.
        {"wall": "closed"}); every fact seen there and not yet known must be reported."""
        revealed = dict(revealed or {})
        if region != self.expected:
            want = "the start " + self.expected if self.region is None else self.expected
            raise ControllerError(f"the robot reports {region!r} but should be in {want!r}")
        new = list(self.knowledge)
        for name, value in revealed.items():
            f = next((i for i, fact in enumerate(self.facts) if fact[0] == name), None)
            if f is None:
                raise ControllerError(f"{name!r} is not a door or pattern of this world")
            _, _, domain, where = self.facts[f]
            if region not in where:
                raise ControllerError(f"{name!r} cannot be seen from {region!r}")
            if value not in domain:
                raise ControllerError(f"{name!r} cannot be {value!r} (one of {', '.join(domain)})")
            v = domain.index(value)
            if new[f] is not None and new[f] != v:
                raise ControllerError(f"{name!r} was seen {domain[new[f]]} and is now "
                                      f"reported {value}")
            new[f] = v
        missing = [fact[0] for f, fact in enumerate(self.facts)
                   if region in fact[3] and new[f] is None]
        if missing:
            raise ControllerError(f"standing in {region!r} the robot sees {', '.join(missing)}; "
                                  "report them")
        self.knowledge = new
        self.stage = self.step_table[self.stage][self.regions.index(region)]
        self.region = region

    def knowledge_tuple(self) -> tuple:
        return tuple(self.knowledge)

    @property
    def done(self) -> bool:
        return self.stage in self.accepting

    def next(self) -> Optional[str]:
        if self.region is None:
            raise ControllerError("observe the start region first")
        if self.done:
            self.expected, self.stop_reason = None, "the task is done"
            return None
        v = (self.region, self.stage, tuple(self.knowledge))
        if self.gives_up(v):
            self.expected = None
            self.stop_reason = ("the task is impossible here: no environment that agrees with "
                                "what the robot has seen allows it")
            return None
        target = self.choose(v)
        if target is None:
            raise StrategyStuck(f"the strategy is stuck in {self.region!r}: it has no move "
                                "there with this knowledge")
        self.expected = target
        return target

    def _here(self, v: tuple) -> dict:
        region, stage, knowledge = v
        return self.layout.assignment(self.regions.index(region), stage, tuple(knowledge))

    def table_move(self, v: tuple) -> int:
        """The next region's index at v in the table of moves (-1: it has none there)."""
        u = self.bdd.let(self._here(v), self.moves)
        if u == self.bdd.false:
            return -1
        return self.layout.decode_next(self.bdd.pick(u, care_vars=list(self.layout.xp)))

    def _next(self, v: tuple) -> int:
        """The next region's index at v: the table's move, else the rule's where the file
        has one (-1: none, or the rule stops)."""
        t = self.table_move(v)
        if t >= 0 or self.rule is None:
            return t
        region, stage, knowledge = v
        known = sum(1 << f for f, value in enumerate(knowledge) if value is not None)
        opened = sum(1 << f for f, value in enumerate(knowledge) if value == OPEN)
        return self.rule.choose(self.regions.index(region), stage, known, opened)

    def gives_up(self, v: tuple) -> bool:
        """Whether the file stops at agent vertex v = (region, task stage, knowledge) because
        the task, owed only where possible, is impossible in every world that agrees with it
        (the rule stops only there)."""
        if self.bdd.let(self._here(v), self.impossible) == self.bdd.true:
            return True
        return self.rule is not None and v[1] not in self.accepting and self._next(v) < 0

    def choose(self, v: tuple) -> Optional[str]:
        """The strategy's move at agent vertex v, without the controller's own state: the
        next region, or None where the file has none; what ``next`` follows, and what a view
        of every play walks."""
        t = self._next(v)
        return None if t < 0 else self.regions[t]


def execute(controller: Controller, world: World, actual: tuple[int, ...]) -> tuple[list, bool, int]:
    """Run a controller in one actual world: (path, task done, cost)."""
    def seen(region: str) -> dict[str, str]:
        return {f.name: f.domain[actual[i]] for i, f in enumerate(world.facts)
                if region in f.revealed_at}

    region, path, cost, visited = world.start, [world.start], 0, set()
    controller.observe(region, seen(region))
    while not controller.done:
        state = (region, controller.stage, controller.knowledge_tuple())
        if state in visited:
            break
        visited.add(state)
        try:
            target = controller.next()
        except StrategyStuck:
            break
        edge = next((e for e in world.out_edges[region] if e.target == target), None)
        if edge is None or not world.exists(edge, actual):
            break
        region = target
        path.append(region)
        cost += edge.cost
        controller.observe(region, seen(region))
    return path, controller.done, cost

"""Strategies as files and as controllers: save once, run on the robot, read it.

A strategy file is JSON (never pickle): a format version, a hash of the world's model, the
BDD variable layout, the method and its exactly evaluated values, everything a controller
needs to track the task stage without Spot (regions, labels, hidden facts, the automaton's
step table), and three BDDs as a node table: ``moves`` S(x, q, K, x'), ``stop`` (accepting
vertices) and ``reachable`` (the vertices the strategy visits in some world; the exported
diagram leaves the rest out). Node tables are built by Shannon expansion in the layout's variable order, so
a file does not depend on the BDD package or on how it reordered.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .errors import StrategyFileError, SymregError
from .files import write_atomic
from .model import World
from .symbolic.arena import SymbolicArena
from .symbolic.backend import Backend
from .symbolic.encoding import Encoding, Layout

FORMAT = "symreg-strategy"
VERSION = 1
MAX_FILE_BYTES = 256 * 1024 * 1024


def model_hash(world: World) -> str:
    """A hash of everything a strategy depends on (not the world's name or its named
    environments), stable across runs and PYTHONHASHSEED values."""
    model = {
        "regions": [[r.name, sorted(r.labels)] for r in world.regions],
        "start": world.start,
        "edges": [[e.source, e.target, e.cost, e.door] for e in world.edges],
        "doors": [[d.name, sorted(d.seen_at)] for d in world.doors],
        "patterns": [[p.region, [sorted(o) for o in p.options]] for p in world.patterns],
        "task": world.task,
    }
    text = json.dumps(model, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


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
    built = [bdd.false, bdd.true]
    for i, (var, low, high) in enumerate(nodes):
        if not (0 <= var < len(order) and 0 <= low < i + 2 and 0 <= high < i + 2):
            raise StrategyFileError(f"the strategy file's BDD node {i + 2} is malformed")
        built.append(bdd.manager.ite(bdd.var(order[var]), built[high], built[low]))
    try:
        return {name: built[i] for name, i in roots.items()}
    except (IndexError, TypeError):
        raise StrategyFileError("the strategy file's BDD roots are malformed") from None


# ----- writing ------------------------------------------------------------------------------
def save(solution, engine, path: str | Path) -> None:
    """Write the solution's strategy (from either engine) as a strategy file."""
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
    reachable = SymbolicArena(enc).reachable(enc.initial, moves)
    enc.bdd.restore_order(order)
    nodes, roots = to_nodes(enc.bdd, {"moves": moves & reachable, "stop": enc.accepting,
                                      "reachable": reachable}, order)
    doc = {
        "format": FORMAT, "version": VERSION,
        "world": world.name, "model_hash": model_hash(world),
        "method": solution.method,
        "values": {k: solution.to_json().get(k) for k in
                   ("regret", "worst_case_cost", "best_case_cost", "claimed_regret")},
        "layout": enc.layout.to_json(),
        "regions": [[r.name, sorted(r.labels)] for r in world.regions],
        "start": world.start,
        "facts": [[f.name, f.kind, list(f.domain), sorted(f.revealed_at)] for f in world.facts],
        "stages": {"initial": dfa.initial, "accepting": sorted(dfa.accepting),
                   "step": [[dfa.step(q, r.labels) for r in world.regions]
                            for q in range(dfa.num_states)]},
        "bdd": {"nodes": nodes, "roots": roots},
    }
    return json.dumps(doc, sort_keys=True, separators=(",", ":")) + "\n"


# ----- reading ------------------------------------------------------------------------------
@dataclass
class StrategyFile:
    doc: dict
    path: str

    @property
    def method(self) -> str:
        return self.doc["method"]

    def check_world(self, world: World) -> None:
        if self.doc["model_hash"] != model_hash(world):
            raise StrategyFileError(f"{self.path} was made for another world "
                                    f"({self.doc['world']!r}), not for {world.name!r}")


SCHEMA = {"format": str, "version": int, "world": str, "model_hash": str, "method": str,
          "values": dict, "layout": dict, "regions": list, "start": str, "facts": list,
          "stages": dict, "bdd": dict}


def read(path: str | Path) -> StrategyFile:
    """Read and check a strategy file: size, JSON, schema, version (not yet the world)."""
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
    except json.JSONDecodeError as error:
        raise StrategyFileError(f"{path} is not a strategy file: invalid JSON at line "
                                f"{error.lineno} column {error.colno} (truncated or edited?)") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise StrategyFileError(f"{path} is not a symreg strategy file")
    if doc.get("version") != VERSION:
        raise StrategyFileError(f"{path} has strategy format version {doc.get('version')!r}; "
                                f"this symreg reads version {VERSION}")
    for key, kind in SCHEMA.items():
        if not isinstance(doc.get(key), kind):
            raise StrategyFileError(f"{path} is damaged: field {key!r} is missing or not a "
                                    f"{kind.__name__}")
    return StrategyFile(doc, str(path))


class ControllerError(SymregError):
    """An observation that contradicts what the controller knows, or a misuse."""


class Controller:
    """Runs a strategy file on a robot: ``observe`` what is seen, ask ``next`` where to go.

    ``next()`` returns the next region's name, or None when the robot should stop (the task
    is done). Observations that contradict the controller's knowledge are refused.
    """

    def __init__(self, file: StrategyFile, backend: str = "cudd"):
        doc = file.doc
        self.file = file
        try:
            self.regions = [name for name, _ in doc["regions"]]
            self.facts = [(name, kind, list(domain), set(where))
                          for name, kind, domain, where in doc["facts"]]
            self.layout = Layout.from_json(doc["layout"])
            self.order = list(self.layout.order)
            self.step_table = doc["stages"]["step"]
            self.accepting = set(doc["stages"]["accepting"])
            self.stage = doc["stages"]["initial"]
            self.bdd = Backend(backend)
            self.bdd.declare(self.order)
            roots = from_nodes(self.bdd, doc["bdd"]["nodes"], doc["bdd"]["roots"], self.order)
            self.moves = roots["moves"]
        except (KeyError, TypeError, ValueError) as error:
            raise StrategyFileError(f"{file.path} is damaged ({error})") from None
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
            self.expected = None
            return None
        here = self.layout.assignment(self.regions.index(self.region), self.stage,
                                      tuple(self.knowledge))
        u = self.bdd.let(here, self.moves)
        if u == self.bdd.false:
            raise ControllerError(f"the strategy has no move in {self.region!r} with this "
                                  "knowledge (is the world the strategy's?)")
        pick = self.bdd.pick(u, care_vars=list(self.layout.xp))
        self.expected = self.regions[self.layout.decode_next(pick)]
        return self.expected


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
        target = controller.next()
        edge = next((e for e in world.out_edges[region] if e.target == target), None)
        if edge is None or not world.exists(edge, actual):
            break
        region = target
        path.append(region)
        cost += edge.cost
        controller.observe(region, seen(region))
    return path, controller.done, cost

"""Exporting a strategy file: a readable decision diagram (DOT, SVG) or the raw BDD (JSON,
DDDMP).

The readable diagram decides on named multi-valued variables — the current region, the task
stage, then each hidden fact (unknown / its values) — and ends in leaves "go to R" or "stop".
It is the strategy BDD reduced over those variables: a decision whose branches all lead to
the same sub-diagram is skipped, and assignments the arena cannot reach are left out (they
are don't-cares), so the diagram only asks what matters where the robot can be.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import tempfile
from pathlib import Path

from symreg.errors import SymregError
from symreg.runtime.files import write_atomic
from symreg.strategy import StrategyFile
from symreg.bdd.encoding import Layout, code

FORMATS = ("dot", "svg", "json", "dddmp")


class _Diagram:
    def __init__(self, file: StrategyFile):
        doc = file.doc
        self.layout = file.layout
        self.bdd, roots = file.bdds()
        self.moves, self.stop, self.care = roots["moves"], roots["stop"], roots["reachable"]
        self.impossible = roots.get("impossible", self.bdd.false)   # a task where possible
        self.rule = "rule" in doc    # where the table has no move, the exploration rule
        self.regions = [name for name, _ in doc["regions"]]
        L = self.layout
        stages = len(doc["stages"]["step"])
        self.variables = [
            ("region", [(r, code(self.bdd, L.x, i)) for i, r in enumerate(self.regions)]),
            ("task stage", [(f"q{q}", code(self.bdd, L.q, q)) for q in range(stages)])]
        for f, (name, _, domain, _) in enumerate(doc["facts"]):
            known = self.bdd.var(L.known[f])
            values = [("unknown", ~known & code(self.bdd, L.value[f], 0))]
            values += [(v, known & code(self.bdd, L.value[f], i)) for i, v in enumerate(domain)]
            self.variables.append((name, values))
        self.nodes: list[tuple[str, list]] = []   # (label, [(edge label, child id)]) or leaves
        self.memo: dict = {}

    def build(self) -> int:
        return self._node(0, self.moves, self.stop, self.impossible, self.care)

    def _node(self, level: int, moves, stop, impossible, care) -> int:
        key = (level, moves, stop, impossible, care)
        if key in self.memo:
            return self.memo[key]
        if level == len(self.variables):
            result = self._leaf(moves, stop, impossible)
        else:
            name, values = self.variables[level]
            children = []
            for label, cube in values:
                if (care & cube) != self.bdd.false:
                    sub = [self.bdd.exist(_support_of(self.layout, level), u & cube)
                           for u in (moves, stop, impossible, care)]
                    children.append((label, self._node(level + 1, *sub)))
            if len({c for _, c in children}) == 1:
                result = children[0][1]
            else:
                self.nodes.append((name, children))
                result = len(self.nodes) - 1
        self.memo[key] = result
        return result

    def _leaf(self, moves, stop, impossible) -> int:
        if stop == self.bdd.true:
            label = "stop"
        elif impossible == self.bdd.true:
            label = "stop: the task is impossible here"
        elif moves == self.bdd.false:
            label = "explore (the rule decides from here)" if self.rule else "no move"
        else:
            pick = self.bdd.pick(moves, care_vars=list(self.layout.xp))
            label = f"go to {self.regions[self.layout.decode_next(pick)]}"
        for i, (text, children) in enumerate(self.nodes):
            if children is None and text == label:
                return i
        self.nodes.append((label, None))
        return len(self.nodes) - 1

    def dot(self, title: str) -> str:
        root = self.build()
        lines = ["digraph strategy {", f'  label="{_escape(title)}"; labelloc=t;',
                 "  node [fontname=Helvetica]; edge [fontname=Helvetica, fontsize=10];"]
        for i, (text, children) in enumerate(self.nodes):
            shape = "box, style=rounded" if children is None else "ellipse"
            lines.append(f'  n{i} [label="{_escape(text)}", shape={shape}];')
            if children:
                grouped: dict[int, list[str]] = {}
                for label, child in children:
                    grouped.setdefault(child, []).append(label)
                for child, labels in grouped.items():
                    lines.append(f'  n{i} -> n{child} [label="{_escape(", ".join(labels))}"];')
        lines.append(f"  root [shape=point]; root -> n{root};")
        lines.append("}")
        return "\n".join(lines) + "\n"


def _support_of(layout: Layout, level: int) -> list[str]:
    """The BDD variables of the multi-valued variable at ``level``."""
    if level == 0:
        return list(layout.x)
    if level == 1:
        return list(layout.q)
    f = level - 2
    return [layout.known[f], *layout.value[f]]


def _escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def export(file: StrategyFile, fmt: str) -> str | bytes:
    """The strategy in ``fmt``: text for dot/json/dddmp, bytes for svg."""
    doc = file.doc
    values = doc["values"]
    regret = values.get("regret")
    ties = f" (tie-break {file.tie_break})" if file.tie_break not in (None, "none") else ""
    title = f"{doc['world']}: {doc['method']} strategy{ties}, " + (
        "does not guarantee the task" if regret is None else
        f"regret {regret}" if values.get("optimal") is not False else
        f"regret at most {regret}, not proven least (at least {values['lower_bound']})")
    if "rule" in doc:
        title += "; past its table, the exploration rule"
    if fmt == "dot":
        return _Diagram(file).dot(title)
    if fmt == "svg":
        dot = shutil.which("dot")
        if dot is None:
            raise SymregError("SVG needs graphviz's `dot` program, which is not installed; "
                              "export with --format dot and render it elsewhere")
        result = subprocess.run([dot, "-Tsvg"], input=_Diagram(file).dot(title).encode(),
                                capture_output=True, timeout=600)
        if result.returncode != 0:
            raise SymregError(f"graphviz failed: {result.stderr.decode(errors='replace').strip()}")
        return result.stdout
    if fmt == "json":
        bdd = doc["bdd"]
        return json.dumps({"variables": doc["layout"]["order"], "nodes": bdd["nodes"],
                           "roots": bdd["roots"], "node_format": "[variable index, low, high]; "
                           "ids 0 and 1 are false and true"}, sort_keys=True) + "\n"
    if fmt == "dddmp":
        bdd, roots = file.bdds()
        moves = roots["moves"]
        with tempfile.TemporaryDirectory() as scratch:
            path = Path(scratch) / "moves.dddmp"
            bdd.manager.dump(str(path), [moves], filetype="dddmp")
            return path.read_text()
    raise SymregError(f"unknown export format {fmt!r}; choose one of {', '.join(FORMATS)}")


def export_to(file: StrategyFile, fmt: str, out: str | None) -> str | bytes | None:
    """Write the export to ``out`` atomically, or return it for printing."""
    data = export(file, fmt)
    if out is None:
        return data
    write_atomic(out, data)
    return None

"""The rows of a sweep as CSV: written atomically after every run, read back (numbers parsed)
for tables and plots without running anything."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Iterable

from symreg.errors import SymregError
from symreg.runtime.files import write_atomic
from symreg.bench.sweep import RUN_KEY

COLUMNS = ("family", "size", "doors", "scale", "seed", "engine", "backend", "method", "tie_break",
           "where_possible", "anytime", "status", "time_limit", "seconds", "wall_seconds",
           "peak_rss_mb", "bdd_nodes", "layers", "b_method", "ties", "regret", "lower_bound", "gap",
           "optimal", "expected_cost", "winnable", "arena_vertices", "load_avg", "error")
INTS = ("size", "doors", "scale", "seed", "bdd_nodes", "layers", "regret", "lower_bound",
        "arena_vertices")
FLOATS = ("seconds", "wall_seconds", "peak_rss_mb", "time_limit", "load_avg", "anytime", "gap",
          "expected_cost")


def columns(rows: Iterable[dict]) -> list[str]:
    """COLUMNS, then every phase column in order of first appearance."""
    phases: dict[str, None] = {}
    for row in rows:
        for k in row:
            if k.startswith("phase_"):
                phases.setdefault(k)
    return list(COLUMNS) + list(phases)


def to_csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns(rows), extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if v is None else v) for k, v in row.items()})
    return buffer.getvalue()


def write_csv(rows: list[dict], path: str | Path) -> None:
    write_atomic(path, to_csv(rows))


def _number(kind, text: str, where: str, column: str):
    try:
        return kind(text)
    except ValueError:
        raise SymregError(f"{where}: {column} is {text!r}, not a number") from None


def read_csv(paths: Iterable[str | Path]) -> list[dict]:
    """Rows of CSV files written by ``write_csv`` (numbers parsed back). A run (same family,
    size, doors, seed, engine, backend, method) found in several files is taken from the last."""
    rows: dict[tuple, dict] = {}
    for path in paths:
        try:
            text = Path(path).read_text()
        except OSError as error:
            raise SymregError(f"cannot read {path}: {error.strerror}") from None
        reader = csv.DictReader(io.StringIO(text))
        for raw in reader:
            where = f"{path}:{reader.line_num}"
            if None in raw:  # the fields past the header's (files of other runs joined)
                raise SymregError(f"{where}: the row has more fields than the header names")
            row: dict = {}
            for k, v in raw.items():
                if v == "" or v is None:
                    row[k] = None
                elif k in INTS:
                    row[k] = _number(int, v, where, k) if k != "size" or v.isdigit() else v
                elif k in FLOATS or k.startswith("phase_"):
                    row[k] = _number(float, v, where, k)
                elif k in ("winnable", "where_possible", "optimal"):
                    row[k] = v == "True"
                else:
                    row[k] = v
            row.setdefault("scale", 1)  # CSVs from before cost scales
            row.setdefault("tie_break", None)  # and before the tie-break
            row.setdefault("where_possible", False)  # and before tasks where possible
            row.setdefault("anytime", None)  # and before anytime answers
            if not set(RUN_KEY) | {"status"} <= row.keys():
                raise SymregError(f"{path} is not a CSV written by symreg bench")
            key = tuple(row[k] for k in RUN_KEY)
            rows.pop(key, None)  # the later file's run, in the later file's place
            rows[key] = row
    return list(rows.values())

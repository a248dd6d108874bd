"""The values of arguments that argparse's own types do not read: costs, cells, points and
labels of the map commands, sizes, limits and method lists. Each raises ArgumentTypeError with
what it expected. The names keep their leading underscore: argparse names a type by its
function's name when it fails otherwise ("invalid _size value: '²'"), so they are part of what
the command line prints."""

from __future__ import annotations

import argparse
import math

from symreg.api import METHODS


def _rescue(text: str) -> int | str:
    if text == "sum":
        return text
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer cost or `sum`") from None


def _cell(text: str) -> tuple[int, int]:
    row, _, col = text.partition(",")
    if not (row.strip().isdigit() and col.strip().isdigit()):
        raise argparse.ArgumentTypeError(f"{text!r} is not a cell ROW,COL")
    return int(row), int(col)


def _label(text: str) -> tuple[str, tuple[int, int]]:
    name, eq, cell = text.partition("=")
    if not eq or not name.isidentifier():
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=ROW,COL")
    return name, _cell(cell)


def _point(text: str) -> tuple[float, float]:
    x, _, y = text.partition(",")
    try:
        point = float(x), float(y)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a point X,Y (metres)") from None
    if not all(map(math.isfinite, point)):
        raise argparse.ArgumentTypeError(f"{text!r} is not a point X,Y (metres)")
    return point


def _point_label(text: str) -> tuple[str, tuple[float, float]]:
    name, eq, point = text.partition("=")
    if not eq or not name.isidentifier():
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=X,Y")
    return name, _point(point)


def _size(text: str) -> int | str:
    return int(text) if text.isdigit() else text


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number")
    return value


def _gap(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 <= value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a fraction from 0 to below 1 "
                                         "(0.05 for 5 %)")
    return value


def _count(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of at least 1")
    return int(text)


def _methods(text: str) -> list[str]:
    methods = [m.strip() for m in text.split(",")]
    unknown = [m for m in methods if m not in METHODS]
    if unknown or not methods:
        raise argparse.ArgumentTypeError(f"unknown method {unknown[0] if unknown else text!r}; "
                                         f"choose among {', '.join(METHODS)}")
    if len(set(methods)) < len(methods):
        raise argparse.ArgumentTypeError(f"a method is given twice in {text!r}")
    return methods

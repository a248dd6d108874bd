"""Input and output files. Every file argument is declared with ``add_input`` or
``add_output``; ``check_paths`` checks them all before a command runs: no output may be an
input of the same command or another output."""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path

from symreg.errors import SymregError


@dataclass(frozen=True)
class Output:
    dest: str
    flag: str
    suffixes: tuple[str, ...] = ()     # what the writer produces; another suffix is refused
    companion: str | None = None       # a second file written next to it with this suffix


def add_input(p: argparse.ArgumentParser, *flags: str, **options) -> None:
    action = p.add_argument(*flags, **options)
    p.set_defaults(inputs=(p.get_default("inputs") or ()) + ((action.dest, flags[-1]),))


def add_output(p: argparse.ArgumentParser, *flags: str, suffixes: tuple[str, ...] = (),
               companion: str | None = None, **options) -> None:
    action = p.add_argument(*flags, **options)
    rule = Output(action.dest, flags[-1], suffixes, companion)
    p.set_defaults(outputs=(p.get_default("outputs") or ()) + (rule,))


def _paths(value) -> list[str]:
    return [] if value is None else [value] if isinstance(value, str) else list(value)


def check_paths(args) -> None:
    """Refuse an output that would overwrite an input or another output (after resolving
    symbolic links; hard links too, for files that exist), and a suffix its writer ignores."""
    taken = [(path, f"the input {path}") for dest, _ in getattr(args, "inputs", ())
             for path in _paths(getattr(args, dest))]
    for rule in getattr(args, "outputs", ()):
        for path in _paths(getattr(args, rule.dest)):
            written = [path] + ([str(Path(path).with_suffix(rule.companion))]
                                if rule.companion else [])
            for out in written:
                for other, what in taken:
                    if same_file(out, other):
                        raise SymregError(f"refusing to write {out} ({rule.flag}): it is "
                                          f"{what}")
                taken.append((out, f"written by {rule.flag} too"))
            suffix = Path(path).suffix.lower()
            if rule.suffixes and suffix not in rule.suffixes:
                raise SymregError(f"{rule.flag} writes {' or '.join(rule.suffixes)} files; "
                                  f"{path} has the suffix {suffix or '(none)'!r}")


def same_file(a: str, b: str) -> bool:
    if Path(a).resolve() == Path(b).resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist yet
        return False

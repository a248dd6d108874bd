"""``symreg export``: a strategy file as a decision diagram or raw BDD, to a file or stdout."""

from __future__ import annotations

import sys

from symreg.strategy import read as read_strategy
from symreg.outputs.export import export_to
from symreg.cli.common import EXIT_OK


def export_command(args) -> int:
    data = export_to(read_strategy(args.strategy), args.format, args.output)
    if data is not None:
        if isinstance(data, bytes):
            sys.stdout.buffer.write(data)
        else:
            sys.stdout.write(data)
    return EXIT_OK

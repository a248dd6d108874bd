"""``symreg check``: each spec read, checked and translated, and its sizes printed."""

from __future__ import annotations

import json
import sys

from symreg.errors import SymregError
from symreg.outputs.report import format_summary
from symreg.cli.common import EXIT_ERROR, EXIT_OK, load_spec


def check_command(args) -> int:
    """Every file is checked and reported: its summary, or its error on stderr (with --json,
    also as the file's object, one file's too)."""
    results, failed = [], False
    for path in args.specs:
        try:
            results.append({"spec": path, **load_spec(path).summary()})
        except SymregError as error:
            if len(args.specs) == 1 and not args.json:
                raise
            print(error, file=sys.stderr)
            results.append({"spec": path, "error": str(error)})
            failed = True
            continue
        if not args.json:
            print(format_summary(results[-1]))
    if args.json:
        print(json.dumps(results[0] if len(results) == 1 else results, indent=2))
    return EXIT_ERROR if failed else EXIT_OK

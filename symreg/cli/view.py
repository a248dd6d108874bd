"""``symreg view``: a strategy file as one self-contained web page (docs/view.md)."""

from __future__ import annotations

from pathlib import Path

from symreg.errors import SymregError
from symreg.strategy import read as read_strategy
from symreg.cli.common import EXIT_OK, load_spec
from symreg.cli.paths import same_file


def view_command(args) -> int:
    from symreg.outputs.view import write_page

    output = args.output or str(Path(args.strategy).with_suffix(".html"))
    if same_file(output, args.strategy) or same_file(output, args.spec):
        raise SymregError(f"refusing to write {output}: it is an input; give -o PAGE.html")
    data = write_page(load_spec(args.spec, args), read_strategy(args.strategy), output)
    rule = ", the exploration rule after them (played by the page)" if data["rule"] else ""
    print(f"wrote {output}: {len(data['tree']['vertices'])} knowledge states of the "
          f"{data['method']} strategy on {data['world']}{rule}")
    return EXIT_OK

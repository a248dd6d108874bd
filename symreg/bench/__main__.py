"""``python -m symreg.bench --child PARAMS``: the process of one run (symreg.bench.child)."""

import sys

from symreg.bench.child import main

sys.exit(main(sys.argv[1:]))

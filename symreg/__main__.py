"""``python -m symreg`` is the ``symreg`` command."""

import sys

from symreg.cli import main

sys.exit(main())

"""``python -m symreg`` is the ``symreg`` command."""

import sys

from .cli import main

sys.exit(main())

"""symreg: minimum-regret strategies for co-safe LTL tasks in partially-known worlds."""

__version__ = "0.1.0"

"""The solve in one place: the problem, the engine picked for it, the certification and the
expected cost, the solution."""

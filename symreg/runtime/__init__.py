"""The run-time limits a user sets: the deadline, the memory limit, progress, atomic files."""

"""Worlds made from maps and generators: occupancy grids (MovingAI, ROS map_server), their
segmentation into regions and doorways, Canadian Traveller graphs, and the generated families."""

WHERE_POSSIBLE = True
"""What an imported world owes, unless told: its task only where possible. Every doorway of a
map (every edge of a graph) may be unknown, and some worlds then cut the goal off; owing the task
there would leave no strategy at all. Every import, in Python and on the command line (``--must``
owes it everywhere), takes this default."""

"""Worlds made from maps and generators: occupancy grids (MovingAI, ROS map_server), their
segmentation into regions and doorways, Canadian Traveller graphs, and the generated families."""

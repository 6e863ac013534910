"""Wearable guidance graph: algorithms (plain numpy modules here) and their ROS 2 nodes (``nodes/``)."""

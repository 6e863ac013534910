# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Wearable guidance graph.

Algorithms (plain numpy modules here) and their ROS 2 nodes (``nodes/``).
"""

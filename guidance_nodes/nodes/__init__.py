# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""rclpy nodes: each module wires parameters, topics and diagnostics around an algorithm."""

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""rclpy plumbing shared by the nodes: parameters, diagnostics, QoS profiles and the runner."""

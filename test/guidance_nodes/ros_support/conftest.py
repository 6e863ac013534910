# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the ros_support tests."""
from __future__ import annotations

import pytest
import rclpy


@pytest.fixture
def context():
    """Give each test a fresh rclpy context, so tests never share global rclpy state."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)

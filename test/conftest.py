# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test session set-up: isolate DDS traffic (localhost discovery, a domain id of our own).

The id (1..101, Jazzy's safe range on Linux) is locked through ros_support.dds_isolation, the
same locks benchmarks and recordings take, so a test session never shares a domain with them.
GUIDANCE_TEST_DOMAIN_ID, when set, is used as it is (processes a session starts inherit it).
"""
from __future__ import annotations

import os

from guidance_nodes.ros_support.dds_isolation import claim_domain_id

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
if 'GUIDANCE_TEST_DOMAIN_ID' not in os.environ:
    os.environ['GUIDANCE_TEST_DOMAIN_ID'] = str(claim_domain_id())
os.environ['ROS_DOMAIN_ID'] = os.environ['GUIDANCE_TEST_DOMAIN_ID']

# The graph's Fast DDS profile, for nodes started by tests and for rclpy used inside tests.
from guidance_nodes.ros_support.transport import ensure_transport_profile  # noqa: E402

ensure_transport_profile()

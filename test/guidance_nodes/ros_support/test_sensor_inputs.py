# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
What a sensor input says about the publishers it matched.

The DDS side is nodes/test_best_effort_inputs.py.
"""
from __future__ import annotations

from guidance_nodes.ros_support.sensor_inputs import describe_publishers
from guidance_nodes.ros_support.sensor_inputs import sensor_qos
from rclpy.qos import qos_profile_sensor_data
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy


def test_the_subscription_profile_is_best_effort_and_volatile_with_the_queue_asked_for():
    qos = sensor_qos(10)
    assert qos.reliability == ReliabilityPolicy.BEST_EFFORT and qos.depth == 10
    assert qos.durability == qos_profile_sensor_data.durability


def test_publishers_are_counted_by_their_reliability():
    assert describe_publishers([]) == 'best-effort subscription; no publisher'
    assert (
        describe_publishers([ReliabilityPolicy.RELIABLE])
        == 'best-effort subscription; publishers: 1 reliable')
    mixed = [ReliabilityPolicy.BEST_EFFORT, ReliabilityPolicy.RELIABLE,
             ReliabilityPolicy.BEST_EFFORT]
    assert (
        describe_publishers(mixed)
        == 'best-effort subscription; publishers: 1 reliable, 2 best-effort')
    assert (
        describe_publishers([QoSProfile(depth=1).reliability])
        == 'best-effort subscription; publishers: 1 reliable')

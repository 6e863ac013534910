# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""QoS profiles: values, and the latched profile really serves a late subscriber."""
from __future__ import annotations

from guidance_nodes.ros_support.qos import LATCHED_QOS
from guidance_nodes.ros_support.qos import STREAM_QOS
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import ReliabilityPolicy
from ros_support_helpers import spin_until
from std_msgs.msg import String


def test_profiles():
    assert STREAM_QOS.reliability == ReliabilityPolicy.RELIABLE and STREAM_QOS.depth == 5
    assert LATCHED_QOS.durability == DurabilityPolicy.TRANSIENT_LOCAL and LATCHED_QOS.depth == 1
    assert LATCHED_QOS.reliability == ReliabilityPolicy.RELIABLE


def test_latched_reaches_late_subscriber(context):
    pub_node = Node('latched_pub', context=context)
    sub_node = Node('latched_sub', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(pub_node)
    executor.add_node(sub_node)
    pub = pub_node.create_publisher(String, '/test/latched', LATCHED_QOS)
    pub.publish(String(data='first'))
    pub.publish(String(data='last grid'))
    got = []
    sub_node.create_subscription(String, '/test/latched', lambda m: got.append(m.data),
                                 LATCHED_QOS)
    assert spin_until(executor, lambda: got, timeout_s=20)
    assert got == ['last grid']     # depth 1: only the last one
    executor.shutdown()
    pub_node.destroy_node()
    sub_node.destroy_node()

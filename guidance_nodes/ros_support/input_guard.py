# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The checks a node runs on the sensor inputs it takes, each refusal said on /diagnostics.

    guard = InputGuard(node, health)
    # compared with the rig, said when it differs
    guard.watch_camera_info(topics.FISHEYE_INFO, rig.fisheye)
    # zero, negative, duplicate, out of order, ahead
    if not guard.stamp_ok(topics.FISHEYE_IMAGE, msg):
        return   # refused and counted: nothing answered

Refusals go to NodeHealth.reject with the topic and the reason's code, so /diagnostics counts
each kind per topic and the log says each kind at most once per LOG_THROTTLE_S.
"""

from __future__ import annotations

from typing import Any

from guidance_nodes.camera_info_check import CameraInfoCheck
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.sensor_inputs import sensor_qos
from guidance_nodes.stamp_check import StampCheck
from guidance_nodes.topics import relative
from msg_adapters import stamp_to_ns
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo


class InputGuard:
    """Stamp checks per input topic and camera_info checks against the rig, for one node."""

    def __init__(self, node: Node, health: NodeHealth) -> None:
        self._node, self._health = node, health
        self._stamps: dict[str, StampCheck] = {}
        self._infos: list[CameraInfoCheck] = []

    def stamp_ok(self, topic: str, msg: Any) -> bool:
        """May the node take this frame of topic? When not, the refusal is counted and said."""
        check = self._stamps.get(topic)
        if check is None:
            check = self._stamps[topic] = StampCheck()
        failure = check.check(stamp_to_ns(msg.header.stamp),
                              self._node.get_clock().now().nanoseconds)
        if failure is not None:
            self._health.reject(failure, topic=topic)
        return failure is None

    def watch_camera_info(self, topic: str, intrinsics: Any) -> None:
        """
        Subscribe to topic's CameraInfo and say every one that does not fit the rig's intrinsics.

        The topic is relative and the subscription best effort (like the images: from reliable and
        best-effort drivers alike).
        """
        check = CameraInfoCheck(intrinsics)
        self._infos.append(check)

        def on_info(msg: CameraInfo) -> None:
            failure = check.check(msg)
            if failure is not None:
                self._health.reject(failure, topic=topic)
        self._node.create_subscription(CameraInfo, relative(topic), on_info,
                                       sensor_qos(STREAM_QOS.depth))


__all__ = ['InputGuard']

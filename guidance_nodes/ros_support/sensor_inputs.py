# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Subscriptions to the contract's sensor inputs that take reliable and best-effort publishers.

Third-party camera drivers publish best-effort (rclpy's qos_profile_sensor_data, rclcpp's
SensorDataQoS); our drivers and the bag player publish reliable: the subscriptions take both
alike. A reliable reader refuses a best-effort writer ("offering incompatible QoS": not one frame
arrives), while a best-effort reader matches both. On one machine the frames go through shared
memory (config/fastdds.xml), where a best-effort reader of a reliable writer loses nothing the
reliable reader would have kept: lockstep replay still waits for every answer, and the reader's
queue is as deep as before.

Which publishers each input matched, and with which reliability, is on /diagnostics
(`input <topic>`) and in the log whenever it changes.
"""
from __future__ import annotations

from typing import Any, Callable

from guidance_nodes.ros_support.diagnostics import NodeHealth
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.subscription import Subscription

CHECK_PERIOD_S = 2.0     # how often the matched publishers are looked up (a graph query, ~0.1 ms)
_POLICY_NAMES = {ReliabilityPolicy.RELIABLE: 'reliable',
                 ReliabilityPolicy.BEST_EFFORT: 'best-effort'}


def sensor_qos(depth: int) -> QoSProfile:
    """Best effort, keep last `depth`, volatile: matches reliable and best-effort publishers."""
    return QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST,
                      depth=depth, durability=DurabilityPolicy.VOLATILE)


def describe_publishers(reliabilities: list[Any]) -> str:
    """'best-effort subscription; publishers: 1 reliable, 1 best-effort' (or 'no publisher')."""
    if not reliabilities:
        return 'best-effort subscription; no publisher'
    counts: dict[str, int] = {}
    for policy in reliabilities:
        name = _POLICY_NAMES.get(policy, str(getattr(policy, 'name', policy)).lower())
        counts[name] = counts.get(name, 0) + 1
    listed = ', '.join(f'{n} {name}' for name, n in sorted(counts.items(), reverse=True))
    return f'best-effort subscription; publishers: {listed}'


class SensorInputs:
    """
    A node's sensor-input subscriptions.

    And, every CHECK_PERIOD_S, the publishers each matched.
    """

    def __init__(self, node: Node, health: NodeHealth, *,
                 period_s: float = CHECK_PERIOD_S) -> None:
        self._node = node
        self._health = health
        self._subscriptions: list[Subscription] = []
        self._said: dict[str, str] = {}
        self._timer = node.create_timer(period_s, self.check)

    def subscribe(self, msg_type: type, topic: str, callback: Callable[[Any], None], *,
                  depth: int) -> Subscription:
        """
        Subscribe best-effort to `topic`.

        Relative: the node's namespace and remappings apply.
        """
        subscription = self._node.create_subscription(msg_type, topic, callback, sensor_qos(depth))
        self._subscriptions.append(subscription)
        return subscription

    def check(self) -> dict[str, str]:
        """
        Return {resolved topic: what it matched}.

        Also set on /diagnostics and logged when it changed.
        """
        found = {}
        for subscription in self._subscriptions:
            topic = subscription.topic_name
            reliabilities = [
                p.qos_profile.reliability for p in self._node.get_publishers_info_by_topic(topic)
            ]
            found[topic] = text = describe_publishers(reliabilities)
            self._health.set_value(f'input {topic}', text)
            # Logged when it changes, but not the silence before the first publisher comes (the
            # raw and the compressed fisheye topics are both taken; one of them never has one).
            if self._said.get(topic, describe_publishers([])) != text:
                self._node.get_logger().info(f'input {topic}: {text}')
        self._said = found
        return found

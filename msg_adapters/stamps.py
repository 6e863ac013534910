# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""builtin_interfaces/Time <-> integer nanoseconds, and std_msgs/Header."""
from __future__ import annotations

from typing import Any

from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY

NS_PER_S = 1_000_000_000


def stamp_to_ns(stamp: Any) -> int:
    """Nanoseconds of a Time message (or of a Header, an rclpy Time, or an int)."""
    if isinstance(stamp, int):
        return stamp
    if hasattr(stamp, 'stamp'):          # a Header
        stamp = stamp.stamp
    if hasattr(stamp, 'nanoseconds'):    # rclpy.time.Time
        return int(stamp.nanoseconds)
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def ns_to_stamp(ns: int, *, types: MessageTypes = RCLPY) -> Any:
    """builtin_interfaces/Time of integer nanoseconds (nanosec always in [0, 1e9))."""
    sec, nanosec = divmod(int(ns), NS_PER_S)
    return types.new('builtin_interfaces/msg/Time', sec=sec, nanosec=nanosec)


def make_header(stamp_ns: int, frame_id: str, *, types: MessageTypes = RCLPY) -> Any:
    """std_msgs/Header with this stamp and frame."""
    return types.new('std_msgs/msg/Header', stamp=ns_to_stamp(stamp_ns, types=types),
                     frame_id=str(frame_id))


def header_to_ns(header: Any) -> int:
    """Nanoseconds of a Header's stamp."""
    return stamp_to_ns(header.stamp)

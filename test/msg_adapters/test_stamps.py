# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Stamps and headers: nanoseconds survive both libraries exactly."""
from __future__ import annotations

from msg_adapters import make_header
from msg_adapters import ns_to_stamp
from msg_adapters import ROSBAGS
from msg_adapters import stamp_to_ns
import pytest


@pytest.mark.parametrize('ns', [0, 1, 999_999_999, 1_000_000_000, 1_700_000_000_123_456_789, -1])
def test_roundtrip(types, ns):
    stamp = ns_to_stamp(ns, types=types)
    assert 0 <= stamp.nanosec < 1_000_000_000
    assert stamp_to_ns(stamp) == ns


def test_header(types, transport):
    header = make_header(1_700_000_000_123_456_789, 'fisheye_optical_frame', types=types)
    image = types.new('sensor_msgs/msg/Image', header=header)
    back = transport(image, types).header
    assert back.frame_id == 'fisheye_optical_frame'
    assert stamp_to_ns(back.stamp) == stamp_to_ns(back) == 1_700_000_000_123_456_789


def test_rosbags_defaults_are_complete():
    msg = ROSBAGS.new('sensor_msgs/msg/CameraInfo')
    assert msg.k.shape == (9,) and msg.d.shape == (0,) and msg.roi.do_rectify is False
    data = ROSBAGS.typestore.serialize_cdr(msg, msg.__msgtype__)
    assert ROSBAGS.typestore.deserialize_cdr(data, msg.__msgtype__).header.frame_id == ''

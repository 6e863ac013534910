# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""LaserScan <-> ranges: the sectors layout of the contract and the free-space scan."""
from __future__ import annotations

import math

from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import ranges_to_scan
from msg_adapters import scan_angles
from msg_adapters import scan_to_ranges
import numpy as np
import pytest


def test_sectors_layout(types, transport):
    ranges = np.array([1.0, 2.5, 20.0, np.inf, 0.0], np.float32)   # Right .. Left
    msg = ranges_to_scan(ranges, math.radians(-72), math.radians(36), 20.0,
                         make_header(3, 'user_footprint', types=types), types=types)
    msg = transport(msg, types)
    assert msg.angle_max == pytest.approx(math.radians(72))
    assert (msg.range_min, msg.range_max) == (0.0, 20.0)
    assert scan_to_ranges(msg).tobytes() == ranges.tobytes()
    np.testing.assert_allclose(np.degrees(scan_angles(msg)), [-72, -36, 0, 36, 72], atol=1e-9)


def test_free_space_scan(types, transport):
    ranges = np.linspace(0, 20, 181).astype(np.float32)
    msg = transport(ranges_to_scan(ranges, -math.pi / 2, math.radians(1), 20.0,
                                   make_header(3, 'user_footprint', types=types), range_min=0.3,
                                   types=types), types)
    assert len(msg.ranges) == 181 and msg.angle_max == pytest.approx(math.pi / 2)
    assert msg.range_min == pytest.approx(0.3)
    assert np.array_equal(scan_to_ranges(msg), ranges)


def test_bad(types):
    header = make_header(0, 'f', types=types)
    with pytest.raises(MessageError, match='1-D'):
        ranges_to_scan(np.zeros((2, 2)), 0.0, 0.1, 20.0, header, types=types)
    with pytest.raises(MessageError, match='angle_increment must be finite'):
        ranges_to_scan(np.zeros(3), 0.0, float('nan'), 20.0, header, types=types)

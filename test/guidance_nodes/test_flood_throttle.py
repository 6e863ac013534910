# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
flood_throttle.

A stream faster than max_rate_hz is thinned by stamps, the same frames for two nodes.
"""
from __future__ import annotations

from guidance_nodes.flood_throttle import FloodThrottle

MS = 1_000_000
T0 = 1_800_000_000_000_000_000


def _kept(stamps, rate_hz=40.0):
    throttle = FloodThrottle(rate_hz)
    return [s for s in stamps if throttle.admit(s)]


def test_camera_rates_and_bursts_pass_untouched():
    for period_ms in (1000 / 15, 1000 / 30, 1000 / 38):
        stamps = [T0 + int(i * period_ms * MS) for i in range(200)]
        assert _kept(stamps) == stamps
    burst = [T0 + i * 1000 * MS for i in range(5)] + [T0 + 4000 * MS + j
                                                      * MS for j in range(1, 25)]
    assert _kept(burst) == burst           # 25 frames within a second: under 40 per second


def test_a_flood_is_thinned_to_the_rate_the_same_frames_for_depth_and_fisheye():
    flood = [T0 + int(i * 1000 / 75 * MS) for i in range(750)]        # 10 s at 75 Hz
    depth, fisheye = _kept(flood), _kept(flood)
    assert depth == fisheye
    per_second = len([s for s in depth if s >= T0 + 2000 * MS]) / 8.0
    assert 35 <= per_second <= 40.5, per_second
    throttle = FloodThrottle(40.0)
    for s in flood:
        throttle.admit(s)
    assert throttle.skipped == len(flood) - len(depth)
    after = [T0 + 10_000 * MS + int(i * 1000 / 15 * MS) for i in range(1, 60)]
    kept_after = [s for s in after if throttle.admit(s)]
    assert kept_after == after[len(after) - len(kept_after):] and len(kept_after) >= len(after) - 1
    assert FloodThrottle(0.0).admit(T0) and FloodThrottle(0.0).admit(T0)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""stamp_check: stamps a node must not take are refused, each kind with its own code."""
from __future__ import annotations

from guidance_nodes.failure import Reason
from guidance_nodes.stamp_check import StampCheck

S = 1_000_000_000
NOW = 1_800_000_000 * S


def _codes(stamps, check=None, now=NOW):
    check = check or StampCheck()
    return [None if (f := check.check(s, now)) is None else f.code for s in stamps]


def test_good_streams_pass():
    assert _codes([100 * S + i * S // 15 for i in range(30)]) == [None] * 30
    # sim time before /clock: no clock to compare with
    assert _codes([100 * S], now=0) == [None]


def test_each_bad_stamp_is_refused_with_its_code_and_the_stream_goes_on():
    check = StampCheck()
    stamps = [100 * S, 0, -5 * S, 100 * S, 99 * S, NOW + 400 * 86_400 * S, 101 * S]
    assert _codes(stamps, check) == [None, Reason.STAMP_ZERO, Reason.STAMP_NEGATIVE,
                                     Reason.STAMP_DUPLICATE,
                                     Reason.STAMP_OUT_OF_ORDER, Reason.STAMP_AHEAD, None]
    assert check.last_ns == 101 * S
    assert '0 (no time)' in StampCheck().check(0, NOW).message
    assert 'days ahead' in StampCheck().check(NOW + 3 * 86_400 * S, NOW).message


def test_a_stream_restarted_earlier_is_taken_after_a_few_frames_in_order():
    check = StampCheck(restart_frames=5)
    assert check.check(500 * S, NOW) is None
    later = [10 * S + i * S // 15 for i in range(6)]
    assert _codes(later, check) == [Reason.STAMP_OUT_OF_ORDER] * 4 + [None, None]
    # Stamps going back and forth are no restart: refused as long as they come.
    jumpy = StampCheck(restart_frames=3)
    jumpy.check(500 * S, NOW)
    assert _codes([10 * S, 9 * S, 10 * S, 8 * S], jumpy) == [Reason.STAMP_OUT_OF_ORDER] * 4

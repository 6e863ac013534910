"""StampCache: exact first, else nearest within tolerance; bounded; drops counted."""
from __future__ import annotations

import numpy as np
import pytest

from guidance_nodes.stamp_pairing import StampCache, StampThrottle, newest_ready, seconds_to_ns

MS = 1_000_000


def filled(stamps_ms, *, tolerance_ms=40, capacity=10) -> StampCache:
    cache = StampCache(tolerance_ms * MS, capacity)
    for s in stamps_ms:
        cache.put(s * MS, f'item{s}')
    return cache


def test_exact_preferred_over_nearer_neighbours():
    cache = filled([100, 133, 166])
    assert cache.nearest(133 * MS) == (133 * MS, 'item133')


def test_nearest_within_tolerance():
    cache = filled([100, 133, 166])
    assert cache.nearest(140 * MS) == (133 * MS, 'item133')
    assert cache.nearest(160 * MS) == (166 * MS, 'item166')
    assert cache.nearest(206 * MS) == (166 * MS, 'item166')      # exactly at the tolerance
    assert cache.nearest(207 * MS) is None
    assert cache.nearest(59 * MS) is None
    assert len(cache) == 3                                       # nearest does not remove


def test_tie_takes_the_earlier():
    cache = filled([100, 120])
    assert cache.nearest(110 * MS)[0] == 100 * MS


def test_out_of_order_puts():
    cache = filled([300, 100, 200])
    assert [s for s, _ in cache] == [100 * MS, 200 * MS, 300 * MS]
    assert cache.latest() == (300 * MS, 'item300')


def test_capacity_evicts_oldest_stamp_and_counts():
    cache = filled([5, 1, 4, 2, 3], capacity=3)
    assert [s // MS for s, _ in cache] == [3, 4, 5]
    assert cache.dropped == 2


def test_replacing_a_stamp_is_not_a_drop():
    cache = filled([1, 2], capacity=2)
    cache.put(2 * MS, 'new')
    assert cache.nearest(2 * MS) == (2 * MS, 'new') and cache.dropped == 0 and len(cache) == 2


def test_pop_exact_and_pop_nearest():
    cache = filled([100, 133])
    assert cache.pop_exact(101 * MS) is None
    assert cache.pop_exact(100 * MS) == 'item100'
    assert cache.pop_exact(100 * MS) is None and len(cache) == 1
    assert cache.pop_nearest(150 * MS) == (133 * MS, 'item133') and len(cache) == 0
    assert cache.pop_nearest(150 * MS) is None


def test_discard_older():
    cache = filled([0, 50, 100, 150])
    assert cache.discard_older(140 * MS) == 2                    # 0 and 50 cannot pair any more
    assert [s // MS for s, _ in cache] == [100, 150] and cache.dropped == 2
    cache.clear()
    assert len(cache) == 0 and cache.latest() is None and cache.dropped == 2


def test_zero_tolerance_is_exact_only():
    cache = filled([100], tolerance_ms=0)
    assert cache.nearest(100 * MS) is not None and cache.nearest(100 * MS + 1) is None


def test_arguments_checked_and_seconds():
    with pytest.raises(ValueError):
        StampCache(-1, 3)
    with pytest.raises(ValueError):
        StampCache(1, 0)
    assert seconds_to_ns(0.04) == 40 * MS


def test_time_going_back_resets_the_cache():
    cache = StampCache(tolerance_ns=10, capacity=3)
    for stamp in (5_000_000_000, 5_100_000_000, 5_200_000_000):
        cache.put(stamp, stamp)
    cache.put(1_000_000_000, 'next bag')   # more than rewind_ns (1 s) back
    assert list(cache) == [(1_000_000_000, 'next bag')]
    assert cache.dropped == 3
    cache.put(900_000_000, 'slightly older')   # within rewind_ns: kept in order
    assert len(cache) == 2


def test_newest_ready_answers_the_present_and_drops_the_older():
    pending = [(30, True), (10, True), (40, False), (20, False)]     # (stamp, ready), any order
    backlog = newest_ready(pending, stamp_of=lambda p: p[0], is_ready=lambda p: p[1])
    assert backlog.newest == (30, True)
    assert backlog.skipped == [(10, True), (20, False)]                # older, ready or not
    assert backlog.waiting == [(40, False)]
    assert pending == [(30, True), (10, True), (40, False), (20, False)]   # input untouched


def test_newest_ready_with_nothing_ready_keeps_everything_waiting():
    backlog = newest_ready([(2, False), (1, False)], stamp_of=lambda p: p[0], is_ready=lambda p: p[1])
    assert backlog.newest is None and backlog.skipped == [] and backlog.waiting == [(1, False), (2, False)]


def test_throttle_halves_a_30_hz_stream_to_15_hz_with_jittered_stamps():
    rng = np.random.default_rng(1)
    stamps = (np.arange(60) * 1e9 / 30 + rng.uniform(-2e6, 2e6, 60)).astype(np.int64)
    throttle = StampThrottle(15.0)
    admitted = [int(s) for s in stamps if throttle.admit(int(s))]
    assert len(admitted) == 30 and throttle.skipped == 30
    assert np.all(np.diff(admitted) > 55e6)                          # never two within a period


def test_throttle_admits_every_frame_of_a_slower_stream_and_after_time_goes_back():
    throttle = StampThrottle(15.0)
    assert all(throttle.admit(i * 100_000_000) for i in range(10))    # 10 Hz: nothing skipped
    assert throttle.admit(5)                                          # a new bag starts earlier
    assert all(StampThrottle(0.0).admit(i) for i in range(5))         # 0: no limit
    with pytest.raises(ValueError):
        StampThrottle(-1.0)

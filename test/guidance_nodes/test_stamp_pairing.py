# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
StampCache and CapturePairing.

StampCache: exact first, else nearest within tolerance; bounded, drops counted.
"""
from __future__ import annotations

from guidance_nodes.stamp_pairing import CapturePairing
from guidance_nodes.stamp_pairing import Input
from guidance_nodes.stamp_pairing import newest_ready
from guidance_nodes.stamp_pairing import seconds_to_ns
from guidance_nodes.stamp_pairing import StampCache
from guidance_nodes.stamp_pairing import StampThrottle
import numpy as np
import pytest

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
    backlog = newest_ready([(2, False), (1, False)], stamp_of=lambda p: p[0],
                           is_ready=lambda p: p[1])
    assert (
        backlog.newest is None and backlog.skipped == []
        and backlog.waiting == [(1, False), (2, False)])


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


# -- CapturePairing: the per-capture rules, on a fake clock
# ----------------------------------------

class FakeClock:
    """Monotonic seconds that move only when told."""

    def __init__(self) -> None:
        self.now_s = 0.0

    def __call__(self) -> float:
        return self.now_s

    def advance(self, seconds: float) -> None:
        self.now_s = round(self.now_s + seconds, 9)   # 0.49 + 0.01 is 0.5, as a test means


def depth_pairing(clock: FakeClock, **kwargs) -> CapturePairing:
    """floor_expansion's inputs: a depth mask that settles, and a plane at the mask's stamp."""
    inputs = (Input('mask', capacity=90, settle=True), Input('plane', capacity=90, via='mask'))
    return CapturePairing(inputs, tolerance_ns=40 * MS, input_wait_s=0.5, clock=clock, **kwargs)


def depth_frame(pairing: CapturePairing, stamp_ms: int) -> None:
    """Return the mask and the plane of one depth frame ('m<ms>', 'p<ms>')."""
    pairing.put('mask', stamp_ms * MS, f'm{stamp_ms}')
    pairing.put('plane', stamp_ms * MS, f'p{stamp_ms}')


def answered_stamps(poll) -> list[int]:
    return [a.stamp_ns // MS for a in poll.answers]


def test_lockstep_feeding_answers_every_capture_once_in_stamp_order():
    # 15 Hz fisheye, 30 Hz depth with its own clock offset: every capture pairs inexactly.
    clock, answers = FakeClock(), []
    pairing = depth_pairing(clock)
    depth_ms = [7 + 33 * i for i in range(62)]
    fisheye_ms = [66 * i for i in range(1, 30)]
    feed = sorted([(s, 'depth') for s in depth_ms] + [(s, 'fisheye') for s in fisheye_ms])
    for stamp_ms, kind in feed:       # as a lockstep replay sends them: each message, then a look
        clock.advance(0.01)
        if kind == 'depth':
            depth_frame(pairing, stamp_ms)
        else:
            pairing.add(stamp_ms * MS, f'frame{stamp_ms}')
        answers += pairing.poll().answers
    assert [a.stamp_ns // MS for a in answers] == fisheye_ms           # each once, in stamp order
    # each with its nearest depth frame
    for a in answers:
        nearest = min(depth_ms, key=lambda d: (abs(d - a.stamp_ns // MS), d))
        assert (
            a.get('mask') == f'm{nearest}' and a.get('plane') == f'p{nearest}' and not a.waited_out
        )
    assert len(pairing) == 0 and pairing.counts()['answered'] == len(fisheye_ms)


def test_exact_stamps_pair_at_once_whatever_comes_first():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    depth_frame(pairing, 100)
    pairing.add(100 * MS, 'f100')                                      # inputs first
    assert [a.get('plane') for a in pairing.poll().answers] == ['p100']
    pairing.add(200 * MS, 'f200')                                      # capture first
    assert pairing.poll().answers == []
    depth_frame(pairing, 200)
    (answer,) = pairing.poll().answers
    assert (answer.capture, answer.get('mask'),
            answer.matches['mask'][0]) == ('f200', 'm200', 200 * MS)


def test_an_inexact_match_waits_until_settled():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    pairing.add(100 * MS, 'f100')
    depth_frame(pairing, 80)                     # before the capture: a closer one may still come
    assert pairing.poll().answers == []
    depth_frame(pairing, 113)                    # after it, and closer: the one to take
    (answer,) = pairing.poll().answers
    assert answer.get('mask') == 'm113' and answer.get('plane') == 'p113'


def test_an_inexact_match_after_the_capture_is_settled_at_once():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    pairing.add(100 * MS, 'f100')
    depth_frame(pairing, 120)
    assert [a.get('mask') for a in pairing.poll().answers] == ['m120']


def test_a_lone_earlier_match_is_taken_when_the_wait_is_over():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    pairing.add(100 * MS, 'f100')
    depth_frame(pairing, 75)                     # no period known yet: a closer one might come
    clock.advance(0.49)
    assert pairing.poll().answers == []
    clock.advance(0.01)
    (answer,) = pairing.poll().answers
    assert (
        answer.waited_out and answer.missing == () and answer.get('mask') == 'm75'
        and answer.get('plane') == 'p75')
    assert pairing.counts()['answered_after_wait'] == 1


@pytest.mark.parametrize('offset_ms, at_once', [(-20, True), (-25, True), (-29, True),
                                                (-35, False),
                                                (20, True), (25, True), (30, True)])
def test_a_depth_frame_before_its_fisheye_frame_pairs_as_one_after_it_does(offset_ms, at_once):
    # issue 16, point 6: 15 Hz captures whose depth frames are offset_ms off, and no depth frame
    # after the last one. Its depth frame pairs: before it, at once when the next depth frame (due
    # 67 ms later) would be further away, else when the wait is over; never "no floor".
    clock = FakeClock()
    pairing = depth_pairing(clock)
    answers = []
    for i in range(4):
        stamp_ms = 1000 + 67 * i
        if offset_ms < 0:
            depth_frame(pairing, stamp_ms + offset_ms)
            pairing.add(stamp_ms * MS, f'f{i}')
        else:
            pairing.add(stamp_ms * MS, f'f{i}')
            depth_frame(pairing, stamp_ms + offset_ms)
        answers += pairing.poll().answers
    if not at_once:
        assert [a.capture for a in answers] == ['f0', 'f1', 'f2']     # the last one waits
        clock.advance(0.5)
        answers += pairing.poll().answers
    last = answers[-1]
    assert [a.capture for a in answers] == ['f0', 'f1', 'f2', 'f3']
    assert (
        last.get('mask') == f'm{1201 + offset_ms}' and last.get('plane') == f'p{1201 + offset_ms}'
    )
    assert last.waited_out == (not at_once)


def test_an_earlier_match_still_waits_when_the_next_frame_may_be_closer():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    for stamp_ms in (34, 67):                    # 30 Hz depth: the next frame is due at 100
        depth_frame(pairing, stamp_ms)
    pairing.add(85 * MS, 'f85')                  # 67 is 18 ms before, 100 would be 15 ms after
    assert pairing.poll().answers == []
    depth_frame(pairing, 100)
    assert [a.get('mask') for a in pairing.poll().answers] == ['m100']


def test_the_stream_period_is_its_shortest_recent_interval():
    assert filled([]).period_ns() is None and filled([5]).period_ns() is None
    # a dropped frame does not lengthen it
    assert filled([0, 33, 99, 132]).period_ns() == 33 * MS


def test_a_capture_whose_inputs_never_come_is_answered_after_the_wait_with_what_there_is():
    clock = FakeClock()
    pairing = CapturePairing((Input('plane', 30), Input('obstacles', 30)), tolerance_ns=40 * MS,
                             input_wait_s=1.0, clock=clock)
    pairing.put('plane', 100 * MS, 'p100')
    pairing.add(100 * MS, 'mask100')
    clock.advance(0.999)
    assert pairing.poll().answers == [] and len(pairing) == 1
    clock.advance(0.001)
    (answer,) = pairing.poll().answers
    assert answer.waited_out and answer.missing == ('obstacles',)
    assert answer.get('plane') == 'p100' and answer.get('obstacles') is None
    assert len(pairing) == 0 and pairing.poll().answers == []          # answered once only


def test_needs_lets_a_capture_go_without_some_inputs():
    clock = FakeClock()
    no_floor = lambda capture, _matches: () if capture == 'empty' else ('plane',)   # noqa: E731
    pairing = CapturePairing((Input('plane', 30),), tolerance_ns=40 * MS, input_wait_s=1.0,
                             needs=no_floor,
                             clock=clock)
    pairing.add(100 * MS, 'floor')
    pairing.add(200 * MS, 'empty')
    poll = pairing.poll()
    # a later one does not wait
    assert [a.capture for a in poll.answers] == ['empty'] and len(pairing) == 1
    pairing.put('plane', 110 * MS, 'p110')
    assert [a.get('plane') for a in pairing.poll().answers] == ['p110']


def test_a_via_input_pairs_at_its_key_inputs_stamp():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    pairing.put('mask', 130 * MS, 'm130')
    pairing.put('plane', 100 * MS, 'p100')       # nearer the capture, but not of its depth frame
    pairing.put('plane', 130 * MS, 'p130')
    pairing.add(110 * MS, 'f110')
    (answer,) = pairing.poll().answers
    assert answer.get('plane') == 'p130'


def test_a_via_input_waits_for_its_own_frame_not_the_previous_one():
    clock = FakeClock()
    pairing = depth_pairing(clock)
    depth_frame(pairing, 67)
    # its plane is still on its way; p67 is within tolerance
    pairing.put('mask', 100 * MS, 'm100')
    pairing.add(110 * MS, 'f110')
    assert pairing.poll().answers == []
    pairing.put('plane', 100 * MS, 'p100')
    assert [a.get('plane') for a in pairing.poll().answers] == ['p100']


def side_branch(clock: FakeClock, **kwargs) -> CapturePairing:
    """Return the overlay's inputs: an image it cannot draw without, doors it waits for briefly."""
    inputs = (Input('image', 20, wait_s=2.0, required=True), Input('doors', 20, wait_s=0.3),
              Input('mask', 20))
    return CapturePairing(inputs, tolerance_ns=40 * MS, input_wait_s=0.5, newest_only=True,
                          clock=clock,
                          needs=lambda _capture, _matches: ('image', 'doors'), **kwargs)


def test_side_branch_answers_the_newest_ready_and_skips_the_backlog():
    clock = FakeClock()
    pairing = side_branch(clock)
    for stamp in (100, 166, 233, 300):
        pairing.add(stamp * MS, f'sectors{stamp}')
    for stamp in (100, 166, 233):
        pairing.put('image', stamp * MS, f'image{stamp}')
        pairing.put('doors', stamp * MS, f'doors{stamp}')
    poll = pairing.poll()
    assert answered_stamps(poll) == [233]
    # older: never answered late
    assert [p.stamp_ns // MS for p in poll.skipped] == [100, 166]
    # 300 still waits for its inputs
    assert len(pairing) == 1
    assert pairing.counts()['skipped_behind'] == 2
    # an input it does not wait for
    assert poll.answers[0].get('mask') is None


def test_side_branch_goes_without_what_it_need_not_wait_for_and_drops_without_what_it_must_have():
    clock = FakeClock()
    pairing = side_branch(clock)
    pairing.add(100 * MS, 's100')
    pairing.put('image', 100 * MS, 'i100')
    pairing.put('mask', 100 * MS, 'm100')
    pairing.add(500 * MS, 's500')                # its image never comes
    clock.advance(0.3)
    poll = pairing.poll()
    assert answered_stamps(poll) == [100] and poll.answers[0].missing == ('doors',)
    assert poll.answers[0].get('mask') == 'm100'
    clock.advance(1.7)
    poll = pairing.poll()
    assert poll.answers == [] and [p.capture for p in poll.dropped] == ['s500']
    assert pairing.counts()['dropped_without_input'] == 1 and len(pairing) == 0


def test_the_throttle_admits_at_most_max_rate_hz_of_stamp_time():
    clock = FakeClock()
    pairing = CapturePairing((Input('image', 10),), tolerance_ns=40 * MS, input_wait_s=0.5,
                             newest_only=True,
                             max_rate_hz=7.5, clock=clock)
    answered, throttled = [], []
    for i in range(30):                          # a 15 Hz camera, every capture ready at once
        stamp = i * 66_666_667
        pairing.put('image', stamp, i)
        pairing.add(stamp, i)
        poll = pairing.poll()
        answered += [a.capture for a in poll.answers]
        throttled += [a.capture for a in poll.throttled]
    assert answered == list(range(0, 30, 2)) and throttled == list(range(1, 30, 2))
    assert pairing.counts()['skipped_by_max_rate'] == 15 and pairing.counts()['answered'] == 15


def test_pairing_arguments_checked():
    with pytest.raises(ValueError):
        CapturePairing((Input('a', 3), Input('a', 3)), tolerance_ns=0, input_wait_s=0.5)
    with pytest.raises(ValueError):
        CapturePairing((Input('plane', 3, via='mask'), Input('mask', 3)), tolerance_ns=0,
                       input_wait_s=0.5)
    with pytest.raises(ValueError):
        CapturePairing((Input('a', 3),), tolerance_ns=0, input_wait_s=-1.0)

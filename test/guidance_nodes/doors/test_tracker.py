# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
DoorTracker.

Confirmation over captures, association gates, smoothing, what is published when a door is missed,
dropping, ids. Synthetic doors in user_footprint; the wearer walks towards them.
"""
from __future__ import annotations

import copy
from dataclasses import replace
import math

from guidance_nodes.doors.detector import Door
from guidance_nodes.doors.detector import DoorResult
from guidance_nodes.doors.detector import ONE_LINE
from guidance_nodes.doors.detector import TWO_LINE
from guidance_nodes.doors.tracker import DoorTracker
from guidance_nodes.doors.tracker import HYPOTHESIS
from guidance_nodes.doors.tracker import PREDICTED
from guidance_nodes.doors.tracker import TrackerOptions
from guidance_nodes.doors.tracker import VERIFIED
from guidance_nodes.errors import GuidanceError
from guidance_nodes.options import with_values
import numpy as np
import pytest

NS = 1_000_000_000
T0 = 1_700_000_000 * NS
LEFT_YAW = math.pi / 2          # a door in the left wall: x through it points left


def _door(x: float, y: float = 1.2, yaw: float = LEFT_YAW, width_m: float = 0.9,
          kind: str = 'panel') -> Door:
    return Door(centre_xyz=(x, y, 0.0), yaw_rad=yaw, width_m=width_m, height_m=2.05,
                thickness_m=0.12,
                score=0.8, kind=kind)


def _walk(rate_hz: float, seen: list[bool], *, x0_m: float = 4.0, step_m: float = 0.1,
          tracker: DoorTracker | None = None) -> list[list]:
    """
    Approach a left-wall door step_m per capture, verified in the captures marked True.

    Returns the published doors of each capture.
    """
    tracker = tracker or DoorTracker()
    out = []
    for k, verified in enumerate(seen):
        door = _door(x0_m - step_m * k)
        out.append(tracker.update(T0 + int(round(k * NS / rate_hz)),
                                  DoorResult(doors=[door] if verified else [])))
    return out


@pytest.mark.parametrize('rate_hz, step_m', [(3.0, 0.35), (15.0, 0.07)])
def test_a_door_seen_in_three_of_five_captures_is_confirmed_once(rate_hz, step_m):
    published = _walk(rate_hz, [True, False, True, False, True], step_m=step_m)
    assert [len(p) for p in published] == [0, 0, 1, 0, 1]        # from its second verification on
    # one id
    assert [p.track_id for ps in published for p in ps] == [published[2][0].track_id] * 2
    assert [p.newly_confirmed for ps in published for p in ps] == [True, False]
    assert all(p.evidence == VERIFIED for ps in published for p in ps)


def test_a_single_flash_is_not_confirmed():
    assert _walk(15.0, [False, True, False, False, False]) == [[], [], [], [], []]
    assert _walk(3.0, [True, False, False, False, False]) == [[], [], [], [], []]


def test_two_verifications_further_apart_than_the_window_do_not_confirm():
    options = TrackerOptions(confirm_window_s=0.5, drop_after_s=2.0)
    # 0.67 s apart
    published = _walk(3.0, [True, False, True], step_m=0.1, tracker=DoorTracker(options=options))
    assert published == [[], [], []]


def test_a_door_leaving_the_view_is_dropped():
    tracker = DoorTracker()
    published = _walk(3.0, [True, True, True, False, False, False, False, False], tracker=tracker)
    assert [len(p) for p in published] == [0, 1, 1, 0, 0, 0, 0, 0]
    assert tracker.tracks == 0 and tracker.counts.dropped == 1   # 1.2 s without a verification
    old_id = published[1][0].track_id
    # the same place later: a new door
    back = _walk(3.0, [True, True], x0_m=3.2, tracker=tracker)
    assert back[0] == [] and back[1][0].track_id != old_id


def test_the_drop_is_by_time_not_by_captures():
    # 10 missed captures at 15 Hz (0.67 s) keep the door; its id is the same when it comes back.
    seen = [True, True] + [False] * 10 + [True]
    published = _walk(15.0, seen, step_m=0.07)
    assert len(published[-1]) == 1 and published[-1][0].track_id == published[1][0].track_id
    assert not published[-1][0].newly_confirmed


def test_doors_on_opposite_walls_and_side_by_side_stay_apart():
    tracker = DoorTracker()
    for k in range(4):
        x = 4.0 - 0.35 * k
        # right wall; 1.6 m along the left
        doors = [_door(x), _door(x, y=-1.2, yaw=-LEFT_YAW), _door(x + 1.6)]
        published = tracker.update(T0 + k * NS // 3, DoorResult(doors=doors))
    assert len(published) == 3 and len({p.track_id for p in published}) == 3
    for p, door in zip(sorted(published, key=lambda p: p.track_id), doors):
        assert math.dist(p.door.centre_xyz, door.centre_xyz) < 0.05


@pytest.mark.parametrize('change', [
    {'x': 4.0 - 1.6},                                   # beyond the gate and the reacquisition
    {'yaw': LEFT_YAW + math.radians(40)},               # yaw beyond the gate
    {'yaw': -LEFT_YAW},                                 # the other sense: a door in the other wall
    {'width_m': 1.4},                                   # another width
])
def test_a_door_outside_the_gate_starts_a_new_track(change):
    tracker = DoorTracker()
    first = [tracker.update(T0 + k * NS // 15, DoorResult(doors=[_door(4.0)])) for k in range(2)]
    moved = {'x': 4.0, 'y': 1.2, 'yaw': LEFT_YAW, 'width_m': 0.9} | change
    after = tracker.update(T0 + 2 * NS // 15, DoorResult(doors=[_door(**moved)]))
    # the new one is tentative, the old one unmeasured
    assert len(first[1]) == 1 and after == []
    assert tracker.tracks == 2


def test_the_gate_grows_with_time():
    # 0.8 m from the prediction: outside the gate 1/15 s after the last measurement, inside 1/3 s
    # after.
    options = with_values(TrackerOptions(), {'gate.reacquire_distance_m': 0.0})
    for dt_ns, joined in ((NS // 15, False), (NS // 3, True)):
        tracker = DoorTracker(options=options)
        for k in range(3):
            tracker.update(T0 + k * dt_ns, DoorResult(doors=[_door(4.0)]))
        tracker.update(T0 + 3 * dt_ns, DoorResult(doors=[_door(4.0, y=1.2 - 0.8, yaw=LEFT_YAW)]))
        assert (tracker.tracks == 1) == joined


def test_a_far_miss_is_reacquired_with_its_id_and_pose():
    tracker = DoorTracker()
    published = _walk(3.0, [True, True, False], step_m=0.35, tracker=tracker)
    jumped = _door(4.0 - 0.35 * 3, y=1.2 + 1.05)          # swayed: 1.05 m off the prediction
    again = tracker.update(T0 + NS, DoorResult(doors=[jumped]))
    assert again[0].track_id == published[1][0].track_id
    # smoothing starts again there
    assert math.dist(again[0].door.centre_xyz, jumped.centre_xyz) < 1e-6


def test_smoothing_at_15_hz_reduces_the_detector_scatter_without_lag():
    rng = np.random.default_rng(0)
    tracker, errors, raw = DoorTracker(), [], []
    for k in range(45):                                   # 3 s at 15 Hz, the door 1 m/s nearer
        x_true = 5.0 - k / 15
        door = _door(x_true + rng.normal(0, 0.05), 1.2 + rng.normal(0, 0.05), LEFT_YAW
                     + math.radians(rng.normal(0, 2)))
        published = tracker.update(T0 + k * NS // 15, DoorResult(doors=[door]))
        if k >= 10:
            errors.append(math.dist(published[0].door.centre_xyz[:2], (x_true, 1.2)))
            raw.append(math.dist(door.centre_xyz[:2], (x_true, 1.2)))
    # 0.60-0.78 over seeds
    assert np.sqrt(np.mean(np.square(errors))) < 0.8 * np.sqrt(np.mean(np.square(raw)))
    assert max(errors) < 0.15


def test_smoothing_at_3_hz_follows_the_door():
    published = _walk(3.0, [True] * 8, step_m=0.35)
    for k, ps in enumerate(published[1:], start=1):
        assert math.dist(ps[0].door.centre_xyz, (4.0 - 0.35 * k, 1.2, 0.0)) < 0.03


def test_the_published_pose_stays_near_the_measurement():
    tracker = DoorTracker()
    for k in range(10):                                   # steady at 15 Hz: a confident prediction
        tracker.update(T0 + k * NS // 15, DoorResult(doors=[_door(4.0)]))
    step = _door(4.0, y=1.2 - 0.5)                       # inside the gate, far from the prediction
    published = tracker.update(T0 + 10 * NS // 15, DoorResult(doors=[step]))
    assert math.dist(published[0].door.centre_xyz,
                     step.centre_xyz) <= TrackerOptions().max_offset_m + 1e-9


def test_a_missed_confirmed_door_is_not_published_by_default_but_kept():
    published = _walk(15.0, [True, True, True, False, True], step_m=0.07)
    assert [len(p) for p in published] == [0, 1, 1, 0, 1]


def test_coasting_publishes_the_prediction_while_recent():
    options = TrackerOptions(coast_max_s=0.1)
    published = _walk(15.0, [True, True, True, False, False, True], step_m=0.07,
                      tracker=DoorTracker(options=options))
    assert [len(p) for p in published] == [0, 1, 1, 1, 0, 1]     # 1/15 s coasted, 2/15 s not
    assert published[3][0].evidence == PREDICTED
    assert math.dist(published[3][0].door.centre_xyz, (4.0 - 0.07 * 3, 1.2, 0.0)) < 0.03


def test_an_unverified_hypothesis_continues_a_confirmed_door():
    tracker = DoorTracker()
    _walk(15.0, [True, True], step_m=0.07, tracker=tracker)
    near = _door(4.0 - 0.07 * 2 + 0.05, kind='hypothesis')
    far = _door(4.0 - 0.07 * 2 + 1.0, kind='hypothesis')
    published = tracker.update(T0 + 2 * NS // 15, DoorResult(doors=[], candidates=[far, near]))
    assert len(published) == 1 and published[0].evidence == HYPOTHESIS
    assert math.dist(published[0].door.centre_xyz, near.centre_xyz) < 0.05
    assert published[0].door.kind == 'panel'             # what was verified, not the hypothesis


def _guess(x: float, jamb_col: float, y: float = 1.2, yaw: float = LEFT_YAW) -> Door:
    """Make an unverified One-line hypothesis: a jamb at a view column, a door guessed by it."""
    return replace(_door(x, y, yaw, kind='hypothesis'), hypothesis=ONE_LINE,
                   columns=(jamb_col, jamb_col + 40.0))


def test_a_hypothesis_is_published_as_measured_not_smoothed():
    tracker = DoorTracker()
    for k, yaw in enumerate((LEFT_YAW, LEFT_YAW - 0.12)):     # the yaw turns: the filter's trend
        tracker.update(T0 + k * NS // 3, DoorResult(doors=[_door(4.0 - 0.35 * k, yaw=yaw)]))
    guess = _guess(4.0 - 0.7, 100.0, yaw=LEFT_YAW - 0.2)
    published = tracker.update(T0 + 2 * NS // 3, DoorResult(doors=[], candidates=[guess]))
    assert len(published) == 1 and published[0].evidence == HYPOTHESIS
    assert (
        published[0].door.centre_xyz == guess.centre_xyz
        and published[0].door.yaw_rad == guess.yaw_rad)


def test_a_one_line_guess_long_after_the_last_measurement_continues_nothing():
    tracker = DoorTracker()
    _walk(3.0, [True, True], step_m=0.3, tracker=tracker)
    # 1 s later (another walk, door8 after door4)
    stamp = T0 + NS // 3 + NS
    published = tracker.update(stamp, DoorResult(doors=[], candidates=[_guess(3.7 - 0.9, 100.0)]))
    assert published == []
    two_line = replace(_guess(3.7 - 0.9, 100.0), hypothesis=TWO_LINE)
    tracker = DoorTracker()
    _walk(3.0, [True, True], step_m=0.3, tracker=tracker)
    # two jambs measured
    assert len(tracker.update(stamp, DoorResult(doors=[], candidates=[two_line]))) == 1


def test_a_guess_whose_jamb_has_both_sides_about_as_near_measures_nothing():
    tracker = DoorTracker()
    _walk(3.0, [True, True, True], step_m=0.3, tracker=tracker)   # predicted at 3.1 m
    wrong, right = _guess(3.1 + 0.4, 100.0), _guess(3.1 - 0.5, 101.0)   # the two sides of one jamb
    assert tracker.update(T0 + NS, DoorResult(doors=[], candidates=[wrong, right])) == []
    tracker = DoorTracker()
    _walk(3.0, [True, True, True], step_m=0.3, tracker=tracker)
    # the twin 0.8 m further: the prediction decides
    near, twin = _guess(3.1 + 0.05, 100.0), _guess(3.1 - 0.85, 101.0)
    [published] = tracker.update(T0 + NS, DoorResult(doors=[], candidates=[near, twin]))
    assert published.evidence == HYPOTHESIS and published.door.centre_xyz == near.centre_xyz


def test_hypotheses_neither_confirm_nor_keep_a_door():
    tracker = DoorTracker()
    tracker.update(T0, DoorResult(doors=[_door(4.0)]))
    published = [tracker.update(T0 + k * NS // 3, DoorResult(doors=[],
                                                             candidates=[_door(4.0 - 0.35 * k)]))
                 for k in range(1, 6)]
    assert published == [[]] * 5 and tracker.tracks == 0


def test_time_going_back_starts_afresh_without_reusing_ids():
    tracker = DoorTracker()
    first = _walk(3.0, [True, True], tracker=tracker)
    again = _walk(3.0, [True, True], tracker=tracker)     # the same stamps again: the next bag
    assert tracker.counts.resets == 1
    assert again[1][0].track_id != first[1][0].track_id


def test_disabled_publishes_every_verified_door_at_once():
    published = _walk(3.0, [True, False, True],
                      tracker=DoorTracker(options=TrackerOptions(enabled=False)))
    assert [len(p) for p in published] == [1, 0, 1]
    assert published[0][0].track_id != published[2][0].track_id


def test_the_result_is_not_modified():
    result = DoorResult(doors=[_door(4.0)], candidates=[_door(4.0), _door(2.0, kind='hypothesis')])
    before = copy.deepcopy(result)
    tracker = DoorTracker()
    tracker.update(T0, result)
    tracker.update(T0 + NS // 3, result)
    assert result.doors == before.doors and result.candidates == before.candidates


def test_options_refuse_confirmation_without_a_window():
    with pytest.raises(GuidanceError):
        TrackerOptions(confirm_captures=2, confirm_window_s=0.0)


def test_ids_start_where_told():
    published = _walk(3.0, [True, True], tracker=DoorTracker(first_id=1_000_000))
    assert published[1][0].track_id == 1_000_000

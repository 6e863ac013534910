# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door scores.

The 0.3 m / 20 deg rule, Hd, Dd and false doors per frame, truth from markers and bags.
"""
from __future__ import annotations

import math
from pathlib import Path

from guidance_nodes import topics
from guidance_nodes.scoring.doors import axis_difference_deg
from guidance_nodes.scoring.doors import confirmation_delays
from guidance_nodes.scoring.doors import is_match
from guidance_nodes.scoring.doors import marker_poses
from guidance_nodes.scoring.doors import read_truth_doors
from guidance_nodes.scoring.doors import score_frame
from guidance_nodes.scoring.doors import total
from guidance_nodes.scoring.doors import true_door_tracks
from msg_adapters import make_header
from msg_adapters import matrix_to_pose
from msg_adapters import ROSBAGS
import numpy as np
import pytest
from rosbags.rosbag2 import Writer


def pose(x: float, y: float, yaw_deg: float) -> np.ndarray:
    a = math.radians(yaw_deg)
    T = np.eye(4)
    T[:2, :2] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
    T[:2, 3] = (x, y)
    return T


def test_a_detection_is_true_within_30_cm_and_20_deg():
    truth = pose(3.0, 1.0, 90)
    assert is_match(pose(3.2, 1.2, 100), truth)            # 0.28 m, 10 deg
    assert not is_match(pose(3.25, 1.25, 90), truth)       # 0.35 m
    assert not is_match(pose(3.0, 1.0, 115), truth)        # 25 deg
    assert is_match(pose(3.0, 1.0, -85), truth)            # the same axis through the door
    assert axis_difference_deg(math.radians(179), math.radians(-179)) == pytest.approx(2)
    assert axis_difference_deg(math.radians(10), math.radians(100)) == pytest.approx(90)


def test_frame_counts_hd_dd_and_false_doors():
    truths = [pose(3.0, 0.6, 0), pose(1.5, 2.5, 90), pose(5.0, -1.2, -90)]
    hypotheses = [pose(3.05, 0.62, 3), pose(1.4, 2.45, 85), pose(2.0, -2.0, 0)]
    detections = [pose(3.05, 0.62, 3), pose(2.0, -2.0, 0), pose(3.1, 0.6, 0)]
    s = score_frame(truths, hypotheses, detections)
    assert (s.in_view, s.in_hypotheses, s.verified, s.detections, s.false_doors) == (3, 2, 1, 3, 1)
    empty = score_frame([], [], [pose(1, 1, 0)])
    assert (empty.in_view, empty.false_doors) == (0, 1)
    t = total([s, empty, score_frame(truths[:1], [], [])])
    assert t.frames == 3 and t.in_view == 4 and t.in_hypotheses == 2 and t.verified == 1
    assert t.hd == pytest.approx(0.5) and t.dd == pytest.approx(0.5)
    assert t.false_per_frame == pytest.approx(2 / 3)
    nothing = total([score_frame([], [], [])])
    assert math.isnan(nothing.hd) and math.isnan(nothing.dd) and nothing.false_per_frame == 0


def _markers(stamp_ns: int, poses: list[np.ndarray], *, delete_all_first: bool):
    header = make_header(stamp_ns, topics.FOOTPRINT_FRAME, types=ROSBAGS)
    markers = []
    if delete_all_first:
        markers.append(ROSBAGS.new('visualization_msgs/msg/Marker', header=header, id=0, action=3))
    for i, T in enumerate(poses):
        markers.append(ROSBAGS.new('visualization_msgs/msg/Marker', header=header, id=i, type=1,
                                   action=0,
                                   pose=matrix_to_pose(T, types=ROSBAGS),
                                   scale=ROSBAGS.new('geometry_msgs/msg/Vector3', x=0.12, y=0.9,
                                                     z=2.05)))
    markers.append(ROSBAGS.new('visualization_msgs/msg/Marker', header=header, id=9, type=2,
                               action=0,
                               # a SPHERE: ignored
                               pose=matrix_to_pose(pose(9, 9, 0), types=ROSBAGS)))
    return ROSBAGS.new('visualization_msgs/msg/MarkerArray', markers=markers)


def test_marker_poses_take_cubes_after_delete_all():
    msg = _markers(5, [pose(3.0, 1.0, 90), pose(2.0, -1.0, -90)], delete_all_first=True)
    poses = marker_poses(msg)
    assert len(poses) == 2
    assert poses[0][:2, 3] == pytest.approx([3.0, 1.0])
    assert math.degrees(math.atan2(poses[1][1, 0], poses[1][0, 0])) == pytest.approx(-90)


def test_read_truth_doors_from_a_bag(tmp_path: Path):
    bag = tmp_path / 'truth_bag'
    typestore = ROSBAGS.typestore
    with Writer(bag, version=8) as writer:
        conn = writer.add_connection(topics.TRUTH_DOORS, 'visualization_msgs/msg/MarkerArray',
                                     typestore=typestore)
        for k, poses in enumerate(([pose(3.0, 1.0, 90)], [pose(2.5, 1.0, 90),
                                                          pose(4.0, -1.1, -90)])):
            stamp = 1_700_000_000_000_000_000 + k * 100_000_000
            msg = _markers(stamp, poses, delete_all_first=False)
            writer.write(conn, stamp,
                         typestore.serialize_cdr(msg, 'visualization_msgs/msg/MarkerArray'))
    doors = read_truth_doors(bag)
    assert sorted(doors) == [1_700_000_000_000_000_000, 1_700_000_000_100_000_000]
    assert [len(v) for _, v in sorted(doors.items())] == [1, 2]
    assert doors[1_700_000_000_100_000_000][1][:2, 3] == pytest.approx([4.0, -1.1])


def test_true_doors_are_followed_over_captures_as_the_wearer_walks():
    # Two doors on opposite walls and one further along the left, approached 0.35 m per capture.
    truth = [[pose(3.0 - 0.35 * k, 1.2, 90), pose(4.0 - 0.35 * k, -1.2, -90),
              pose(6.0 - 0.35 * k, 1.2, 90)]
             for k in range(5)]
    truth[2] = truth[2][1:]                                # the first one hidden for a capture
    tracks = true_door_tracks(truth)
    assert len(tracks) == 3
    assert sorted(len(t) for t in tracks) == [4, 5, 5]


def test_confirmation_delay_counts_captures_from_first_in_view_to_first_found():
    stamps = [k * 333_333_333 for k in range(5)]
    truth = [[pose(4.0 - 0.35 * k, 1.2, 90)] for k in range(5)]
    detections = [[], [], [pose(4.0 - 0.7 + 0.05, 1.2, 92)], [], []]
    (delay,) = confirmation_delays(stamps, truth, detections)
    assert (delay.first_in_view, delay.first_found, delay.captures, delay.in_view) == (0, 2, 2, 5)
    assert delay.seconds == pytest.approx(0.667, abs=0.001)
    far = [[], [], [pose(4.0 - 0.7 + 0.5, 1.2, 90)], [], []]           # 0.5 m off: not found
    (never,) = confirmation_delays(stamps, truth, far)
    assert never.first_found is None and never.captures is None


def test_pooled_totals_add_every_count_and_keep_the_ratios_of_the_sums():
    from guidance_nodes.scoring.doors import DoorScore
    from guidance_nodes.scoring.doors import pool
    a, b = DoorScore(10, 20, 14, 12, 13, 1), DoorScore(5, 10, 2, 1, 1, 0)
    pooled = pool([a, b])
    assert pooled == DoorScore(15, 30, 16, 13, 14, 1)
    assert pooled.hd == 16 / 30 and pooled.dd == 13 / 16
    assert pool([]).frames == 0 and math.isnan(pool([]).hd)

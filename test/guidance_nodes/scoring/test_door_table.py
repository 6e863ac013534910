# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Table III offline.

The detector on captures as the node gets them, scored per hypothesis kind; the report's Markdown
of it.
"""
from __future__ import annotations

from dataclasses import replace
import math
from pathlib import Path
import sys

from guidance_nodes import topics
from guidance_nodes.doors.detector import Door
from guidance_nodes.doors.detector import DoorResult
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.launcher.report import table_iii_lines
from guidance_nodes.scoring.case import CaseEvaluation
from guidance_nodes.scoring.door_captures import Capture
from guidance_nodes.scoring.door_table import door_table
from guidance_nodes.scoring.door_table import kind_scores
from guidance_nodes.scoring.doors import DoorDelay
from guidance_nodes.scoring.doors import DoorScore
from msg_adapters import array_to_image
from msg_adapters import make_header
from msg_adapters import matrix_to_transform
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'doors'))
import door_scenes as synthetic  # noqa: E402, I100  (a sibling helper, after its sys.path line)


def _door(x: float, y: float, yaw_deg: float, hypothesis: str = 'two-line') -> Door:
    return Door((x, y, 0.0), math.radians(yaw_deg), 0.9, 2.05, 0.12, 0.8, hypothesis=hypothesis)


def test_hypotheses_and_verified_doors_are_scored_per_kind():
    truth = [_door(3.0, 0.6, 0).pose_matrix(), _door(1.45, 2.5, 90).pose_matrix()]
    ahead, left = _door(3.02, 0.6, 1), _door(1.45, 2.45, 88, 'one-line')
    result = DoorResult(doors=[ahead], candidates=[ahead, left, _door(2.0, -2.0, -90, 'one-line')])
    scores = kind_scores(truth, result)
    assert (scores['two-line'].in_hypotheses, scores['two-line'].verified) == (1, 1)
    assert (scores['one-line'].in_hypotheses, scores['one-line'].verified) == (1, 0)
    assert kind_scores(truth, None)['two-line'].in_view == 2


def test_the_detector_runs_on_captures_as_the_node_gets_them():
    scene, truth = synthetic.doors_scene()
    img, mask = synthetic.render(scene, synthetic.RIG, synthetic.PLANE)
    header = make_header(5, topics.FISHEYE_FRAME)
    plane = matrix_to_transform(footprint_transform(synthetic.PLANE),
                                make_header(5, topics.DEPTH_FRAME),
                                topics.FOOTPRINT_FRAME)
    poses = [_door(xy[0], xy[1], math.degrees(yaw)).pose_matrix() for xy, yaw in truth]
    capture = Capture(5, (serialize_message(array_to_image(img, 'bgr8', header)), Image),
                      serialize_message(array_to_image(mask, 'mono8', header)),
                      serialize_message(plane), poses)
    no_floor = replace(capture, mask=serialize_message(array_to_image(mask * 0, 'mono8', header)))
    table = door_table([capture, no_floor], synthetic.RIG)
    two = table.kinds['two-line']
    assert table.captures == 2 and (two.in_view, two.in_hypotheses, two.verified) == (4, 2, 2)
    assert table.detect_ms > 0 and table.kinds['one-line'].in_hypotheses == 0


def test_the_report_shows_table_iii_per_kind_and_the_whole_graph():
    ev = CaseEvaluation(case='door9', doors=DoorScore(10, 20, 14, 12, 12, 0), false_doors=0,
                        door_delays=[DoorDelay(0, 2, 10, 0, 666_666_666),
                                     DoorDelay(3, None, 7, 1_000_000_000, None)])
    table = door_table([], synthetic.RIG)
    table.kinds['two-line'] = DoorScore(10, 20, 14, 12, 12, 0)
    table.kinds['one-line'] = DoorScore(10, 20, 0, 0, 0, 0)
    table.detect_ms = 12.5
    text = '\n'.join(table_iii_lines(ev, table))
    assert '| two-line | 12.5 | 70.0 % (14/20) | 85.7 % (12/14) |' in text
    assert '| one-line | (the same pass) | 0.0 % (0/20) | n/a |' in text
    assert '| 60.0 % (12/20) | 0 | 2 (0.67 s), never |' in text
    assert table_iii_lines(CaseEvaluation(case='floor only'), None) == []

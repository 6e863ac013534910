# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Floor scores: P, R over fisheye pixels, A1/A2/AR, and scoring a bag's frames."""
from __future__ import annotations

import math

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.scoring.floor import aggregate
from guidance_nodes.scoring.floor import FloorScore
from guidance_nodes.scoring.floor import read_truth_masks
from guidance_nodes.scoring.floor import score_bag
from guidance_nodes.scoring.floor import score_frame
from guidance_nodes.scoring.floor import TABLE_HEADER
from guidance_nodes.scoring.floor import table_row
from msg_adapters import array_to_image
from msg_adapters import make_header
from msg_adapters import ROSBAGS
import numpy as np
import pytest
from rosbags.rosbag2 import Writer


def test_precision_and_recall_count_pixels():
    truth = np.zeros((4, 5), np.uint8)
    truth[2:, :] = 255                       # 10 floor pixels
    expanded = np.zeros((4, 5), bool)
    expanded[1:3, :] = True                  # 10 expanded, 5 of them right
    s = score_frame(expanded, truth, a1_m2=2.0, a2_m2=20.0)
    assert (s.precision, s.recall) == (0.5, 0.5)
    assert (s.expanded_px, s.truth_px, s.correct_px) == (10, 10, 5)
    assert s.area_ratio == 10.0


def test_undefined_scores_are_nan_and_left_out_of_the_means():
    truth = np.full((2, 2), 255, np.uint8)
    nothing = score_frame(np.zeros((2, 2), bool), truth)
    assert math.isnan(nothing.precision) and nothing.recall == 0.0
    no_truth = score_frame(np.ones((2, 2), bool), np.zeros((2, 2), np.uint8))
    assert no_truth.precision == 0.0 and math.isnan(no_truth.recall)
    perfect = score_frame(np.ones((2, 2), bool), truth, a1_m2=1.0, a2_m2=4.0)
    case = aggregate([nothing, perfect, no_truth])
    assert case.precision == pytest.approx(0.5)        # (1.0 + 0.0) / 2, the empty frame has none
    assert case.recall == pytest.approx(0.5)           # (0.0 + 1.0) / 2, no_truth has none
    assert case.frames == 3 and case.area_ratio == 4.0
    assert math.isnan(FloorScore(precision=1.0, recall=1.0).area_ratio)
    assert aggregate([]).frames == 0


def test_shapes_must_agree():
    with pytest.raises(ValueError, match='expanded mask is 3x2'):
        score_frame(np.zeros((2, 3), bool), np.zeros((4, 4), np.uint8))


def _write_truth_bag(path, masks: dict[int, np.ndarray]) -> None:
    store = ROSBAGS.typestore
    with Writer(path, version=9) as writer:
        conn = writer.add_connection(topics.TRUTH_FLOOR_MASK, 'sensor_msgs/msg/Image',
                                     typestore=store)
        for stamp, mask in masks.items():
            msg = array_to_image(mask, 'mono8', make_header(stamp, topics.FISHEYE_FRAME,
                                                            types=ROSBAGS),
                                 types=ROSBAGS)
            writer.write(conn, stamp, store.serialize_cdr(msg, 'sensor_msgs/msg/Image'))


def test_a_bag_is_scored_by_stamp(tmp_path):
    truth = {1_000: np.zeros((6, 8), np.uint8), 2_000: np.zeros((6, 8), np.uint8)}
    truth[1_000][3:, :] = 255
    truth[2_000][:, :4] = 255
    bag = tmp_path / 'truth_bag'
    _write_truth_bag(bag, truth)
    read = read_truth_masks(bag)
    assert sorted(read) == [1_000, 2_000] and read[1_000].dtype == bool and read[1_000].sum() == 24
    # 2_000 missing, 9_999 has no truth
    expanded = {1_000: truth[1_000] > 0, 9_999: np.ones((6, 8), bool)}
    result = score_bag(bag, expanded, areas={1_000: (2.0, 30.0)})
    assert result.missing == [2_000]
    assert result.frames[1_000].precision == 1.0 and result.frames[2_000].recall == 0.0
    assert (
        result.case.recall == 0.5 and result.case.precision == 1.0
        and result.case.area_ratio == 15.0)
    assert table_row('case', result.case).split()[1:3] == ['1.000', '0.500']
    assert TABLE_HEADER.split()[:3] == ['case', 'P', 'R']


def test_a_bag_without_truth_is_refused(tmp_path):
    bag = tmp_path / 'no_truth'
    with Writer(bag, version=9) as writer:
        writer.add_connection(topics.DEPTH_IMAGE, 'sensor_msgs/msg/Image',
                              typestore=ROSBAGS.typestore)
    with pytest.raises(ValueError, match='has no /ground_truth/fisheye_floor_mask'):
        score_bag(bag, {})


@pytest.mark.skipif(not (paths.bags_dir() / 'indoor1_natural' / 'metadata.yaml').is_file(),
                    reason='bundled bag indoor1_natural is absent')
def test_the_truth_of_the_bundled_bag_scores_itself_perfectly():
    bag = paths.bags_dir() / 'indoor1_natural'
    truth = read_truth_masks(bag)
    assert len(truth) >= 5
    result = score_bag(bag, truth, truth=truth)
    assert result.case.precision == 1.0 and result.case.recall == 1.0

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Vertical lines on hand-made views.

A column with a colour edge over a door post's span is a line.
"""
from __future__ import annotations

from door_scenes import PLANE
from door_scenes import RIG
from guidance_nodes.doors.floor_boundary import floor_boundary
from guidance_nodes.doors.lines import edge_rows
from guidance_nodes.doors.lines import line_spans
from guidance_nodes.doors.lines import vertical_lines
from guidance_nodes.doors.options import LineOptions
from guidance_nodes.doors.vertical_view import build_view
from guidance_nodes.doors.vertical_view import view_transform
from guidance_nodes.geometry.camera_models import fisheye_model
import numpy as np
import pytest


@pytest.fixture(scope='module')
def scene():
    """Make a wall whose foot is view row 400, grey with a dark panel from column 300 to 389."""
    view = build_view(fisheye_model(RIG.fisheye), view_transform(PLANE, RIG.T_fisheye_depth))
    floor = np.zeros((view.spec.height_px, view.spec.width_px), np.uint8)
    floor[400:] = 255
    boundary = floor_boundary(view, floor)
    bgr = np.full((view.spec.height_px, view.spec.width_px, 3), 180, np.uint8)
    bgr[:400, 300:390] = 60
    return view, boundary, bgr


def test_the_panel_edges_are_lines(scene):
    view, boundary, bgr = scene
    lines, score = vertical_lines(view, bgr, boundary)
    cols = sorted(line.col for line in lines)
    assert len(cols) == 2 and abs(cols[0] - 299.5) <= 1.5 and abs(cols[1] - 389.5) <= 1.5, cols
    for line in lines:
        assert line.score >= 0.9 and line.distance_m == pytest.approx(
            boundary.distance_m[line.col], rel=0.01
        )
        # one wall on both sides
        assert line.distance_left_m == pytest.approx(line.distance_m, rel=0.01)
        assert float(view.col_of_azimuth(line.azimuth_rad)) == pytest.approx(
            line.col + 0.5, abs=1.0
        )
    assert score[150] == 0.0                               # plain wall: no edge


def test_weak_edges_and_short_support_are_no_lines(scene):
    view, boundary, bgr = scene
    faint = bgr.copy()
    faint[:400, 300:390] = 175                             # a Sobel step of 20 < gradient_min 40
    assert vertical_lines(view, faint, boundary)[0] == []
    assert len(vertical_lines(view, faint, boundary,
                              options=LineOptions(gradient_min=15.0))[0]) == 2
    low = bgr.copy()
    # the panel's edge only over its lowest 0.5 m
    low[:330] = 180
    assert vertical_lines(view, low, boundary)[0] == []


def test_edges_are_read_only_over_the_spans(scene):
    view, boundary, _ = scene
    spans = line_spans(view, boundary)
    first, stop = edge_rows(view, spans)
    _distance, r0, r1, ok = spans
    assert ok.any() and first == r0[ok].min() - 1 and stop == r1[ok].max() + 1


def test_a_peak_whose_score_rounds_up_in_float32_is_still_a_peak():
    """
    Scores are shares (18/19, ...) in float64, the neighbourhood maximum in float32.

    The neighbourhood maximum is taken in float32, where 18/19 rounds up: the
    peak must not be lost to that (it lost about a jamb in ten).
    """
    from guidance_nodes.doors.lines import _peaks
    share = 18 / 19
    assert float(np.float32(share)) > share + 1e-9          # the case that was lost
    score = np.zeros(40)
    score[20:22] = share
    assert list(_peaks(score, 0.7, 3)) == [20]

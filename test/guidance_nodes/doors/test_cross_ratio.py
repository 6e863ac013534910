# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The cross-ratio height of a point on a vertical line (the paper's CR with D at infinity)."""
from __future__ import annotations

import math

from guidance_nodes.doors.cross_ratio import cross_ratio
from guidance_nodes.doors.cross_ratio import cross_ratio_height
import pytest


@pytest.mark.parametrize('distance_m', [1.0, 3.0, 6.0])
@pytest.mark.parametrize('camera_m', [0.77, 1.3])
def test_a_known_2_m_segment_gives_2_m(distance_m, camera_m):
    """The top of a 2 m post standing distance_m away, seen from camera_m above the floor."""
    foot = math.atan2(-camera_m, distance_m)
    top = math.atan2(2.0 - camera_m, distance_m)
    assert cross_ratio_height(foot, top, camera_m) == pytest.approx(2.0, abs=1e-9)


def test_the_cross_ratio_is_kept_by_a_projective_map():
    """A 1-D projective map (as a turned camera gives) keeps the cross ratio of four points."""
    points = (0.3, 1.1, 2.0, 5.5)
    f = lambda t: (2.0 * t + 1.0) / (0.4 * t + 3.0)   # noqa: E731
    assert cross_ratio(*map(f, points)) == pytest.approx(cross_ratio(*points), rel=1e-12)
    assert cross_ratio(0.0, 1.0, 3.0) == pytest.approx(1.5)     # AC / BC with D at infinity


def test_points_that_are_no_foot_and_top_give_nan():
    assert math.isnan(cross_ratio_height(0.1, 0.3, 1.3))          # a 'foot' above the horizon
    assert math.isnan(cross_ratio_height(-0.5, -0.6, 1.3))        # the 'top' below the foot
    # on the horizon: the camera's height
    assert cross_ratio_height(-0.5, 0.0, 1.3) == pytest.approx(1.3)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Two-line hypotheses on floor plans (floor_plans.py).

Which line pairs become hypotheses, where their feet are, and the checks that drop a pair before
the wall check (each refuses a pair that would otherwise be a hypothesis on the wall).
"""
from __future__ import annotations

from dataclasses import replace
import math

from floor_plans import jamb
from floor_plans import plan_boundary
from floor_plans import plan_view
from floor_plans import wall
from guidance_nodes.doors.floor_boundary import FloorBoundary
import guidance_nodes.doors.hypotheses as hypotheses
from guidance_nodes.doors.hypotheses import fit_wall
from guidance_nodes.doors.hypotheses import two_line_hypotheses
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.wall_foot import WallLine
import numpy as np
import pytest

VIEW = plan_view()
LEFT, RIGHT = (3.0, 0.45), (3.0, -0.45)


def _pairs(boundary: FloorBoundary, lines, options: HypothesisOptions = HypothesisOptions()):
    return two_line_hypotheses(VIEW, boundary, lines, options=options)


def test_a_closed_door_is_one_hypothesis_with_its_feet_on_the_wall():
    # the third is 2 m away: no pair
    lines = [jamb(VIEW, LEFT), jamb(VIEW, RIGHT), jamb(VIEW, (3.0, 2.5))]
    [h] = _pairs(plan_boundary(VIEW, [wall(3.0)]), lines)
    assert h.on_wall and h.variant == 'inner'
    # first: left in the view
    assert h.first.azimuth_rad > h.second.azimuth_rad
    assert np.allclose(h.foot_a_xy, LEFT, atol=0.005) and np.allclose(h.foot_b_xy, RIGHT,
                                                                      atol=0.005)
    assert h.width_m == pytest.approx(0.9, abs=0.005)
    # through the door, away from us
    assert np.allclose(h.normal_xy, (1.0, 0.0), atol=1e-3)
    assert h.yaw_rad == pytest.approx(0.0, abs=1e-3)
    assert np.allclose(h.centre_xy, (3.0, 0.0), atol=0.005)


def test_the_feet_are_where_the_bearings_meet_the_fitted_wall():
    """
    The lines' own foot distances are 8 cm off (a noisy boundary at the jamb).

    The feet still land on the wall line fitted beside and between them.
    """
    lines = [jamb(VIEW, LEFT, left_m=3.11, right_m=3.11), jamb(VIEW, RIGHT, left_m=3.11,
                                                               right_m=3.11)]
    [h] = _pairs(plan_boundary(VIEW, [wall(3.0)]), lines)
    assert h.foot_a_xy[0] == pytest.approx(3.0, abs=0.005) and h.width_m == pytest.approx(
        0.9, abs=0.005
    )


@pytest.mark.parametrize('half_width_m', [0.25, 1.0])
def test_pairs_narrower_or_wider_than_a_door_are_none(half_width_m):
    """0.5 m and 2.0 m apart: near enough a door's width to be fitted, but outside 0.6-1.9 m."""
    lines = [jamb(VIEW, (3.0, half_width_m)), jamb(VIEW, (3.0, -half_width_m))]
    assert _pairs(plan_boundary(VIEW, [wall(3.0)]), lines) == []


def test_lines_further_than_max_distance_are_not_paired():
    """A door 7 m away whose lines' feet were measured at 8 m (beyond max_distance_m 7.5)."""
    lines = [jamb(VIEW, (7.0, 0.45), distance_m=8.0), jamb(VIEW, (7.0, -0.45), distance_m=8.0)]
    assert _pairs(plan_boundary(VIEW, [wall(7.0)]), lines) == []


def test_feet_further_than_max_distance_are_no_hypothesis():
    """The lines' feet measured at 7.3 m, but the wall they stand in is 7.7 m away."""
    lines = [jamb(VIEW, (7.7, 0.45), distance_m=7.3), jamb(VIEW, (7.7, -0.45), distance_m=7.3)]
    assert _pairs(plan_boundary(VIEW, [wall(7.7)]), lines) == []


def test_pairs_far_from_a_door_width_at_first_guess_are_not_fitted(monkeypatch):
    """The fit (the costly part) only runs for pairs whose first guess is near a door's width."""
    calls = []

    def counting_fit(*args, **kwargs):
        calls.append(args)
        return fit_wall(*args, **kwargs)

    monkeypatch.setattr(hypotheses, 'fit_wall', counting_fit)
    boundary = plan_boundary(VIEW, [wall(3.0)])
    assert _pairs(boundary, [jamb(VIEW, (3.0, 1.7)), jamb(VIEW, (3.0, -1.7))]) == []  # 3.4 m apart
    assert calls == []
    assert len(_pairs(boundary, [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)])) == 1 and len(calls) == 1


def test_no_wall_line_in_a_ragged_boundary():
    """The boundary scatters +-0.4 m around the wall: less than half of it is near any line."""
    straight = plan_boundary(VIEW, [wall(3.0)])
    distance = straight.distance_m + np.random.default_rng(0).uniform(-0.4, 0.4,
                                                                      straight.distance_m.shape)
    ragged = FloorBoundary(row=straight.row, distance_m=distance, foot_xy=distance[:, None]
                           * VIEW.column_rays)
    assert _pairs(ragged, [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)]) == []


def test_no_wall_line_through_a_handful_of_points():
    """Only four columns between the jambs have a boundary: too few to fit a wall to."""
    straight = plan_boundary(VIEW, [wall(3.0)])
    keep = np.zeros(len(straight.distance_m), bool)
    centre = int(round(float(VIEW.col_of_azimuth(0.0))))
    keep[centre - 2:centre + 2] = True
    sparse = replace(straight, distance_m=np.where(keep, straight.distance_m, np.nan),
                     foot_xy=np.where(keep[:, None], straight.foot_xy, np.nan))
    assert _pairs(sparse, [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)]) == []


def test_fit_wall_finds_the_line_among_outliers():
    rng = np.random.default_rng(1)
    s = np.linspace(-1.0, 1.0, 40)
    # a wall slightly turned
    points = np.stack([3.0 + 0.1 * s + rng.normal(0, 0.005, 40), s], axis=1)
    # outliers behind it
    points[::7] += (0.5, 0.0)
    point, direction = fit_wall(points, np.array([3.0, 0.0]), np.array([0.0, 1.0]), 0.12)
    assert abs(direction[1]) == pytest.approx(1 / math.hypot(1, 0.1),
                                              abs=0.01) and direction[1] > 0
    assert point[0] == pytest.approx(3.0, abs=0.01)
    # too few
    assert fit_wall(points[:4], np.array([3.0, 0.0]), np.array([0.0, 1.0]), 0.12) is None


def test_an_open_door_gives_both_foot_variants():
    """Floor behind the opening: 'inner' feet (behind) and 'outer' feet (wall beside) differ."""
    back_m = math.hypot(4.5, 0.45)
    boundary = plan_boundary(VIEW, [wall(3.0, -4, -0.45), wall(3.0, 0.45, 4), wall(4.5)])
    found = _pairs(boundary, [jamb(VIEW, LEFT, right_m=back_m), jamb(VIEW, RIGHT, left_m=back_m)])
    assert sorted(h.variant for h in found) == ['inner', 'outer']
    assert [h.variant for h in found if h.on_wall] == ['outer']


def test_a_line_at_the_feet_across_the_fitted_wall_places_no_pair():
    """
    A line at the feet running across the wall fitted along the whole boundary places no pair.

    The boundary near the jambs runs 20 deg across the wall fitted along the whole boundary (x = 3
    m): a chord of a bent boundary, not a wall. Without that wall the local line is all there is.
    """
    tilt = math.radians(20.0)
    a, b = (3.0 - 1.5 * math.sin(tilt), 1.5 * math.cos(tilt)), (3.0 + 1.5 * math.sin(tilt), -1.5
                                                                * math.cos(tilt))
    boundary = plan_boundary(VIEW, [(a, b)])
    lines = [jamb(VIEW, (3.0 - 0.45 * math.sin(tilt), 0.45 * math.cos(tilt))),
             jamb(VIEW, (3.0 + 0.45 * math.sin(tilt), -0.45 * math.cos(tilt)))]
    alone = [h for h in _pairs(boundary, lines) if h.on_wall]
    assert alone and all(abs(h.yaw_rad) == pytest.approx(tilt, abs=0.02) for h in alone)
    covering = WallLine(point_xy=np.array([3.0, 0.0]), direction_xy=np.array([0.0, 1.0]),
                        first_col=0,
                        last_col=VIEW.spec.width_px - 1, inliers=400)
    placed = two_line_hypotheses(VIEW, boundary, lines, walls=(covering,))
    assert not any(h.on_wall and abs(h.yaw_rad) > math.radians(10.0) for h in placed)

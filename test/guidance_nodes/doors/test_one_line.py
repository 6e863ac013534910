"""One-line hypotheses on floor plans (floor_plans.py): the jamb's foot and door side, and each
check of the One-line wall check on a case only it refuses.

The camera stands at the origin looking along +x; a wall runs across the view at x = 3 m and a
jamb stands on it at y = 0.45 m (test_a_jamb_on_a_straight_wall_gives_both_sides).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from floor_plans import jamb, plan_boundary, plan_view, wall
from guidance_nodes.doors.one_line import LEFT, RIGHT, one_line_hypotheses
from guidance_nodes.doors.wall_check import Rejection
from guidance_nodes.doors.wall_foot import fit_walls

VIEW = plan_view()
JAMB = (3.0, 0.45)


def _hypotheses(segments, line, *, walls: bool = True):
    boundary = plan_boundary(VIEW, segments)
    return one_line_hypotheses(VIEW, boundary, [line], walls=fit_walls(VIEW, boundary) if walls else ())


def _side(segments, line, side: str, **kwargs):
    found = [h for h in _hypotheses(segments, line, **kwargs) if h.side == side]
    assert len(found) == 1, found
    return found[0]


def test_a_jamb_on_a_straight_wall_gives_both_sides():
    hypotheses = _hypotheses([wall(3.0)], jamb(VIEW, JAMB))
    assert {h.side for h in hypotheses} == {LEFT, RIGHT} and all(h.on_wall for h in hypotheses)
    for h in hypotheses:
        assert np.allclose(h.foot_xy, JAMB, atol=0.01)
        assert np.allclose(h.normal_xy, (1.0, 0.0), atol=1e-3)            # through the wall, away from us
        assert np.allclose(h.along_xy, (0.0, 1.0) if h.side == LEFT else (0.0, -1.0), atol=1e-3)
        pair = h.pair(1.2)                                                # the wall from the jamb into the door
        assert np.allclose(pair.foot_b_xy, h.foot_xy + 1.2 * h.along_xy) and pair.width_m == 1.2


def test_a_one_line_hypothesis_beside_a_corner_is_found():
    """The jamb 8 cm from the room's left corner: beside it the wall turns (no margin along the
    wall line), and the door runs from it to the right. Without the fitted walls (which show the
    corner) the same jamb has no wall beside it."""
    room = [((3.0, 1.0), (3.0, -4.0)), ((-1.0, 1.0), (3.0, 1.0))]
    line = jamb(VIEW, (3.0, 0.92))
    h = _side(room, line, RIGHT)
    assert h.on_wall and h.corner, h.reason
    assert np.allclose(h.foot_xy, (3.0, 0.92), atol=0.01) and np.allclose(h.along_xy, (0.0, -1.0), atol=1e-3)
    assert _side(room, line, LEFT).rejection is Rejection.NO_WALL_BESIDE      # the corner is no door's side
    lone = _side(room, line, RIGHT, walls=False)
    assert not lone.on_wall and lone.rejection is Rejection.NO_WALL_BESIDE


def test_no_wall_beside_the_jamb():
    """Outside the jamb the wall steps back 0.5 m into a niche: the wall line through the jamb
    (fitted along the wall on both sides of the niche) has no wall beside the jamb."""
    segments = [((3.0, 0.45), (3.0, -4.0)), ((3.5, 1.0), (3.5, 0.45)), ((3.0, 4.0), (3.0, 1.0))]
    h = _side(segments, jamb(VIEW, JAMB, left_m=math.hypot(3.5, 0.6)), RIGHT)
    assert h.rejection is Rejection.NO_WALL_BESIDE, h.reason


def test_nothing_may_stand_before_the_wall_beside_the_jamb():
    """A box 0.5 m in front of the wall just inside the door (a chair, a person's legs)."""
    segments = [wall(3.0), ((2.5, 0.35), (2.5, 0.05))]
    h = _side(segments, jamb(VIEW, JAMB), RIGHT)
    assert h.rejection is Rejection.IN_FRONT, h.reason


def test_the_floor_beside_the_jamb_must_be_seen():
    """No boundary at all inside the door (the plan has a hole there and nothing behind it)."""
    segments = [((3.0, 4.0), (3.0, 0.45)), ((3.0, -0.7), (3.0, -4.0))]
    h = _side(segments, jamb(VIEW, JAMB), RIGHT, walls=False)
    assert h.rejection is Rejection.INSIDE_UNSEEN, h.reason


def test_a_jamb_that_is_the_edge_of_something_in_front_of_the_wall():
    """A post 5 cm wide stands 0.3 m before the wall, its edge on the jamb's bearing: the margin
    is still mostly the wall, but the jamb's outside is nearer than the wall."""
    edge_y = 2.7 * JAMB[1] / JAMB[0]
    segments = [wall(3.0), ((2.7, edge_y + 0.05), (2.7, edge_y))]
    h = _side(segments, jamb(VIEW, JAMB), RIGHT)
    assert h.rejection is Rejection.OCCLUDING_JAMB, h.reason


def test_a_wall_seen_too_obliquely():
    """A jamb 4.2 m ahead on the left wall (y = 1): seen at 77 deg incidence (placed along the wall
    within max_along_error_m still)."""
    h = _side([((-1.0, 1.0), (9.0, 1.0))], jamb(VIEW, (4.2, 1.0)), LEFT)
    assert h.rejection is Rejection.INCIDENCE, h.reason


@pytest.mark.parametrize('distance_m', [7.8])
def test_jambs_beyond_max_distance_give_none(distance_m):
    assert _hypotheses([wall(distance_m)], jamb(VIEW, (distance_m, 0.45))) == []

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
One-line hypotheses on floor plans (floor_plans.py).

The jamb's foot and door side, and each check of the One-line wall check on a case only it refuses.

The camera stands at the origin looking along +x; a wall runs across the view at x = 3 m and a
jamb stands on it at y = 0.45 m (test_a_jamb_on_a_straight_wall_gives_both_sides).
"""
from __future__ import annotations

import math

from floor_plans import jamb
from floor_plans import plan_boundary
from floor_plans import plan_view
from floor_plans import wall
from guidance_nodes.doors.one_line import LEFT
from guidance_nodes.doors.one_line import one_line_hypotheses
from guidance_nodes.doors.one_line import RIGHT
from guidance_nodes.doors.wall_check import Rejection
from guidance_nodes.doors.wall_foot import fit_walls
import numpy as np
import pytest

VIEW = plan_view()
JAMB = (3.0, 0.45)


def _hypotheses(segments, line, *, walls: bool = True):
    boundary = plan_boundary(VIEW, segments)
    return one_line_hypotheses(VIEW, boundary, [line], walls=fit_walls(VIEW, boundary) if walls
                               else ())


def _side(segments, line, side: str, **kwargs):
    found = [h for h in _hypotheses(segments, line, **kwargs) if h.side == side]
    assert len(found) == 1, found
    return found[0]


def test_a_jamb_on_a_straight_wall_gives_both_sides():
    hypotheses = _hypotheses([wall(3.0)], jamb(VIEW, JAMB))
    assert {h.side for h in hypotheses} == {LEFT, RIGHT} and all(h.on_wall for h in hypotheses)
    for h in hypotheses:
        assert np.allclose(h.foot_xy, JAMB, atol=0.01)
        # through the wall, away from us
        assert np.allclose(h.normal_xy, (1.0, 0.0), atol=1e-3)
        assert np.allclose(h.along_xy, (0.0, 1.0) if h.side == LEFT else (0.0, -1.0), atol=1e-3)
        # the wall from the jamb into the door
        pair = h.pair(1.2)
        assert np.allclose(pair.foot_b_xy, h.foot_xy + 1.2 * h.along_xy) and pair.width_m == 1.2


def test_a_one_line_hypothesis_beside_a_corner_is_found():
    """
    The jamb 8 cm from the room's left corner.

    Beside it the wall turns (no margin along the wall line), and the door runs from it to the
    right. Without the fitted walls (which show the corner) the same jamb has no wall beside it.
    """
    room = [((3.0, 1.0), (3.0, -4.0)), ((-1.0, 1.0), (3.0, 1.0))]
    line = jamb(VIEW, (3.0, 0.92))
    h = _side(room, line, RIGHT)
    assert h.on_wall and h.corner, h.reason
    assert np.allclose(h.foot_xy, (3.0, 0.92),
                       atol=0.01) and np.allclose(h.along_xy, (0.0, -1.0), atol=1e-3)
    # the corner is no door's side
    assert _side(room, line, LEFT).rejection is Rejection.NO_WALL_BESIDE
    lone = _side(room, line, RIGHT, walls=False)
    assert not lone.on_wall and lone.rejection is Rejection.NO_WALL_BESIDE


def test_no_wall_beside_the_jamb():
    """
    Outside the jamb the wall steps back 0.5 m into a niche.

    The wall line through the jamb (fitted along the wall on both sides of the niche) has no wall
    beside the jamb.
    """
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
    """
    A post 5 cm wide stands 0.3 m before the wall, its edge on the jamb's bearing.

    The margin is still mostly the wall, but the jamb's outside is nearer than the wall.
    """
    edge_y = 2.7 * JAMB[1] / JAMB[0]
    segments = [wall(3.0), ((2.7, edge_y + 0.05), (2.7, edge_y))]
    h = _side(segments, jamb(VIEW, JAMB), RIGHT)
    assert h.rejection is Rejection.OCCLUDING_JAMB, h.reason


def test_a_wall_seen_too_obliquely():
    """
    A jamb 4.2 m ahead on the left wall (y = 1).

    Seen at 77 deg incidence (placed along the wall within max_along_error_m still).
    """
    h = _side([((-1.0, 1.0), (9.0, 1.0))], jamb(VIEW, (4.2, 1.0)), LEFT)
    assert h.rejection is Rejection.INCIDENCE, h.reason


@pytest.mark.parametrize('distance_m', [7.8])
def test_jambs_beyond_max_distance_give_none(distance_m):
    assert _hypotheses([wall(distance_m)], jamb(VIEW, (distance_m, 0.45))) == []


def test_a_jamb_measured_beyond_max_distance_gives_none():
    """
    A jamb measured beyond max_distance_m is refused by the line's own distance.

    The line stage measured the jamb 8 m away (beyond max_distance_m) although a wall at 3 m meets
    its bearing: the line's own distance refuses it.
    """
    assert _hypotheses([wall(3.0)], jamb(VIEW, JAMB, distance_m=8.0)) == []


def test_a_foot_beyond_max_distance_gives_none():
    """The line is measured at 3 m, but the only wall its bearing meets is 7.8 m away: no foot."""
    assert _hypotheses([wall(7.8)], jamb(VIEW, (7.8, 0.45), distance_m=3.0)) == []


def test_only_walls_covering_the_jamb_place_its_foot():
    """
    Only walls covering the jamb's bearing place its foot.

    A room 2.4 m wide, a jamb at (3, 0.9) on its far wall and a box's front at x = 2.5 just inside
    the door (fitted as a short wall of its own, which does not reach the jamb's bearing). The door
    side is refused IN_FRONT and the other side has no wall beside it, both with the foot on the
    far wall; neither the side wall's line nor the box's may carry the jamb's foot (on the box's
    line the box's own front would be a wall beside a door).
    """
    room = [((0.0, 1.2), (3.0, 1.2)), ((3.0, 1.2), (3.0, -1.2)), ((3.0, -1.2), (0.0, -1.2)),
            ((2.5, 0.8), (2.5, 0.5))]
    line = jamb(VIEW, (3.0, 0.9))
    for side, rejection in ((RIGHT, Rejection.IN_FRONT), (LEFT, Rejection.NO_WALL_BESIDE)):
        h = _side(room, line, side)
        assert h.rejection is rejection, (side, h.reason)
        assert np.allclose(h.foot_xy, (3.0, 0.9), atol=0.01), (side, h.foot_xy)


TAN_20_DEG = math.tan(math.radians(20.0))
NOT_CORNERS = {
    # a passage beside the jamb, its far wall at 6 m; a wall along y = 1 turns 90 deg at x = 1 only
    # (its line meets this wall at the jamb, but the wall does not reach the jamb's outer side)
    'side_wall_elsewhere': ([((3.0, 0.95), (3.0, -4.0)), ((6.0, 4.0), (6.0, 0.95)),
                             ((-1.0, 1.0), (1.0, 1.0))],
                            (3.0, 0.9), {}),
    # a corridor beside the jamb: its side wall meets this wall 0.6 m beyond the jamb (past
    # corner_gap_m)
    'corridor': ([((3.0, 0.6), (3.0, -4.0)), ((3.0, 1.2), (8.0, 1.2))], (3.0, 0.6), {}),
    # the wall beside the jamb turns back by 20 deg only (less than a corner's turn); no depth
    # beside the jamb, so only the fitted walls give it a wall line
    'turn_20_deg': ([((1.5, 0.45), (1.5, -4.0)), ((1.5, 0.48), (1.5 + 3.0 * TAN_20_DEG, 3.48))],
                    (1.5, 0.45), {'left_m': float('nan')}),
}


@pytest.mark.parametrize('case', sorted(NOT_CORNERS))
def test_a_wall_beside_the_jamb_that_is_no_corner(case):
    """
    Off the wall line beside the jamb (behind it or unseen) and no corner there.

    Another fitted wall is a corner only when it covers the outer side, turns by a corner's angle
    and meets this wall within corner_gap_m of the jamb.
    """
    segments, xy, kwargs = NOT_CORNERS[case]
    h = _side(segments, jamb(VIEW, xy, **kwargs), RIGHT)
    assert h.rejection is Rejection.NO_WALL_BESIDE and not h.corner, (h.reason, h.corner)

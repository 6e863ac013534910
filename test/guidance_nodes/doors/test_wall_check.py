# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The wall check of Two-line pairs on floor plans (floor_plans.py).

Each check refuses a pair that passes every other check, so that a check that stops working fails
its test.

The camera stands at the origin looking along +x; a plain wall runs across the view at x = 3 m
and a 0.9 m door's jambs stand at y = +-0.45 m on it (test_a_door_in_a_straight_wall_is_on_it).
"""
from __future__ import annotations

from dataclasses import replace
import math

from floor_plans import jamb
from floor_plans import plan_boundary
from floor_plans import plan_view
from floor_plans import wall
from guidance_nodes.doors.hypotheses import two_line_hypotheses
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.wall_check import check_wall
from guidance_nodes.doors.wall_check import Margin
from guidance_nodes.doors.wall_check import margin_verdict
from guidance_nodes.doors.wall_check import Rejection
import numpy as np
import pytest

VIEW = plan_view()
OPTS = HypothesisOptions()
LEFT, RIGHT = (3.0, 0.45), (3.0, -0.45)
BACK_M = math.hypot(4.5, 0.45)        # the floor behind an open door reaches a wall at x = 4.5 m


def _hypotheses(segments, lines, options: HypothesisOptions = OPTS):
    return two_line_hypotheses(VIEW, plan_boundary(VIEW, segments), lines, options=options)


def _only(segments, lines, options: HypothesisOptions = OPTS, variant: str | None = None):
    found = [h for h in _hypotheses(segments, lines, options) if variant is None
             or h.variant == variant]
    assert len(found) == 1, [(h.variant, h.reason) for h in found]
    return found[0]


def _refused_by(rejection: Rejection, segments, lines, options: HypothesisOptions = OPTS,
                variant=None) -> None:
    h = _only(segments, lines, options, variant)
    assert not h.on_wall and h.rejection is rejection, (h.rejection, h.reason)
    assert h.reason


def _oblique_door(distance_m: float, incidence_deg: float, width_m: float):
    """
    Make an oblique wall and a door's jambs on it.

    The wall runs through (distance_m, 0) and its normal is incidence_deg off the view.
    """
    a = math.radians(incidence_deg)
    along = np.array([-math.sin(a), math.cos(a)])
    centre = np.array([distance_m, 0.0])
    return ([(tuple(centre - 3 * along), tuple(centre + 3 * along))],
            tuple(centre + width_m / 2 * along), tuple(centre - width_m / 2 * along))


# ------------------------------------------------------------------ one margin

def test_a_margin_along_the_wall_line_is_wall():
    delta, tol = np.zeros(20), np.full(20, 0.06)
    assert margin_verdict(delta, tol, np.linspace(0.05, 0.3, 20), OPTS) is Margin.WALL


def test_a_margin_seen_in_too_few_columns_is_unseen():
    assert margin_verdict(np.zeros(1), np.full(1, 0.06), np.array([0.1]), OPTS) is Margin.UNSEEN
    delta = np.where(np.arange(20) < 8, 0.0, np.nan)             # 40 % of the columns seen
    assert margin_verdict(delta, np.full(20, 0.06), np.linspace(0.05, 0.3, 20),
                          OPTS) is Margin.UNSEEN


def test_a_margin_bunched_at_the_jamb_is_no_wall():
    """On the line but all within 3 cm of each other along it: a corner seen edge-on, no wall."""
    verdict = margin_verdict(np.zeros(20), np.full(20, 0.06), np.linspace(0.05, 0.08, 20), OPTS)
    assert verdict is Margin.MIXED


def test_a_margin_behind_or_in_front_of_the_line():
    along, tol = np.linspace(0.05, 0.3, 20), np.full(20, 0.06)
    assert margin_verdict(np.full(20, 0.5), tol, along, OPTS) is Margin.BEHIND
    assert margin_verdict(np.full(20, -0.5), tol, along, OPTS) is Margin.FRONT
    # every other column on the line, along all of the margin: not enough of it for a wall
    assert margin_verdict(np.where(np.arange(20) % 2, 0.5, 0.0), tol, along, OPTS) is Margin.BEHIND


# ------------------------------------------------------------------ pairs on floor plans

def test_a_door_in_a_straight_wall_is_on_it():
    h = _only([wall(3.0)], [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)])
    assert h.on_wall and h.rejection is None and h.reason == ''


def test_an_open_door_is_on_the_wall_beside_it():
    """Floor seen through the opening: the wall line is fitted beside the jambs ('outer')."""
    plan = [wall(3.0, -4, -0.45), wall(3.0, 0.45, 4), wall(4.5)]
    h = _only(plan, [jamb(VIEW, LEFT, right_m=BACK_M), jamb(VIEW, RIGHT, left_m=BACK_M)],
              variant='outer')
    assert h.on_wall and h.foot_a_xy[0] == pytest.approx(3.0, abs=0.01)


def test_a_wall_seen_too_obliquely():
    """A side wall 1 m to the left: the door on it is seen at 76 deg incidence."""
    _refused_by(Rejection.INCIDENCE, [((0.0, 1.0), (8.0, 1.0))], [jamb(VIEW, (3.5, 1.0)),
                                                                  jamb(VIEW, (4.3, 1.0))])


def test_a_pair_placed_too_imprecisely_along_the_wall():
    """
    2 m to the side on the front wall (36 deg incidence, 4 m away).

    Its feet are known to 0.021 m along the wall, more than max_along_error_m 0.015.
    """
    _refused_by(Rejection.ALONG_ERROR, [wall(3.0)], [jamb(VIEW, (3.0, 2.6)),
                                                     jamb(VIEW, (3.0, 1.7))],
                HypothesisOptions(max_along_error_m=0.015))


def test_a_margin_behind_the_wall_line():
    """Left of the pair the wall steps back 0.5 m: the pair stands out of the wall there."""
    _refused_by(Rejection.MARGIN_BEHIND, [wall(3.0, -4, 0.5), wall(3.5, 0.5, 4)],
                [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)])


def test_a_margin_off_the_wall_line():
    """
    Left of the pair.

    Half wall, then a recess, then something in front (neither wall nor front).
    """
    plan = [wall(3.0, -4, 0.62), wall(3.3, 0.6, 0.8), ((2.7, 0.62), (2.7, 0.72)),
            wall(3.0, 0.69, 4)]
    _refused_by(Rejection.MARGIN_OFF, plan, [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)])


def test_no_wall_beside_the_jambs():
    """A panel standing alone (no boundary beside it): nothing says it is in a wall."""
    _refused_by(Rejection.NO_WALL_BESIDE, [wall(3.0, -0.45, 0.45)],
                [jamb(VIEW, LEFT, left_m=math.nan), jamb(VIEW, RIGHT, right_m=math.nan)])


def test_too_narrow_in_the_view():
    """
    A 0.62 m door 5 m away seen at 70 deg, checked only in its middle 10 % (inside_inset 0.45).

    That middle covers less than two view columns.
    """
    plan, left, right = _oblique_door(5.0, 70.0, 0.62)
    _refused_by(Rejection.TOO_NARROW, plan, [jamb(VIEW, left), jamb(VIEW, right)],
                HypothesisOptions(inside_inset=0.45))


def test_floor_between_the_jambs_must_be_seen():
    """An opening with no floor boundary in it (the floor mask ends at the wall line)."""
    _refused_by(Rejection.INSIDE_UNSEEN, [wall(3.0, -4, -0.45), wall(3.0, 0.45, 4)],
                [jamb(VIEW, LEFT, right_m=math.nan), jamb(VIEW, RIGHT, left_m=math.nan)])


def test_nothing_may_stand_in_front_of_the_wall_between_the_jambs():
    """An open door with a box standing in its right third, 0.4 m before the wall line."""
    plan = [wall(3.0, -4, -0.45), wall(3.0, 0.45, 4), wall(4.5), ((2.6, -0.3), (2.6, -0.05))]
    _refused_by(Rejection.IN_FRONT, plan, [jamb(VIEW, LEFT, right_m=BACK_M),
                                           jamb(VIEW, RIGHT, left_m=BACK_M)],
                variant='outer')


def test_a_closed_door_bottom_must_be_straight():
    """
    The boundary between the jambs recedes 0.3 m in its middle half.

    A niche, not a door's bottom.
    """
    plan = [wall(3.0, -4, -0.22), wall(3.0, 0.22, 4), wall(3.3, -0.25, 0.25)]
    _refused_by(Rejection.NOT_STRAIGHT, plan, [jamb(VIEW, LEFT), jamb(VIEW, RIGHT)],
                variant='inner')


def test_a_boundary_short_of_a_wall_of_the_floor_colour_is_not_in_front_of_it():
    """
    The mask stops 0.5 m short of the wall beside a door; the floor's colour runs on.

    The reach the image gives (wall_foot) says where the foot may be: to 3.3 m the wall line at 3 m
    is within it (on the wall), to 2.7 m the margins are in front of it as without a reach.
    """
    short = plan_boundary(VIEW, [wall(2.5, -4, -0.45), wall(3.0, -0.45, 0.45),
                                 wall(2.5, 0.45, 4)])
    feet = np.array(LEFT), np.array(RIGHT)
    assert check_wall(VIEW, short, *feet, options=OPTS)[0] is Rejection.NO_WALL_BESIDE
    beyond = np.maximum(short.distance_m, plan_boundary(VIEW, [wall(3.3)]).distance_m)
    assert check_wall(VIEW, replace(short, reach_m=beyond), *feet, options=OPTS) is None
    before = np.maximum(short.distance_m, plan_boundary(VIEW, [wall(2.7)]).distance_m)
    refused = check_wall(VIEW, replace(short, reach_m=before), *feet, options=OPTS)
    assert refused[0] is Rejection.NO_WALL_BESIDE


@pytest.mark.parametrize('side', ['left', 'right'])
def test_a_jamb_that_is_the_edge_of_something_in_front_of_the_wall(side):
    """
    A cabinet 0.5 m before the wall ends exactly on one jamb's bearing.

    That 'jamb' is its edge, hiding the wall behind it (either jamb: each is checked).
    """
    cabinet_m = 2.5 / math.cos(math.atan2(0.45, 3.0))
    if side == 'left':
        plan, lines = [wall(3.0), wall(2.5, 0.375, 1.5)], [jamb(VIEW, LEFT, left_m=cabinet_m),
                                                           jamb(VIEW, RIGHT)]
    else:
        plan, lines = [wall(3.0), wall(2.5, -1.5, -0.375)], [jamb(VIEW, LEFT),
                                                             jamb(VIEW, RIGHT, right_m=cabinet_m)]
    _refused_by(Rejection.OCCLUDING_JAMB, plan, lines, variant='inner')

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
One-line verification on hand-made wall textures (wall_textures.py).

The jamb at s = 0, a 0.9 m door of DOOR from the floor to 2.05 m growing into +s, the wall beyond;
seen from 3 m by a camera 1.3 m high whose image shows the jamb's foot where the wall is
(test_a_door_beside_a_jamb_passes). Each case changes one thing and is refused by one check only.
"""
from __future__ import annotations

from dataclasses import replace
import math

from guidance_nodes.doors.one_line_verify import EDGE
from guidance_nodes.doors.one_line_verify import JambGeometry
from guidance_nodes.doors.one_line_verify import OCCLUDED
from guidance_nodes.doors.one_line_verify import OneLineCheck
from guidance_nodes.doors.one_line_verify import reach_m
from guidance_nodes.doors.one_line_verify import UNSEEN
from guidance_nodes.doors.one_line_verify import verify_region
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.options import OneLineOptions
from guidance_nodes.doors.verification import Check
import pytest
from wall_textures import DARK
from wall_textures import FLOOR
from wall_textures import OPTS
from wall_textures import WALL
from wall_textures import Wall

ONE = OneLineOptions()
REACH_M = reach_m(ONE, HypothesisOptions())
DISTANCE_M, CAMERA_M = 3.0, 1.3
JAMB = JambGeometry(distance_m=DISTANCE_M, camera_height_m=CAMERA_M,
                    foot_elevation_rad=math.atan2(-CAMERA_M, DISTANCE_M))


def _wall(**kwargs) -> Wall:
    return Wall(s_range=(-OPTS.margin_m, REACH_M + OPTS.margin_m), **kwargs)


def _verify(wall: Wall, jamb: JambGeometry = JAMB, **kwargs):
    return verify_region(wall.texture(), jamb, **kwargs)


def _refused_by(wall: Wall, check, jamb: JambGeometry = JAMB, **kwargs):
    v = _verify(wall, jamb, **kwargs)
    assert not v.ok and v.check is check, (v.check, v.reason)
    return v


def test_a_door_beside_a_jamb_passes():
    v = _verify(_wall())
    assert v.ok and v.end == EDGE and v.measured, v.reason
    assert v.width_m == pytest.approx(0.9, abs=0.05) and 2.0 <= v.height_m <= 2.2
    assert v.kind == 'panel' and v.score == pytest.approx(ONE.score_factor)


def test_a_door_cut_by_the_image_circle_passes_with_its_width_unknown():
    v = _verify(_wall().hide(0.0, 2.6, 0.6, REACH_M + OPTS.margin_m))
    assert (
        v.ok and v.end == UNSEEN and not v.measured and v.width_m == pytest.approx(0.6, abs=0.05)
    )


def test_a_door_behind_an_occluder_passes_with_its_width_unknown():
    """The colour changes at 0.5 m where the floor says a person stands before the wall."""
    wall = _wall().paint((60.0, 40.0, 20.0), 0.0, 1.75, 0.5, 0.9)
    v = _verify(wall, replace(JAMB, occluded_at=lambda _w: True))
    assert (
        v.ok and v.end == OCCLUDED and not v.measured and v.width_m == pytest.approx(0.5, abs=0.05)
    )


def test_what_stands_past_an_occluded_region_is_no_wall_beside_it():
    """
    What stands past an occluded region is not the wall beside the door.

    The person before the door (from 0.5 m on, 1.75 m tall) wears shoes and trousers of the floor's
    colour up to 0.3 m: there is no floor-wall junction where they stand, but they are not the wall
    beside the door; the junction is judged on the wall beyond the near jamb only.
    """
    wall = _wall().paint((60.0, 40.0, 20.0), 0.0, 1.75, 0.5, 1.3).paint(FLOOR, 0.0, 0.3, 0.5, 1.3)
    v = _verify(wall, replace(JAMB, occluded_at=lambda _w: True))
    assert v.ok and v.end == OCCLUDED and v.width_m == pytest.approx(0.5,
                                                                     abs=0.05), (v.check, v.reason)


def test_a_dark_opening_beside_a_jamb_passes_as_dark():
    assert _verify(_wall(door=DARK)).kind == 'dark'


@pytest.mark.parametrize('case', ['narrow', 'short_of_a_door', 'wider_than_a_door',
                                  'wider_than_reach',
                                  'unseen_too_wide'])
def test_the_region_must_have_a_door_width(case):
    """
    0.25 m seen.

    A measured 0.5 m (less than width_min_m); a measured 1.5 m (more than width_max_m, its far jamb
    seen within the reach); door colour all along the reach; or 1.3 m seen with its end out of the
    image (it could not be placed).
    """
    if case == 'wider_than_a_door':
        wall = _wall(width_m=1.5)
    elif case == 'narrow':
        wall = _wall().hide(0.0, 2.6, 0.25, REACH_M + OPTS.margin_m)
    elif case == 'short_of_a_door':
        wall = _wall(width_m=0.5)
    elif case == 'wider_than_reach':
        wall = _wall(width_m=REACH_M + OPTS.margin_m)
    else:
        wall = _wall(width_m=1.3).hide(0.0, 2.6, 1.3, REACH_M + OPTS.margin_m)
    _refused_by(wall, OneLineCheck.REGION_WIDTH)


def test_a_window_like_rectangle_with_a_sill_is_rejected():
    """A bright pane from a sill at 0.9 m to 2.05 m beside the jamb, wall below it."""
    wall = _wall(door=(95.0, -2.0, -8.0)).paint(WALL, 0.0, 0.9, 0.0, 0.9)
    v = _verify(wall)
    assert not v.ok and v.check in (Check.NOT_TO_FLOOR, Check.COLOUR_JUMP), (v.check, v.reason)


def test_a_floor_length_window_with_a_frame_at_its_foot_is_rejected():
    """A pane from 0.12 m up over a dark frame across its foot."""
    wall = _wall(door=(95.0, -2.0, -8.0)).paint((30.0, 0.0, 2.0), 0.0, 0.12, 0.0, 0.9)
    v = _verify(wall)
    assert not v.ok and v.check is Check.COLOUR_JUMP, (v.check, v.reason)


def test_the_cross_ratio_height_must_agree_with_the_wall():
    """
    The image shows the jamb's foot 0.6 m nearer than the wall line puts it.

    By the cross ratio the top edge is 1.9 m up, on the wall 2.05 m (the foot is not where the wall
    line says).
    """
    near = replace(JAMB, foot_elevation_rad=math.atan2(-CAMERA_M, DISTANCE_M - 0.6))
    _refused_by(_wall(), OneLineCheck.CROSS_RATIO, near)
    _refused_by(_wall(), OneLineCheck.CROSS_RATIO, replace(JAMB, foot_elevation_rad=float('nan')))


def test_the_region_must_reach_the_floor():
    """
    A dark opening whose lowest 0.1 m is of a third colour (a threshold board).

    Every other check passes (a dark region may change colour from band to band), but the region
    ends above the floor.
    """
    wall = _wall(door=DARK).paint((70.0, -20.0, -20.0), 0.0, 0.1, 0.0, 0.9)
    v = _refused_by(wall, OneLineCheck.FLOOR_CONTACT)
    assert v.kind == 'dark'


def test_the_region_must_reach_the_floor_over_most_of_its_width():
    """
    A dark opening with a bin standing in it.

    Its lowest 0.1 m is of a third colour over 40 % of the width, so the lowest rows hold the
    region in 56 % of its columns (under contact_share); with the uniformity check relaxed (it
    would refuse that row first) the floor contact refuses it.
    """
    wall = _wall(door=DARK).paint((70.0, -20.0, -20.0), 0.0, 0.1, 0.9 * 0.6, 0.9)
    _refused_by(wall, OneLineCheck.FLOOR_CONTACT, verify_options=replace(OPTS, min_row_share=0.0))


def test_the_oriented_box_must_have_a_door_aspect():
    """(Only binding with a narrower aspect range: a full door is 2.3 times as tall as wide.)."""
    _refused_by(_wall(), OneLineCheck.ASPECT, one_line=replace(ONE, aspect=(3.0, 6.5)))
    # too tall for it
    _refused_by(_wall(), OneLineCheck.ASPECT, one_line=replace(ONE, aspect=(1.4, 2.0)))
    _refused_by(_wall(), OneLineCheck.ASPECT, one_line=replace(ONE, max_tilt_deg=-1.0))


def test_inputs_are_not_modified():
    wall = _wall()
    texture = wall.texture()
    before = texture.lab.copy(), texture.seen.copy()
    verify_region(texture, JAMB)
    assert (texture.lab == before[0]).all() and (texture.seen == before[1]).all()

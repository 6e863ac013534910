# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
verify() on wall textures built here (CIE Lab arrays, no camera).

Each check refuses a case that passes every other check, so that a check that stops working fails
its test.

The plain wall is WALL, a 0.9 m door of DOOR from the floor to 2.05 m stands at s = 0 .. 0.9 m,
the floor in front of the wall is FLOOR, and everything is seen; that passes (test_a_door_passes).
Each case changes one thing.
"""
from __future__ import annotations

import math

from guidance_nodes.doors.options import VerifyOptions
from guidance_nodes.doors.verification import Check
from guidance_nodes.doors.verification import verify
import numpy as np
import pytest
from wall_textures import DARK
from wall_textures import DOOR
from wall_textures import OPTS
from wall_textures import TOP_M
from wall_textures import WALL
from wall_textures import Wall
from wall_textures import WIDTH_M


def _verify(wall: Wall, **kwargs):
    return verify(wall.texture(), WIDTH_M, **kwargs)


def _refused_by(wall: Wall, check: Check, **kwargs) -> None:
    v = _verify(wall, **kwargs)
    assert not v.ok and v.check is check, (v.check, v.reason)


def test_a_door_passes():
    v = _verify(Wall())
    assert v.ok and v.check is None and v.reason == ''
    assert v.kind == 'panel' and v.score == pytest.approx(1.0)
    # the top edge (the bands' step: within a few rows of 2.05)
    assert 2.0 <= v.height_m <= 2.2


def test_a_dark_opening_passes_as_dark():
    v = _verify(Wall(door=DARK))
    assert v.ok and v.kind == 'dark'


def test_too_oblique_to_verify():
    """The jambs' insets leave less than min_visible_width_m of the door."""
    _refused_by(Wall(), Check.TOO_OBLIQUE, insets_m=(0.35, 0.3))


def test_door_not_entirely_inside_the_fisheye():
    """3 % of the door below door_height_min_m is outside the image circle."""
    _refused_by(Wall().hide(0.0, 0.6, 0.74, 0.82), Check.OUTSIDE_FISHEYE)


def test_door_region_not_seen():
    """(Only reachable with min_seen_share lowered: then the region has no colour to compare.)."""
    _refused_by(Wall().hide(0.0, 2.6, 0.0, WIDTH_M), Check.REGION_UNSEEN,
                options=VerifyOptions(min_seen_share=0.0))


def test_top_edge_below_a_door_height():
    """A door-like panel 1.75 m tall (a low cupboard door, a panel): its top edge is too low."""
    v = _verify(Wall(top_m=1.75))
    assert not v.ok and v.check is Check.TOP_EDGE_HEIGHT and v.at_top_edge
    assert v.height_m < OPTS.door_height_min_m


def test_top_edge_above_a_door_height():
    """A door-coloured region 2.4 m tall (wall up to a bulkhead): its top edge is too high."""
    v = _verify(Wall(top_m=2.4))
    assert not v.ok and v.check is Check.TOP_EDGE_HEIGHT and v.at_top_edge
    assert v.height_m > OPTS.door_height_max_m


def test_a_step_weaker_than_min_top_step_is_no_top_edge():
    """
    The wall above the door differs from its top by dE 6.5 (< min_top_step 7).

    No top edge, although the step is sharp, at a door's height, and enough for the wall-above
    check.
    """
    v = _verify(Wall().paint((51.5, 10.0, 30.0), TOP_M + 0.01, 2.6, 0.0, WIDTH_M))
    assert not v.ok and v.check is Check.TOP_EDGE_HEIGHT and math.isnan(v.height_m)


def test_the_image_border_above_is_no_top_edge():
    """
    Above 2.4 m the wall is outside the fisheye (black there).

    That far stronger step is no top edge, the door's own at 2.05 m is.
    """
    everywhere = (-OPTS.margin_m, WIDTH_M + OPTS.margin_m)
    v = _verify(Wall().paint((0.0, 0.0, 0.0), 2.41, 2.6, *everywhere).hide(2.41, 2.6, *everywhere))
    assert v.ok and 2.0 <= v.height_m <= 2.2


def test_top_edge_must_be_sharp():
    """
    The door's colour fades into the wall's over 0.3 m (shading).

    The bands step at a door's height, but no pair of rows two apart does.
    """
    wall = Wall()
    for z in wall.z[(wall.z >= 1.9 - 1e-6) & (wall.z <= 2.2 + 1e-6)]:
        f = (z - 1.9) / 0.3
        wall.paint(tuple((1 - f) * np.array(DOOR) + f * np.array(WALL)), z, z, 0.0, WIDTH_M)
    v = _verify(wall)
    assert not v.ok and v.check is Check.TOP_EDGE_NOT_SHARP and v.at_top_edge


def test_wall_above_the_door_must_be_seen():
    """Only 0.08 m of wall above the top edge is in the fisheye (with min_above_seen_m 0.12)."""
    _refused_by(Wall().hide(2.16, 2.6, 0.0, WIDTH_M), Check.ABOVE_UNSEEN,
                options=VerifyOptions(min_above_seen_m=0.12))


def test_colour_must_change_at_the_top_edge():
    """
    A stripe at 2.05-2.25 m, then the door's colour again above it.

    The step at the edge is a stripe's, the wall above is no other colour than the door's top.
    """
    wall = Wall().paint((60.0, 10.0, 30.0), 2.05, 2.25, 0.0,
                        WIDTH_M).paint((49.0, 10.0, 30.0), 2.25, 2.6, 0.0, WIDTH_M)
    v = _verify(wall)
    assert not v.ok and v.check is Check.NO_CHANGE_AT_TOP and v.at_top_edge


def test_the_wall_beside_must_run_on_past_the_top_edge():
    """A two-tone wall changing colour at 2.05 m on both sides: a stretch between two doors."""
    _refused_by(Wall().paint((60.0, -20.0, 20.0), 2.05, 2.6, -0.3, WIDTH_M + 0.3),
                Check.WALL_ENDS_AT_TOP)


def test_a_side_not_seen_past_the_top_edge_does_not_run_on():
    """
    The same two-tone wall with the left side outside the fisheye above 2 m.

    The right side ends at the top edge and the left says nothing, so nothing is seen running on.
    """
    wall = Wall().paint((60.0, -20.0, 20.0), 2.05, 2.6, -0.3, WIDTH_M
                        + 0.3).hide(2.0, 2.6, -0.3, -0.01)
    _refused_by(wall, Check.WALL_ENDS_AT_TOP)


def test_no_wall_seen_beside_the_jambs():
    """The wall beside both jambs is outside the fisheye below 1.5 m (seen only near the top)."""
    _refused_by(Wall().hide(0.0, 1.5, -0.3, -0.01).hide(0.0, 1.5, WIDTH_M + 0.01, WIDTH_M + 0.3),
                Check.NO_WALL_BESIDE)


def test_same_colour_as_the_wall():
    """The region differs from the wall beside it by dE 6 only (a wall patch under a transom)."""
    wall = Wall(door=(80.0, 3.0, 10.0)).paint((55.0, 20.0, 0.0), TOP_M, 2.6, 0.0, WIDTH_M)
    _refused_by(wall, Check.SAME_AS_WALL)


def test_door_colour_must_not_continue_beside_a_jamb():
    """The door's colour runs on left of the first jamb (a wall patch of door colour)."""
    _refused_by(Wall().paint(DOOR, 0.0, TOP_M, -0.3, 0.0), Check.CONTINUES_BESIDE_JAMB)


def test_region_must_be_one_uniform_colour_per_row():
    """A strip of another colour over 30 % of the door's width (a glazed panel, a poster)."""
    _refused_by(Wall().paint((70.0, -20.0, 0.0), 0.8, 1.4, 0.55, 0.8), Check.NOT_UNIFORM)


def test_region_must_reach_the_floor():
    """A dark region whose lowest 0.3 m is wall (a dark picture or window off the floor)."""
    _refused_by(Wall(door=DARK).paint(WALL, 0.0, 0.3, 0.0, WIDTH_M), Check.NOT_TO_FLOOR)


def test_floor_wall_junction_must_show():
    """
    The strip in front of the line is the wall beside the door and the door before it.

    The line lies behind the wall (the mask climbed it): not the floor-wall junction.
    """
    wall = Wall(floor=WALL)
    wall.floor[:, (wall.s >= 0.0) & (wall.s <= WIDTH_M)] = DOOR
    _refused_by(wall, Check.NO_JUNCTION)


def test_floor_wall_junction_must_show_on_both_sides():
    """Only before the right side has the floor the wall's colour (the mask ends short there)."""
    wall = Wall()
    wall.floor[:, wall.s >= WIDTH_M + OPTS.margin_gap_m] = WALL
    _refused_by(wall, Check.NO_JUNCTION)


def test_no_colour_jump_inside_a_panel():
    """A panel of another colour below 0.3 m (a window's sill, a low cabinet): a colour jump."""
    _refused_by(Wall().paint((30.0, 30.0, 40.0), 0.0, 0.3, 0.0, WIDTH_M), Check.COLOUR_JUMP)


def test_checks_run_in_order_and_the_first_failure_is_reported():
    """A sill and no floor-wall junction: the junction is checked first."""
    wall = Wall(floor=WALL).paint((30.0, 30.0, 40.0), 0.0, 0.3, 0.0, WIDTH_M)
    assert _verify(wall).check is Check.NO_JUNCTION


def test_inputs_are_not_modified():
    wall = Wall()
    texture = wall.texture()
    before = texture.lab.copy(), texture.seen.copy()
    verify(texture, WIDTH_M)
    assert np.array_equal(texture.lab, before[0]) and np.array_equal(texture.seen, before[1])
    assert math.isfinite(verify(texture, WIDTH_M).height_m)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The junction where the wall has the floor's colour (junction.py), and double doors.

There the wall beside the door cannot show the junction by colour, so the door's own foot must:
the door on such a wall passes, and a line in front of or behind the wall, or a sill, does not.
A pair wider than a single door needs the line where a double door's leaves meet.
"""
from __future__ import annotations

from floor_plans import jamb
from floor_plans import plan_boundary
from floor_plans import plan_view
from floor_plans import wall
from guidance_nodes.doors.hypotheses import two_line_hypotheses
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.verification import Check
from guidance_nodes.doors.verification import verify
from guidance_nodes.doors.wall_check import Rejection
from wall_textures import DOOR
from wall_textures import FLOOR
from wall_textures import OPTS
from wall_textures import WALL
from wall_textures import Wall
from wall_textures import WIDTH_M

# a white wall on a white floor, as in door6's lobby: dE 3 apart
PALE_WALL = (74.0, -1.0, 6.0)
PALE_FLOOR = (71.0, 0.0, 7.0)


def _pale() -> Wall:
    return Wall(wall=PALE_WALL, floor=PALE_FLOOR)


def test_a_door_on_a_floor_coloured_wall_passes():
    """The wall beside it is dE 3 from the floor, the door's foot meets the floor."""
    v = verify(_pale().texture(), WIDTH_M)
    assert v.ok, (v.check, v.reason)


def test_a_line_in_front_of_a_floor_coloured_wall_is_refused():
    """The line stands in front of the wall: its lowest rows see the floor, at the door too."""
    wall = _pale().paint(PALE_FLOOR, 0.0, 0.08, 0.0, WIDTH_M)
    v = verify(wall.texture(), WIDTH_M)
    assert not v.ok and v.check is Check.NO_JUNCTION, (v.check, v.reason)


def test_a_line_behind_a_floor_coloured_wall_is_refused():
    """The line stands behind the wall: the strip 'in front' is the door's foot."""
    wall = _pale()
    wall.floor[:, (wall.s >= 0.0) & (wall.s <= WIDTH_M)] = DOOR
    v = verify(wall.texture(), WIDTH_M)
    assert not v.ok and v.check is Check.NO_JUNCTION, (v.check, v.reason)


def test_a_sill_on_a_floor_coloured_wall_is_refused_at_the_junction():
    """Below the panel a cabinet of another colour: the door's foot is not the door's."""
    wall = _pale().paint((30.0, 30.0, 40.0), 0.0, 0.3, 0.0, WIDTH_M)
    v = verify(wall.texture(), WIDTH_M)
    assert not v.ok and v.check is Check.NO_JUNCTION, (v.check, v.reason)


def test_a_wall_coloured_strip_before_one_side_only_is_still_refused():
    """
    The strip before the right side has the wall's colour, elsewhere the floor's.

    That side's wall differs from the floor seen before the other side: it is kept, and shows no
    step (the line is behind the wall there).
    """
    wall = Wall()
    wall.floor[:, wall.s >= WIDTH_M + OPTS.margin_gap_m] = WALL
    v = verify(wall.texture(), WIDTH_M)
    assert not v.ok and v.check is Check.NO_JUNCTION, (v.check, v.reason)


def test_a_wall_that_differs_from_the_floor_is_judged_beside_the_door():
    """With the wall unlike the floor, the door's foot alone does not pass a wall-less line."""
    wall = Wall(floor=FLOOR)
    wall.floor[:, wall.s < 0.0] = WALL
    v = verify(wall.texture(), WIDTH_M)
    assert not v.ok and v.check is Check.NO_JUNCTION, (v.check, v.reason)


def test_a_double_door_wide_is_within_the_widths():
    """Double doors up to 1.8 m (measured up to 0.07 m wider) are hypotheses."""
    assert HypothesisOptions().width_max_m >= 1.87
    v = verify(Wall(width_m=1.8, s_range=(-OPTS.margin_m, 1.8 + OPTS.margin_m)).texture(), 1.8)
    assert v.ok, (v.check, v.reason)


def test_a_double_door_needs_the_line_where_its_leaves_meet():
    """A 1.6 m pair is a double door with a line between its jambs, not without."""
    view = plan_view()
    boundary = plan_boundary(view, [wall(3.0)])
    jambs = [jamb(view, (3.0, 0.8)), jamb(view, (3.0, -0.8))]
    wide = [h for h in two_line_hypotheses(view, boundary, jambs) if h.width_m > 1.5]
    assert wide and all(h.rejection is Rejection.NO_MEETING_STILES for h in wide)
    seam = jamb(view, (3.0, 0.0))
    wide = [h for h in two_line_hypotheses(view, boundary, jambs + [seam]) if h.width_m > 1.5]
    assert wide and all(h.on_wall for h in wide)
    # a line 0.2 m inside a jamb leaves a leaf too narrow: no double door
    off = jamb(view, (3.0, 0.6))
    wide = [h for h in two_line_hypotheses(view, boundary, jambs + [off]) if h.width_m > 1.5]
    assert wide and not any(h.on_wall for h in wide)

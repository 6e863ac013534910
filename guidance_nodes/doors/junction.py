# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor-wall junction at a hypothesis's wall line, from the wall texture's colours.

Beside the door where the wall differs from the floor, at the door's own foot where it does not.
"""
from __future__ import annotations

from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.options import VerifyOptions
from guidance_nodes.doors.texture import block
from guidance_nodes.doors.texture import block_colour
from guidance_nodes.doors.texture import rows_between
from guidance_nodes.doors.texture import WallTexture
import numpy as np


def junction_contrast(texture: WallTexture, width_m: float, door_colour: np.ndarray,
                      inside: np.ndarray, o: VerifyOptions) -> float:
    """
    Return the colour step between the wall's foot and the floor in front, on the weaker side.

    At the true wall line the floor meets the wall there. A line placed in front of the wall
    (the floor mask stopped short) sees floor on both sides of it, a line behind the wall (the
    mask climbed the wall) sees wall on both: either moves the jambs' feet, so no door. inf when
    no side is seen.

    Colour can show that step only where the wall differs from the floor. In door6's white lobby
    the wall beside the doors is dE 1-5 from the floor from its foot up to 0.5 m (dE 2-4 at
    0.12-0.4 m): its junction steps of dE 1-2 say nothing about where the line is. A side without
    the step whose wall above its foot is within min_wall_contrast of the floor (the contrast
    this verification trusts as an edge elsewhere) says nothing; when both sides are seen and
    say nothing, the door's own foot must show the step instead (its panel or frame meets the floor
    at the line; a line in front of the wall sees floor there too, one behind it sees the door in
    front). Each side's wall is compared with its own strip, and only when the strips of both
    sides agree (the floor is one floor; door6's differ by up to dE 7 across a door): a strip that
    has the wall's colour in front of one side only (the line behind the wall there) keeps that
    side in.
    """
    z, s = texture.z_m, texture.s_m
    foot = rows_between(z, o.wall_foot_m[0], o.wall_foot_m[1])
    low, high = o.wall_above_foot_m
    bands = [rows_between(z, b, b + o.top_band_m) for b in np.arange(low, high, o.top_band_m)]
    sides = []   # (wall's foot, floor in front, the wall's colours above its foot) per seen side
    for cols in (s <= -o.margin_gap_m, s >= width_m + o.margin_gap_m):
        if cols.sum() < o.min_side_columns or not texture.seen[block(foot, cols)].all():
            continue
        sides.append((fast_median(texture.lab[block(foot, cols)].reshape(-1, 3), axis=0),
                      fast_median(texture.floor_lab[:, cols].reshape(-1, 3), axis=0),
                      [c for c in (block_colour(texture, b, cols) for b in bands)
                       if c is not None]))
    if not sides:
        return float('inf')
    floors_agree = all(np.linalg.norm(f - sides[0][1]) < o.min_wall_contrast
                       for _, f, _ in sides)
    steps, floor_coloured = [], []
    for wall, floor, upper in sides:
        steps.append(float(np.linalg.norm(wall - floor)))
        floor_coloured.append(floors_agree and bool(upper) and max(
            np.linalg.norm(c - floor) for c in upper) < o.min_wall_contrast)
    if min(steps) >= o.min_junction_contrast or len(sides) < 2 or not all(floor_coloured):
        return min(steps)
    # Only both sides floor-coloured hand the judgement to the door's foot. With one side left
    # out the other alone would pass a line that is wrong at it (indoor7, pipeline floor: a
    # false door); one side seen alone says little of the wall: where the line stands well in
    # front of a wall (door4's corridor end behind a One-line corner hypothesis) its rows up to
    # 0.4 m are floor seen beyond the line, as floor-coloured as door6's white wall.
    return _door_foot_contrast(texture, door_colour, inside, foot, o)


def _door_foot_contrast(texture: WallTexture, door_colour: np.ndarray, inside: np.ndarray,
                        foot: np.ndarray, o: VerifyOptions) -> float:
    """
    Return the step between the door's foot and the floor in front of it (0 when not the door's).

    The foot rows between the jambs must have the door's colour (within colour_tolerance of the
    door's): a sill or a cabinet below a panel is no door meeting the floor.
    """
    if not texture.seen[block(foot, inside)].all():
        return 0.0
    door_foot = fast_median(texture.lab[block(foot, inside)].reshape(-1, 3), axis=0)
    if np.linalg.norm(door_foot - door_colour) > o.colour_tolerance:
        return 0.0
    floor = fast_median(texture.floor_lab[:, inside].reshape(-1, 3), axis=0)
    return float(np.linalg.norm(door_foot - floor))

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Verification of a Two-line hypothesis on the wall's texture.

The paper's cross-ratio and distance-to-floor tests, and its uniform colour region.

A door is a region between the jambs that is one colour in every row (a panel, or dark for an
open door), differs from the wall beside it at every height from the floor up, and ends at a top
edge at a door's height (1.9-2.25 m: with the floor distance known, height follows from the
elevation angle, which is what the paper's cross-ratio computes), above which the wall's colour
returns. A window (its lower part is wall), a picture or a patch off the floor, a wall patch of
door colour that continues past a jamb, or a region without a top edge at a door's height fail.
verify() runs the checks in order (each a Check); the first that fails says why.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
import math

import cv2
from guidance_nodes.doors.hypotheses import DoorHypothesis
from guidance_nodes.doors.junction import junction_contrast
from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.options import VerifyOptions
from guidance_nodes.doors.texture import block
from guidance_nodes.doors.texture import block_colour
from guidance_nodes.doors.texture import fill_rows
from guidance_nodes.doors.texture import median_colour
from guidance_nodes.doors.texture import rows_between
from guidance_nodes.doors.texture import seen_row_medians
from guidance_nodes.doors.texture import WallTexture
from guidance_nodes.doors.vertical_view import VerticalView
import numpy as np

MIN_BAND_ROWS = 2   # bands of rows compared for colour steps are at least this tall


class Check(Enum):
    """The verification checks, in the order verify() runs them."""

    # the door between the insets is too narrow in the texture
    TOO_OBLIQUE = 'too_oblique'
    OUTSIDE_FISHEYE = 'outside_fisheye'         # the door is not entirely inside the fisheye
    REGION_UNSEEN = 'region_unseen'             # no colour of the region
    TOP_EDGE_HEIGHT = 'top_edge_height'         # no top edge at a door's height
    TOP_EDGE_NOT_SHARP = 'top_edge_not_sharp'   # the top edge is no sharp line across the door
    ABOVE_UNSEEN = 'above_unseen'               # the wall above the top edge not seen
    NO_CHANGE_AT_TOP = 'no_change_at_top'       # the wall above has the door's colour
    WALL_ENDS_AT_TOP = 'wall_ends_at_top'       # nothing beside it runs on past its top edge
    NO_WALL_BESIDE = 'no_wall_beside'           # no wall seen beside the jambs
    SAME_AS_WALL = 'same_as_wall'               # the region has the colour of the wall beside it
    CONTINUES_BESIDE_JAMB = 'continues_beside_jamb'   # the region's colour continues past a jamb
    NOT_UNIFORM = 'not_uniform'                 # a row of the region is not one colour
    NOT_TO_FLOOR = 'not_to_floor'               # rows of the region have the wall's colour
    NO_JUNCTION = 'no_junction'                 # no floor-wall junction at the wall line
    COLOUR_JUMP = 'colour_jump'                 # the colour jumps inside a panel (a sill)


@dataclass(frozen=True)
class Verification:
    ok: bool
    reason: str
    height_m: float = float('nan')
    kind: str = ''
    score: float = 0.0
    # failed on the top edge: the same with the jambs' feet a little moved
    at_top_edge: bool = False
    check: Check | None = None   # the check that failed (None when ok)


def _refused(check: Check, reason: str, **found) -> Verification:
    return Verification(False, reason, check=check, **found)


@dataclass(frozen=True)
class _Region:
    """What verification measured of the region between the jambs."""

    inside: np.ndarray      # (S,) bool, the texture columns between the insets
    colour: np.ndarray      # (3,) its median colour
    profile: np.ndarray     # (Z, 3) each row's median colour
    row_seen: np.ndarray    # (Z,) share of each row inside the fisheye


@dataclass(frozen=True)
class _Top:
    height_m: float
    above_contrast: float   # colour distance between the wall above and the door's top


def jamb_insets(view: VerticalView, hypothesis: DoorHypothesis,
                options: VerifyOptions) -> tuple[float, float]:
    """
    Insets (m) inside the first and second jamb.

    Seen obliquely, the far jamb's reveal (the wall's thickness inside the opening) covers
    reveal_depth_m * tan(incidence) of the door.
    """
    centre = hypothesis.centre_xy - view.camera_xy
    cos_incidence = abs(float(hypothesis.normal_xy @ centre)) / max(float(np.linalg.norm(centre)),
                                                                    1e-9)
    reveal = options.reveal_depth_m * math.tan(math.acos(min(1.0, cos_incidence)))
    far_a = np.linalg.norm(hypothesis.foot_a_xy
                           - view.camera_xy) > np.linalg.norm(hypothesis.foot_b_xy
                                                              - view.camera_xy)
    return (options.inset_m + reveal, options.inset_m) if far_a else (options.inset_m,
                                                                      options.inset_m + reveal)


def verify(texture: WallTexture, width_m: float, *, insets_m: tuple[float, float] | None = None,
           options: VerifyOptions = VerifyOptions()) -> Verification:
    """
    Tell whether the wall texture is a door between s = 0 and s = width_m.

    (Two-line verification.)

    Works on row profiles (each row's median colour between the jambs), so that a door lit
    from above, brighter at the top than at the bottom, is still one region: every row must be
    uniform around its own colour and differ from the wall beside it at that height, from the
    floor up to a top edge at a door's height, above which the wall's colour returns.
    """
    o = options
    region = _region(texture, width_m, insets_m or (o.inset_m, o.inset_m), o)
    if isinstance(region, Verification):
        return region
    top = _top(texture, region, o)
    if isinstance(top, Verification):
        return top
    beside = _beside(texture, width_m, region, top.height_m, o)
    if isinstance(beside, Verification):
        return beside
    sides, contrasts = beside
    body = _body(texture, width_m, region, top.height_m, sides, o)
    if isinstance(body, Verification):
        return body
    uniform, distinct_share, kind = body
    contrast = min(top.above_contrast, max(contrasts))
    score = (uniform + distinct_share + min(1.0, contrast / (o.score_contrast_scale
                                                             * o.min_wall_contrast))) / 3
    return Verification(True, '', height_m=top.height_m, kind=kind, score=float(score))


def _region(texture: WallTexture, width_m: float, insets_m: tuple[float, float],
            o: VerifyOptions) -> _Region | Verification:
    """
    Check the region between the jambs.

    It must be wide enough and inside the fisheye; it gives its colour and row profile.
    """
    z, s = texture.z_m, texture.s_m
    inset_a, inset_b = insets_m
    if width_m - inset_a - inset_b < o.min_visible_width_m:
        return _refused(Check.TOO_OBLIQUE, 'too oblique to verify')
    inside = (s >= inset_a) & (s <= width_m - inset_b)
    if texture.seen[block(rows_between(z, 0.0, o.door_height_min_m),
                          inside)].mean() < o.min_seen_share:
        return _refused(Check.OUTSIDE_FISHEYE, 'door not entirely inside the fisheye')
    colour = block_colour(texture, rows_between(z, *o.colour_rows_m), inside)
    if colour is None:
        return _refused(Check.REGION_UNSEEN, 'door region not seen')
    profile = fast_median(texture.lab[:, inside], axis=1)                  # (Z, 3) row colours
    row_seen = np.count_nonzero(texture.seen[:, inside], axis=1) / np.count_nonzero(inside)
    return _Region(inside, colour, profile, row_seen)


def _top(texture: WallTexture, region: _Region, o: VerifyOptions) -> _Top | Verification:
    """
    Check the top edge.

    At a door's height, a sharp line across the door, the wall seen above it and of another colour
    than the door's top.
    """
    z = texture.z_m
    height = _top_edge(z, region.profile, region.row_seen >= o.min_row_seen, o)
    if not o.door_height_min_m <= height <= o.door_height_max_m:
        return _refused(Check.TOP_EDGE_HEIGHT, f'top edge at {height:.2f} m', height_m=height,
                        at_top_edge=True)
    sharp = _top_edge_share(texture, region.inside, height, o)
    if sharp < o.min_top_edge_share:
        return _refused(Check.TOP_EDGE_NOT_SHARP,
                        f'top edge is not a sharp line across the door ({sharp:.0%} of '
                        'its columns)', height_m=height, at_top_edge=True)
    above = rows_between(z, height + o.above_rows_m[0], height + o.above_rows_m[1]) \
        & (region.row_seen >= o.min_above_row_seen)
    if above.sum() * o.texture_step_m < o.min_above_seen_m:
        return _refused(Check.ABOVE_UNSEEN, 'wall above the door not seen', height_m=height)
    top = fast_median(region.profile[rows_between(z, height - o.top_rows_m[1], height
                                                  - o.top_rows_m[0])], axis=0)
    above_colour = block_colour(texture, above, region.inside)
    above_contrast = float(np.linalg.norm(above_colour - top)) if above_colour is not None else 0.0
    if above_contrast < o.above_contrast_share * o.min_wall_contrast:
        return _refused(Check.NO_CHANGE_AT_TOP,
                        f'no colour change at the top edge (dE {above_contrast:.0f})',
                        height_m=height, at_top_edge=True)
    return _Top(height, above_contrast)


def _beside(texture: WallTexture, width_m: float, region: _Region, height_m: float,
            o: VerifyOptions) -> tuple[list[np.ndarray], list[float]] | Verification:
    """
    Check the wall beside the jambs.

    It runs on past the top edge, and the door differs from it (on one side at least, and not too
    little on the other). Its row profiles and contrasts.
    """
    if not _wall_continues_beside(texture, width_m, height_m, o):
        return _refused(Check.WALL_ENDS_AT_TOP,
                        'nothing beside it runs on past its top edge (a wall between two '
                        'doors, not a door)', height_m=height_m)
    sides = _side_profiles(texture, width_m, height_m, o)
    side_rows = rows_between(texture.z_m, o.side_rows_m[0], min(height_m, o.side_rows_m[1]))
    contrasts = [float(np.linalg.norm(fast_median(p[side_rows], axis=0)
                                      - region.colour)) for p in sides]
    if not contrasts:
        return _refused(Check.NO_WALL_BESIDE, 'no wall seen beside the jambs', height_m=height_m)
    if max(contrasts) < o.min_wall_contrast:
        return _refused(Check.SAME_AS_WALL, 'same colour as the wall beside it', height_m=height_m)
    if min(contrasts) < o.min_side_contrast_share * o.min_wall_contrast:
        return _refused(Check.CONTINUES_BESIDE_JAMB, 'door colour continues beside a jamb',
                        height_m=height_m)
    return sides, contrasts


def _body(texture: WallTexture, width_m: float, region: _Region, height_m: float,
          sides: list[np.ndarray],
          o: VerifyOptions) -> tuple[float, float, str] | Verification:
    """
    Check the region from the floor to below the top edge.

    One colour per row, unlike the wall's in (nearly) every row, a floor-wall junction at the wall
    line, and no jump of colour (a sill) inside a panel. Its uniform share, distinct share and kind
    ('dark' or 'panel').
    """
    z, profile = texture.z_m, region.profile
    body = rows_between(z, o.body_bottom_m, height_m - o.body_top_gap_m)
    offset = texture.lab[block(body, region.inside)] - profile[body, None, :]
    spread_sq = np.einsum('ijk,ijk->ij', offset, offset)                 # squared CIE76 distances
    uniform = float(np.count_nonzero(spread_sq <= o.colour_tolerance ** 2,
                                     axis=1).min() / spread_sq.shape[1])
    if uniform < o.min_row_share:
        return _refused(Check.NOT_UNIFORM,
                        f'not one uniform region ({uniform:.0%} in its worst row)',
                        height_m=height_m)
    distinct = np.max([np.linalg.norm(profile[body] - p[body], axis=1) for p in sides], axis=0)
    distinct_share = float((distinct >= o.min_row_contrast_share * o.min_wall_contrast).mean())
    if distinct_share < o.min_distinct_rows:
        return _refused(Check.NOT_TO_FLOOR,
                        f'region is wall-coloured in {1 - distinct_share:.0%} of its rows '
                        '(does not reach the floor)', height_m=height_m)
    junction = junction_contrast(texture, width_m, region.colour, region.inside, o)
    if junction < o.min_junction_contrast:
        return _refused(Check.NO_JUNCTION,
                        f'no floor-wall junction at the wall line (dE {junction:.0f}): the '
                        'floor mask ends before or beyond the wall', height_m=height_m)
    kind = 'dark' if region.colour[0] <= o.dark_lightness_max else 'panel'
    jump = _largest_step(profile[body], max(MIN_BAND_ROWS,
                                            int(round(o.body_band_m / o.texture_step_m))))
    if kind == 'panel' and jump > o.max_body_step:
        # A light gradient changes little from band to band; a sill or floor below is a jump.
        # (A dark opening may show the room beyond: not one colour, but no wall either.)
        return _refused(Check.COLOUR_JUMP, f'colour jumps by dE {jump:.0f} inside the region',
                        height_m=height_m)
    return uniform, distinct_share, kind


def _top_edge_share(texture: WallTexture, inside: np.ndarray, height_m: float,
                    o: VerifyOptions) -> float:
    """
    Share of the door's columns with a sharp step at the top edge.

    Across top_edge_rows_apart rows (near the edge found) at least top_edge_step_share of the step
    between the broad bands. A door's top is a sharp horizontal line across it; shading on a wall
    changes slowly.
    """
    z = texture.z_m
    edge = int(np.argmin(np.abs(z - height_m)))
    lab = texture.lab[:, inside]
    upper = median_colour(lab, rows_between(z, height_m + o.top_edge_gap_m, height_m
                                            + o.top_band_m))
    lower = median_colour(lab, rows_between(z, height_m - o.top_band_m, height_m
                                            - o.top_edge_gap_m))
    if upper is None or lower is None:
        return 0.0
    broad = float(np.linalg.norm(upper - lower))
    best = np.zeros(lab.shape[1])
    apart, near = o.top_edge_rows_apart, o.top_edge_search_rows
    # rows r (above) and r + apart
    for r in range(max(edge - near, 0), min(edge + near, len(z) - apart)):
        best = np.maximum(best, np.linalg.norm(lab[r] - lab[r + apart], axis=1))
    return float((best >= o.top_edge_step_share * broad).mean())


def _wall_continues_beside(texture: WallTexture, width_m: float, height_m: float,
                           o: VerifyOptions) -> bool:
    """
    Tell whether the wall beside the door runs on past the top edge's height.

    One side is enough. A door's top edge is a lintel in a wall that continues beside it; a stretch
    of wall between two doors also shows a 'top edge' at a door's height (their tops, a ceiling
    line) but what lies beside it ends there too.
    """
    z, s = texture.z_m, texture.s_m
    near, far = o.beside_rows_m
    below, above = rows_between(z, height_m - far, height_m
                                - near), rows_between(z, height_m + near, height_m + far)
    for cols in (s <= -o.margin_gap_m, s >= width_m + o.margin_gap_m):
        lower, upper = block_colour(texture, below, cols), block_colour(texture, above, cols)
        if lower is None or upper is None:
            continue
        step = np.linalg.norm(lower - upper)
        if step < o.min_wall_contrast:
            return True
    return False


def _largest_step(profile: np.ndarray, band: int) -> float:
    """Largest colour distance between a band of rows and the band just below it."""
    if len(profile) < 2 * band:
        return 0.0
    bands = fast_median(np.lib.stride_tricks.sliding_window_view(profile, band, axis=0), axis=2)
    return float(np.linalg.norm(bands[:-band] - bands[band:], axis=1).max())


def _side_profiles(texture: WallTexture, width_m: float, height_m: float,
                   o: VerifyOptions) -> list[np.ndarray]:
    """
    Return the wall's row colours (Z, 3) left and right of the jambs (those seen).

    They are smoothed over rows.
    """
    z, s = texture.z_m, texture.s_m
    rows = rows_between(z, o.side_rows_m[0], min(height_m, o.side_rows_m[1]))
    out = []
    for cols in (s <= -o.margin_gap_m, s >= width_m + o.margin_gap_m):
        if cols.sum() < o.min_side_columns or texture.seen[block(rows,
                                                                 cols)].mean() < o.min_side_seen:
            continue
        seen = texture.seen[:, cols]
        profile = fast_median(texture.lab[:, cols], axis=1) if seen.all() \
            else fill_rows(seen_row_medians(texture.lab[:, cols], seen))
        band = max(1, int(round(o.top_band_m / o.texture_step_m)))
        out.append(cv2.blur(profile.astype(np.float32)[:, None, :], (1, band))[:, 0, :])
    return out


def _top_edge(z: np.ndarray, profile: np.ndarray, row_seen: np.ndarray, o: VerifyOptions) -> float:
    """
    Return the height of the strongest colour step of the row profile within top_edge_search_m.

    NaN: none of at least min_top_step.

    A step of bands (each top_band_m tall) rather than a threshold on single rows, so that light
    gradients, signs and vents on a real door do not end it early.
    """
    band = max(MIN_BAND_ROWS, int(round(o.top_band_m / o.texture_step_m)))
    # bands[k] = median of rows k .. k + band - 1; for an edge between rows i and i + 1 the band
    # above ends at row i (index i - band + 1) and the band below starts at row i + 1.
    bands = fast_median(np.lib.stride_tricks.sliding_window_view(profile, band, axis=0), axis=2)
    i = np.nonzero(rows_between(z, *o.top_edge_search_m))[0]
    i = i[(i - band + 1 >= 0) & (i + 1 < len(bands))]
    seen_bands = np.lib.stride_tricks.sliding_window_view(row_seen, band).all(axis=1)
    i = i[seen_bands[i - band + 1] & seen_bands[i + 1]]   # never an edge against the image border
    if len(i) == 0:
        return float('nan')
    # The band below may start a little lower: a frame's head trim or its groove between.
    below = i[:, None] + 1 + np.arange(int(round(o.top_trim_m / o.texture_step_m)) + 1)[None, :]
    usable = below < len(bands)
    below = np.minimum(below, len(bands) - 1)
    usable &= seen_bands[below]
    usable[:, 0] = True
    steps = np.linalg.norm(bands[i - band + 1][:, None, :] - bands[below], axis=2)
    step = np.where(usable, steps, 0.0).max(axis=1)
    k = int(np.argmax(step))
    return float(z[i[k]] - o.texture_step_m / 2) if step[k] >= o.min_top_step else float('nan')

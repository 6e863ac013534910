# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Verification of a One-line hypothesis.

The region beside the jamb measured along the wall, then the paper's checks.

The wall from the jamb into the door is resampled fronto-parallel (texture.wall_texture) and the
region of the colour just inside the jamb is followed along it until the colour changes for good
(the far jamb: the door's width is measured), the view ends or something stands in front of the
wall (its width is not known: the door is taken assumed_width_m wide, or as wide as seen). The
region then has to pass verify() of the Two-line hypotheses over its seen width (only the wall
beyond the near jamb counts as 'beside' when the far end is not seen), and the paper's One-line
checks: its cross-ratio height (the top edge's row at the jamb and the jamb's foot where the
image shows the floor meet the wall, cross_ratio.py) is a door's and agrees with the height
measured on the wall; the region reaches the floor; its oriented bounding box has a door's
aspect ratio and stands upright.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
from enum import Enum
import math
from typing import Callable

import cv2
from guidance_nodes.doors.cross_ratio import cross_ratio_height
from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.one_line import LEFT
from guidance_nodes.doors.one_line import OneLineHypothesis
from guidance_nodes.doors.options import HypothesisOptions
from guidance_nodes.doors.options import OneLineOptions
from guidance_nodes.doors.options import VerifyOptions
from guidance_nodes.doors.texture import rows_between
from guidance_nodes.doors.texture import wall_texture
from guidance_nodes.doors.texture import WallTexture
from guidance_nodes.doors.verification import Check
from guidance_nodes.doors.verification import verify
from guidance_nodes.doors.vertical_view import VerticalView
from guidance_nodes.doors.wall_check import boundary_offsets
from guidance_nodes.doors.wall_check import column_range
import numpy as np

EDGE, UNSEEN, OCCLUDED, REACH = 'edge', 'unseen', 'occluded', 'reach'   # how the region ends
MIN_SEEN_ROWS = 0.9        # a texture column counts as seen when this share of its body rows is
# the jamb's foot row: the boundary this many columns outside it (median)
FOOT_COLUMNS = 4
# the region's extent is first measured on a texture this many steps coarser
COARSE_STEPS = 2
# a row belongs to the region when its colour is within this many colour_tolerance
ROW_COLOUR_SCALE = 2.0


class OneLineCheck(Enum):
    """The One-line checks beyond verify()'s, in the order verify_one_line runs them."""

    # seen narrower than min_visible_m, measured no door's width, or wider
    REGION_WIDTH = 'region_width'
    # the cross-ratio height is no door's, or disagrees with the wall's
    CROSS_RATIO = 'cross_ratio'
    FLOOR_CONTACT = 'floor_contact'           # the region does not reach the floor
    # its oriented bounding box is not a door's shape, or tilted
    ASPECT = 'aspect'


@dataclass(frozen=True)
class OneLineVerification:
    ok: bool
    reason: str
    check: Check | OneLineCheck | None = None
    width_m: float = float('nan')     # the region's seen width from the jamb
    # EDGE (far jamb seen: width measured), UNSEEN, OCCLUDED or REACH
    end: str = ''
    height_m: float = float('nan')
    kind: str = ''
    score: float = 0.0
    screened: bool = False            # refused on the coarse texture (a quarter of the work)

    @property
    def measured(self) -> bool:
        return self.end == EDGE


def _refused(check, reason: str, **found) -> OneLineVerification:
    return OneLineVerification(False, reason, check=check, **found)


@dataclass(frozen=True)
class JambGeometry:
    """
    What verify_region needs of the jamb besides the texture.

    Its foot's distance, the camera's height, the elevation where the image shows its foot (the
    cross ratio's A), whether the floor just past a region's end stands in front of the wall (an
    occluder, not a jamb) and whether the jamb stands against a corner.
    """

    distance_m: float
    camera_height_m: float
    foot_elevation_rad: float
    occluded_at: Callable[[float], bool] = field(default=lambda _width_m: False)
    # beside the jamb the wall turns: its foot there is not on this wall's line
    corner: bool = False


def verify_one_line(
    view: VerticalView,
    fisheye_bgr: np.ndarray,
    boundary: FloorBoundary,
    hypothesis: OneLineHypothesis,
    *,
    verify_options: VerifyOptions = VerifyOptions(),
    one_line: OneLineOptions = OneLineOptions(),
    hypothesis_options: HypothesisOptions = HypothesisOptions(),
) -> OneLineVerification:
    """Is there a door beside the jamb, on its side? (One-line verification.)."""
    o = one_line
    pair = hypothesis.pair(reach_m(o, hypothesis_options))
    # The region's extent first, on a coarse texture: a hypothesis that ends there costs a quarter.
    coarse = replace(verify_options, texture_step_m=verify_options.texture_step_m * COARSE_STEPS)
    width, end = region_extent(wall_texture(view, fisheye_bgr, pair, options=coarse), coarse, o)
    if width < o.min_visible_m - coarse.texture_step_m or end == REACH:
        return _refused(OneLineCheck.REGION_WIDTH,
                        f'region beside the jamb {width:.2f} m wide ({end})',
                        width_m=width, end=end, screened=True)
    jamb = JambGeometry(distance_m=float(np.hypot(*(hypothesis.foot_xy - view.camera_xy))),
                        camera_height_m=view.camera_height_m,
                        foot_elevation_rad=jamb_foot_elevation(view, boundary, hypothesis),
                        occluded_at=lambda w: _occluded_at(view, boundary, hypothesis, w,
                                                           hypothesis_options),
                        corner=hypothesis.corner)
    return verify_region(wall_texture(view, fisheye_bgr, pair, options=verify_options), jamb,
                         verify_options=verify_options, one_line=o,
                         hypothesis_options=hypothesis_options)


def reach_m(one_line: OneLineOptions, hypothesis_options: HypothesisOptions) -> float:
    """How far along the wall from the jamb the region is looked for (past the widest door)."""
    return max(one_line.reach_m, single_width_m(hypothesis_options) + one_line.end_run_m
               + one_line.inset_m)


def single_width_m(hypothesis_options: HypothesisOptions) -> float:
    """Widest One-line region: a single door (a double door's meeting line is not looked for)."""
    return min(hypothesis_options.width_max_m, hypothesis_options.single_width_max_m)


def verify_region(
    texture: WallTexture,
    jamb: JambGeometry,
    *,
    verify_options: VerifyOptions = VerifyOptions(),
    one_line: OneLineOptions = OneLineOptions(),
    hypothesis_options: HypothesisOptions = HypothesisOptions(),
) -> OneLineVerification:
    """
    Run the One-line checks on the wall's texture.

    s = 0 at the jamb, growing into the door.
    """
    o, h = one_line, hypothesis_options
    width, end = region_extent(texture, verify_options, o)
    end = OCCLUDED if end == EDGE and jamb.occluded_at(width) else end
    found = {'width_m': width, 'end': end}
    too_wide = width > (single_width_m(h) if end == EDGE else o.max_unknown_width_m)
    if width < o.min_visible_m or too_wide or (end == EDGE and width < h.width_min_m):
        # A region that runs on past the widest door (REACH) is wider than one; one whose end is
        # not seen is placed assumed_width_m wide, so it must not be seen much wider than a single
        # door.
        return _refused(OneLineCheck.REGION_WIDTH,
                        f'region beside the jamb {width:.2f} m wide ({end})', **found)
    if end != EDGE:   # only the wall beyond the near jamb is 'beside' the door
        texture = replace(texture, seen=texture.seen & (texture.s_m <= width)[None, :])
    # past a corner the wall's foot is the other wall's: no floor-wall junction on this line
    if jamb.corner:
        foot = rows_between(texture.z_m, 0.0, verify_options.wall_foot_m[1])
        texture = replace(texture, seen=texture.seen & ~(foot[:, None]
                                                         & (texture.s_m < 0)[None, :]))
    v = verify(texture, width, insets_m=(o.inset_m, 0.0 if end != EDGE else o.inset_m),
               options=verify_options)
    found.update(height_m=v.height_m, kind=v.kind)
    if not v.ok:
        return _refused(v.check, v.reason, **found)
    refused = _paper_checks(texture, jamb, width, v.height_m, verify_options, o)
    if refused is not None:
        return _refused(*refused, **found)
    return OneLineVerification(True, '', width_m=width, end=end, height_m=v.height_m, kind=v.kind,
                               score=v.score * o.score_factor)


def _column_colours(texture: WallTexture,
                    verify_options: VerifyOptions) -> tuple[np.ndarray, np.ndarray]:
    """
    Return each texture column's median colour and whether it is seen to above a door's top.

    (S, 3) each texture column's median colour over the door's colour rows, and (S,) whether the
    column is seen from the floor to above a door's top (a door cut by the image circle ends where
    its top is no longer seen).
    """
    o = verify_options
    rows = rows_between(texture.z_m, *o.colour_rows_m)
    full = rows_between(texture.z_m, 0.0, o.door_height_max_m + o.above_rows_m[1])
    return fast_median(texture.lab[rows], axis=0), texture.seen[full].mean(axis=0) >= MIN_SEEN_ROWS


def region_extent(texture: WallTexture, verify_options: VerifyOptions, one_line: OneLineOptions
                  ) -> tuple[float, str]:
    """
    Measure how far the region of the colour just inside the jamb runs along the wall.

    How far from the jamb (s = 0) it runs, and how it ends: EDGE (another colour, seen), UNSEEN
    (out of the fisheye) or REACH.
    """
    s = texture.s_m
    colours, seen = _column_colours(texture, verify_options)
    step = verify_options.texture_step_m
    seed = (s >= one_line.inset_m) & (s <= one_line.inset_m + one_line.seed_m) & seen
    if seed.sum() < 2:
        return 0.0, UNSEEN
    colour = fast_median(colours[seed], axis=0)
    like = seen & (np.linalg.norm(colours - colour, axis=1) <= verify_options.colour_tolerance)
    run = max(1, int(round(one_line.end_run_m / step)))
    start = int(np.argmax(s >= one_line.inset_m))
    # a run of `run` columns that are not the region's colour ends it (np.convolve counts them)
    unlike = np.convolve((~like[start:]).astype(int), np.ones(run, int), 'valid') >= run
    if not unlike.any():
        return float(s[-1]), REACH
    k = start + int(np.argmax(unlike))
    # the region's edge lies between its last column and the first that is not its colour
    return float(s[k]) - step / 2, (UNSEEN if not seen[k:k + run].any() else EDGE)


def _occluded_at(view: VerticalView, boundary: FloorBoundary, hypothesis: OneLineHypothesis,
                 width_m: float,
                 options: HypothesisOptions) -> bool:
    """
    Tell whether the floor boundary just past the region's end stands in front of the wall.

    Then something stands there (a person, a chair): the colour change is no jamb.
    """
    foot, along = hypothesis.foot_xy, hypothesis.along_xy
    cols = column_range(view, foot + (width_m + options.margin_gap_m) * along,
                        foot + (width_m + options.margin_m) * along)
    delta, tol = boundary_offsets(view, boundary, cols, foot, along, options)
    seen = np.isfinite(delta)
    return bool(seen.any() and np.median((delta + tol)[seen]) < 0)


def jamb_foot_elevation(view: VerticalView, boundary: FloorBoundary,
                        hypothesis: OneLineHypothesis) -> float:
    """
    Return the elevation (rad) of the jamb's foot, where the floor meets the wall beside it.

    Where the image shows the floor meeting the wall beside it (the refined boundary's rows just
    outside the jamb); NaN when none is seen.
    """
    c = hypothesis.line.col
    cols = (
        np.arange(c + 2, c + 2 + FOOT_COLUMNS) if hypothesis.side == LEFT
        else np.arange(c - 1 - FOOT_COLUMNS, c - 1))
    cols = cols[(cols >= 0) & (cols < view.spec.width_px)]
    rows = boundary.row[cols]
    rows = rows[np.isfinite(rows)]
    return float(view.elevation_of_row(float(np.median(rows)))) if len(rows) else float('nan')


def _paper_checks(texture: WallTexture, jamb: JambGeometry, width_m: float, height_m: float,
                  verify_options: VerifyOptions, o: OneLineOptions):
    """
    Check the cross-ratio height, the floor contact and the oriented box's aspect ratio.

    None when they pass, else (check, reason).
    """
    # the top edge's elevation at the jamb
    top = math.atan2(height_m - jamb.camera_height_m, jamb.distance_m)
    cr = cross_ratio_height(jamb.foot_elevation_rad, top, jamb.camera_height_m) \
        if math.isfinite(jamb.foot_elevation_rad) else math.nan
    low, high = verify_options.door_height_min_m, verify_options.door_height_max_m
    if not (low - o.cross_ratio_tolerance_m <= cr <= high + o.cross_ratio_tolerance_m) \
            or abs(cr - height_m) > o.cross_ratio_tolerance_m:
        return (
            OneLineCheck.CROSS_RATIO,
            f'cross-ratio height {cr:.2f} m (on the wall {height_m:.2f} m)',)
    mask = region_mask(texture, width_m, height_m, verify_options, o)
    contact = floor_gap_m(texture, mask, o)
    if contact > o.floor_contact_m:
        return OneLineCheck.FLOOR_CONTACT, f'region {contact:.2f} m above the floor'
    aspect, tilt = box_shape(texture, mask)
    if not o.aspect[0] <= aspect <= o.aspect[1] or tilt > o.max_tilt_deg:
        return OneLineCheck.ASPECT, f'oriented box aspect {aspect:.1f}, tilted {tilt:.0f} deg'
    return None


def region_mask(texture: WallTexture, width_m: float, height_m: float,
                verify_options: VerifyOptions,
                o: OneLineOptions) -> np.ndarray:
    """
    (Z, S) bool.

    The region, the largest connected part of the pixels between the jamb's inset and width_m,
    below height_m, near their row's colour there in rows whose colour is near the region's (light
    may change it from the floor up, a kick plate or a sill is another).
    """
    cols = (texture.s_m >= o.inset_m) & (texture.s_m <= width_m)
    rows = texture.z_m <= height_m
    # (Z, 3) each row's colour
    profile = fast_median(texture.lab[:, cols], axis=1)
    colour = fast_median(profile[rows_between(texture.z_m, *verify_options.colour_rows_m)], axis=0)
    door_rows = np.linalg.norm(profile - colour,
                               axis=1) <= ROW_COLOUR_SCALE * verify_options.colour_tolerance
    near = np.linalg.norm(texture.lab - profile[:, None, :],
                          axis=2) <= verify_options.colour_tolerance
    mask = (near & texture.seen & (rows & door_rows)[:, None] & cols[None, :]).astype(np.uint8)
    count, labels, stats, _centroids = cv2.connectedComponentsWithStats(mask, connectivity=4)
    if count <= 1:
        return np.zeros(mask.shape, bool)
    return labels == 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))


def floor_gap_m(texture: WallTexture, mask: np.ndarray, o: OneLineOptions) -> float:
    """
    Return the height above the floor of the region's lowest well-filled row.

    That is the lowest row that holds contact_share of its columns.
    """
    cols = mask.any(axis=0)
    if not cols.any():
        return float('inf')
    full = mask[:, cols].mean(axis=1) >= o.contact_share
    return float(texture.z_m[full].min()) if full.any() else float('inf')


def box_shape(texture: WallTexture, mask: np.ndarray) -> tuple[float, float]:
    """
    Return the shape of the region's oriented bounding box, in metres.

    It is (height / width, tilt from upright in deg).
    """
    z_idx, s_idx = np.nonzero(mask)
    if len(z_idx) < 3:
        return 0.0, 90.0
    points = np.stack([texture.s_m[s_idx], texture.z_m[z_idx]], axis=1).astype(np.float32)
    corners = cv2.boxPoints(cv2.minAreaRect(points))
    sides = [corners[1] - corners[0], corners[2] - corners[1]]
    lengths = [float(np.hypot(*e)) for e in sides]
    upright = int(np.argmax([abs(float(e[1])) / max(length, 1e-9) for e,
                             length in zip(sides, lengths)]))
    e = sides[upright]
    tilt = math.degrees(math.atan2(abs(float(e[0])), abs(float(e[1]))))
    return lengths[upright] / max(lengths[1 - upright], 1e-6), tilt


__all__ = ['EDGE', 'JambGeometry', 'OCCLUDED', 'OneLineCheck', 'OneLineVerification', 'REACH',
           'UNSEEN', 'box_shape',
           'floor_gap_m', 'jamb_foot_elevation', 'reach_m', 'region_extent', 'region_mask',
           'verify_one_line',
           'verify_region']

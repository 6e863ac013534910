# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step: where colour cannot tell floor from wall, a marker watershed on the image's edges decides.

Where floor and walls have the same colour (grey tiles, white paint), colour cannot tell them
apart, but the edge where they meet can: flooding the image's gradient from both sides puts the
border on the strongest edge between the floor (the depth seed, the near grown floor, and far
markers) and what lies above the horizon or is a seen obstacle.
"""
from __future__ import annotations

import cv2
from guidance_nodes.floor_expansion.far_markers import far_markers
from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.frame_context import Sides
from guidance_nodes.floor_expansion.superpixels import touching
from guidance_nodes.floor_expansion.working_grid import within_m
import numpy as np

# Marker labels of the flood.
FLOOR_MARKER, NOT_FLOOR_MARKER, OUTSIDE_MARKER = 1, 2, 3


def _blurred(small: np.ndarray, blur_px: int) -> np.ndarray:
    """Smooth the working image for edges: thin grout lines must not beat the wall's edge."""
    if blur_px <= 0:
        return small
    k = 2 * blur_px + 1
    return cv2.GaussianBlur(small, (k, k), 0)


def marker_watershed(small: np.ndarray, seeds: np.ndarray, horizon: np.ndarray,
                     obstacles: np.ndarray,
                     valid: np.ndarray, blur_px: int) -> np.ndarray:
    """
    Return the pixels a marker-based watershed gives to the seed.

    The seed competes with what is surely not floor (above the horizon inside the image circle,
    seen obstacles). All arrays cover the same box.
    """
    markers = np.zeros(seeds.shape, np.int32)
    kernel = np.ones((3, 3), np.uint8)
    # Above the horizon inside the image circle (outside it there is nothing to flood from:
    # the circle's rim would otherwise eat the floor along it).
    sure_not = (valid & ~horizon) | obstacles
    markers[cv2.erode(sure_not.view(np.uint8), kernel).astype(bool)] = NOT_FLOOR_MARKER
    markers[~valid] = OUTSIDE_MARKER   # a basin of its own, which decides nothing
    markers[cv2.erode(seeds.view(np.uint8), kernel).astype(bool)] = FLOOR_MARKER
    # Only the unmarked pixels are flooded: cut the image to their box (with a margin for the
    # blur and the gradient), which gives the same basins for much less work.
    free = markers == 0
    rows, cols = np.flatnonzero(free.any(axis=1)), np.flatnonzero(free.any(axis=0))
    basin = markers != NOT_FLOOR_MARKER
    if len(rows) == 0:
        return basin
    margin = 2 * max(blur_px, 0) + 2
    h, w = free.shape
    r0, r1 = max(rows[0] - margin, 0), min(rows[-1] + margin + 1, h)
    c0, c1 = max(cols[0] - margin, 0), min(cols[-1] + margin + 1, w)
    crop = np.ascontiguousarray(_blurred(small[r0:r1, c0:c1], blur_px))
    basin[r0:r1, c0:c1] = cv2.watershed(crop, markers[r0:r1, c0:c1].copy()) != NOT_FLOOR_MARKER
    return basin


def _flood(context: FrameContext, floor_markers: np.ndarray) -> np.ndarray:
    """Run the watershed over the whole working image from floor_markers."""
    c = context
    return marker_watershed(c.superpixels.small, floor_markers, c.horizon, c.evidence.seen,
                            c.grid.valid,
                            c.options.watershed.blur_px)


def claimed_markers(context: FrameContext) -> np.ndarray:
    """
    Pixel markers of floor from the superpixel flood.

    The superpixels the floor's side reached by a clearly smaller largest step than the other side
    (flood.marker_margin), but for those that touch the other side's, whose pixels the edge
    decides. Where the two sides are nearly tied (floor and wall alike in the same light), the
    pixel flood decides as it did without them.
    """
    c = context
    sp, claims = c.superpixels, c.claims
    if claims is None:
        return np.zeros(sp.labels.shape, bool)
    sure = claims.floor & (claims.margin() >= c.options.flood.marker_margin)
    meeting = touching(claims.not_floor, sp.starts, sp.neighbours)
    return (sure & ~meeting)[sp.labels]


def _box_flood(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Run the watershed over the far-ahead box only, from the grown floor in it."""
    c, box = context, context.far_box
    side = np.zeros(mask.shape, bool)
    side[box] = marker_watershed(c.superpixels.small[box], mask[box], c.horizon[box],
                                 c.evidence.seen[box],
                                 c.grid.valid[box], c.options.watershed.blur_px)
    return side


def floor_sides(mask: np.ndarray, context: FrameContext) -> Sides:
    """
    Return the watershed's verdict over the grown floor (mask).

    Which ambiguous pixels are the floor's, and the floor's side far ahead (border completion and
    far pockets keep to it).
    """
    c, o = context, context.options
    unsure = c.colour.contrast < o.watershed.contrast
    ambiguous = unsure[c.superpixels.labels]
    # what may join
    taken = c.floor if c.claims is None else c.floor | np.isfinite(c.claims.floor_step)
    decides = bool(np.any(unsure & taken))
    if decides:
        # The superpixel flood's verdict marks both sides up to where they meet: a pixel flood from
        # the seed alone, far from the rim, loses the floor there to walls that look alike.
        flood = claimed_markers(c) | c.evidence.seeds
        if o.watershed.near_m > 0:
            # The depth seed alone loses near floor behind a sunlit patch's strong edge to a weak
            # floor-wall edge: the near grown floor floods as floor too.
            flood = flood | (mask & within_m(c.cos_n, c.plane.offset, o.watershed.near_m))
        basin = _flood(c, flood)
        if o.far_markers.enabled and c.far_ahead is not None:
            # Floor far ahead that the flood lost (beyond a lamp's bright band across the floor,
            # whose two edges are stronger than a door's weak foot): flood again, from it too
            # (markers in what was lost only, so no floor already won spreads).
            far = far_markers(mask, basin, c)
            if np.any(far):
                basin = _flood(c, flood | far)
    else:
        # No floor superpixel is ambiguous: nothing for the edge to decide (the border band
        # keeps to unambiguous colours anyway).
        basin = np.ones(ambiguous.shape, bool)
    far_side = None
    if c.far_ahead is not None:
        # Without a flood over the whole image, one over the far-ahead box, from the grown floor.
        side = basin if decides else _box_flood(mask, c)
        far_side = side & c.far_ahead
    return Sides(ambiguous=ambiguous, basin=basin, far_side=far_side)


def keep_floor_side(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: ambiguous floor pixels stay only on the floor's side of the watershed."""
    sides = context.sides
    return mask & (~sides.ambiguous | sides.basin)


__all__ = ['floor_sides', 'keep_floor_side', 'marker_watershed']

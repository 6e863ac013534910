# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step: the superpixels the floor's side of the superpixel flood claims join the floor.

The flood (superpixel_flood) starts the floor's side from the seed and from grown floor that
looks unlike the walls (flood.marker_contrast); what it claims beyond the grown floor is floor
that changed gradually from it (toward the rim, into a shadow). Its pixels join where floor may
be (below the horizon, no obstacle, not the wearer); the watershed then draws the border inside
the superpixels where the floor's side meets the other (watershed.py: the claims are its markers).
"""
from __future__ import annotations

import cv2
from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.superpixel_flood import Claims
from guidance_nodes.floor_expansion.superpixel_flood import superpixel_claims
import numpy as np

CHROMA_BLUR_PX = 5


def flood_claims(context: FrameContext) -> Claims:
    """Return the superpixel flood of a frame, after region growing (context.floor)."""
    c, o = context, context.options
    sure_floor = c.floor & (c.colour.contrast >= o.flood.marker_contrast)
    surely_not = (c.grid.valid & ~c.horizon) | c.not_floor
    return superpixel_claims(c.superpixels, start=c.colour.start, sure_floor=sure_floor,
                             grown=c.floor,
                             surely_not=surely_not, allowed=c.allowed, options=o.flood)


def _nearest_reference_chroma(context: FrameContext) -> tuple[np.ndarray, np.ndarray]:
    """
    Return each superpixel's chromaticity distance to the nearest seed superpixel's.

    (L,) L1 distance of each superpixel's chromaticity to the nearest seed superpixel's, and (L, 3)
    that one.
    """
    sp = context.superpixels
    references = sp.chroma[context.colour.is_seed]
    distance = np.abs(sp.chroma[:, None, :] - references[None, :, :]).sum(axis=2)
    nearest = distance.argmin(axis=1)
    return distance[np.arange(sp.count), nearest], references[nearest]


def reached_floor(context: FrameContext) -> np.ndarray:
    """
    Find the superpixels the floor's side reaches keeping a reference's chromaticity.

    (L,) superpixels the floor's side reaches by gradual steps that keep a reference's
    chromaticity.
    """
    c = context
    return np.isfinite(c.claims.floor_step) & (
        _nearest_reference_chroma(c)[0] <= c.options.flood.chroma_max
    )


def join_claimed(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """
    Step.

    The mask with the pixels of the superpixels the floor's side reached, where floor may be, on
    the watershed's floor side, and of their reference's chromaticity: a reached superpixel where
    the floor meets a wall or a thing holds some of that, of another colour or across the edge.
    """
    c = context
    sp = c.superpixels
    distance, chroma = _nearest_reference_chroma(c)
    reached = np.isfinite(c.claims.floor_step) & (distance <= c.options.flood.chroma_max)
    # One that looks like the walls (unsure) joins wherever the floor reaches it, and the
    # watershed's edge decides its pixels (for a grown one: those its colour test refused, dimmed
    # toward the rim); one that looks like the seed more than like the walls, and was not grown,
    # joins only where the floor reaches it by a smaller step than the other side (no watershed
    # looks at it); a grown one keeps its own test.
    unsure = c.colour.contrast < c.options.watershed.contrast
    reached &= unsure | (c.claims.floor & ~c.floor)
    joined = reached[sp.labels] & c.below & ~mask
    if c.sides is not None:
        joined &= c.sides.basin
    rows, cols = np.nonzero(joined)
    # A dark pixel's chromaticity is mostly noise: that of its 5 x 5 neighbourhood is tested.
    pixels = cv2.blur(sp.small, (CHROMA_BLUR_PX, CHROMA_BLUR_PX))[rows, cols].astype(np.float32)
    pixel_chroma = pixels / np.maximum(pixels.sum(axis=1, keepdims=True), 1.0)
    near = np.abs(pixel_chroma
                  - chroma[sp.labels[rows, cols]]).sum(axis=1) <= c.options.flood.pixel_chroma_max
    out = mask.copy()
    out[rows[near], cols[near]] = True
    return out


__all__ = ['flood_claims', 'join_claimed']

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step: refused superpixels on the floor's border far ahead give their floor-coloured pixels.

Far ahead a superpixel spans floor and wall (the floor is a thin sliver near the horizon) and is
refused whole; the watershed draws that border to the pixel, so their floor-coloured pixels on
its floor side join. Far ahead only: near and to the side, a whole refused superpixel is mostly
something else (a kerb, the floor behind the wearer).
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.expansion_options import BorderCompletionOptions
from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.superpixels import Superpixels
from guidance_nodes.floor_expansion.superpixels import touching
import numpy as np


def complete_border(sp: Superpixels, floor: np.ndarray, candidate: np.ndarray,
                    pixel_ok: np.ndarray,
                    options: BorderCompletionOptions) -> np.ndarray:
    """
    Pixels (pixel_ok) of candidate superpixels on the floor's border, ring after ring.

    A ring superpixel mostly taken (pass_share) lets the next ring be completed too.
    """
    out = np.zeros(pixel_ok.shape, bool)
    reached = floor.copy()
    for _ in range(max(options.rings, 1)):
        ring = touching(reached, sp.starts, sp.neighbours) & candidate & ~reached
        add = ring[sp.labels] & pixel_ok
        out |= add
        passed = ring & (sp.share(add) >= options.pass_share)
        if not np.any(passed):
            break
        reached |= passed
    return out


def complete_far_border(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: floor-coloured pixels of refused border superpixels far ahead, on the floor side."""
    c, o = context, context.options.border_completion
    far_side = c.sides.far_side
    if far_side is None:   # no far-ahead region in view
        return mask
    candidate = c.allowed & (c.colour.similarity >= o.similarity_min)
    return mask | complete_border(c.superpixels, c.floor, candidate, c.colour.colour_strict
                                  & c.below & far_side, o)


__all__ = ['complete_border', 'complete_far_border']

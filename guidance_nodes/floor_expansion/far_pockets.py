# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step: a lamp's bright band across the floor far ahead joins the floor.

A pocket of the floor's chromaticity (the pockets limits), brighter, between the near floor and
the floor beyond it, on the watershed's floor side far ahead.
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.pockets import colour_pockets
import numpy as np


def fill_far_pockets(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: the floor with the pockets of its colour far ahead filled."""
    c, o = context, context.options
    far_side = c.sides.far_side
    if far_side is None:   # no far-ahead region in view
        return mask
    box = c.far_box
    fillable = (c.below & ~c.not_floor)[box] & far_side[box]
    out = mask.copy()
    out[box] |= colour_pockets(mask[box], fillable, c.evidence.hidden[box],
                               c.superpixels.small[box], o.pockets,
                               max_px=o.pockets.max_fraction * c.cos_n.size,
                               open_share=o.far_pockets.open_share)
    return out


__all__ = ['fill_far_pockets']

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step: the wearer's shadow (or a lamp's highlight) near the feet joins the floor.

A pocket of the floor's chromaticity, darker or brighter, enclosed by floor and the wearer,
within shadow_pockets.near_m of the camera's foot and ahead of the wearer's back.
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.pockets import colour_pockets
from guidance_nodes.floor_expansion.working_grid import floor_axes
from guidance_nodes.floor_expansion.working_grid import mask_box
from guidance_nodes.floor_expansion.working_grid import within_m
import numpy as np


def fill_shadow_pockets(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: the floor with the pockets of its colour near the wearer filled."""
    c, o = context, context.options
    near = within_m(c.cos_n, c.plane.offset, o.shadow_pockets.near_m)
    box = mask_box(near)
    if box is None:
        return mask
    # Ahead of the wearer's back (the floor behind is the wearer's or hidden by them).
    ahead = floor_axes(c.grid, c.plane, box)[0] * np.float32(c.plane.offset) \
        > o.not_floor.body_offset_m * c.cos_n[box]
    fillable = (c.below & ~c.not_floor & near)[box] & ahead
    out = mask.copy()
    out[box] |= colour_pockets(mask[box], fillable, c.evidence.hidden[box],
                               c.superpixels.small[box], o.pockets,
                               max_px=o.pockets.max_fraction * c.cos_n.size,
                               open_share=o.shadow_pockets.open_share)
    return out


__all__ = ['fill_shadow_pockets']

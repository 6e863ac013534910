# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Markers of floor for the watershed's second flood.

Grown floor far ahead that the first flood lost.

A lamp's bright band across a corridor's floor hands the floor beyond it (flooded from a door's
weak foot) to the walls; grown floor far ahead that tells the seed from what lies above the
horizon, about as bright as the seed, floods again as floor.
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.working_grid import within_m
import numpy as np


def far_markers(mask: np.ndarray, basin: np.ndarray, context: FrameContext) -> np.ndarray:
    """
    Markers of floor.

    The grown floor (mask) of superpixels far ahead up to far_markers.max_m, unlike what lies above
    the horizon (far_markers.contrast), about as bright as the seed, that the first flood (basin)
    mostly lost.
    """
    c, o = context, context.options.far_markers
    sp, box = c.superpixels, c.far_box
    out = np.zeros(mask.shape, bool)
    lo, hi = o.value_ratio
    seed_value = c.colour.seed_median
    sure = c.floor & (c.colour.contrast >= o.contrast) & (sp.value >= lo * seed_value) \
        & (sp.value <= hi * seed_value)
    if not np.any(sure):
        return out
    labels, grown = sp.labels[box], mask[box]
    region = c.far_ahead[box] & within_m(c.cos_n[box], c.plane.offset, o.max_m)
    # Whole superpixels only: one reaching past the region may hold the wall's foot.
    sure &= np.bincount(labels[region], minlength=sp.count) >= o.share * sp.area
    # ... and mostly lost: the rest of the floor keeps the first flood's borders.
    sure &= np.bincount(labels[grown & ~basin[box]], minlength=sp.count) >= o.lost_share * sp.area
    out[box] = sure[labels] & grown
    return out


__all__ = ['far_markers']

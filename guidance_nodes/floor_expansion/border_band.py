# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step.

A thin band of floor-coloured pixels along the floor's border joins it (superpixel borders).
"""
from __future__ import annotations

import cv2
from guidance_nodes.floor_expansion.frame_context import FrameContext
import numpy as np


def border_band(mask: np.ndarray, colour_ok: np.ndarray, band_px: int) -> np.ndarray:
    """Pixels within band_px of mask whose colour a reference holds (superpixel borders)."""
    k = np.ones((2 * band_px + 1, 2 * band_px + 1), np.uint8)
    return cv2.dilate(mask.view(np.uint8), k).astype(bool) & colour_ok


def join_border_band(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: floor-coloured pixels (strictly) next to the floor, where floor may be."""
    c = context
    band_ok = c.colour.colour_strict & c.below & ~c.not_floor
    if c.sides is not None:
        # Only next to colours that tell floor from wall, and on the watershed's floor side.
        band_ok &= c.sides.basin & ~c.sides.ambiguous
    return mask | border_band(mask, band_ok, c.options.border_band.band_px)


__all__ = ['border_band', 'join_border_band']

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Step: refused pockets wholly inside the floor, free of obstacles, join it (off by default)."""
from __future__ import annotations

import cv2
from guidance_nodes.floor_expansion.frame_context import FrameContext
import numpy as np


def enclosed_holes(mask: np.ndarray, fillable: np.ndarray, *, max_fraction: float) -> np.ndarray:
    """
    Pockets of not-mask wholly surrounded by mask, every pixel fillable, each small enough.

    A pocket that touches the image's edge, holds a pixel that may not be floor (above the
    horizon, outside the circle, an obstacle, the wearer) or is larger than max_fraction of the
    image stays out: only refused patches inside the floor (a shadow, a sunlit tile) join.
    """
    if not np.any(mask):
        return np.zeros(mask.shape, bool)
    n, comp = cv2.connectedComponents((~mask).view(np.uint8), connectivity=4)
    bad = np.zeros(n, bool)
    bad[comp[~fillable & ~mask]] = True
    for edge in (comp[0], comp[-1], comp[:, 0], comp[:, -1]):
        bad[edge] = True
    bad |= np.bincount(comp.ravel(), minlength=n) > max_fraction * mask.size
    bad[comp[mask]] = True   # the label of mask pixels themselves
    return ~bad[comp]


def fill_holes(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: the floor with its enclosed holes filled where floor may be."""
    c = context
    return mask | enclosed_holes(mask, c.below & ~c.not_floor,
                                 max_fraction=c.options.holes.max_fraction)


__all__ = ['enclosed_holes', 'fill_holes']

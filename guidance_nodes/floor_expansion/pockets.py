# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Pockets of the floor's chromaticity at another brightness, (nearly) enclosed by floor.

Shadow and far pockets are these, near the wearer and far ahead.
"""
from __future__ import annotations

import cv2
from guidance_nodes.floor_expansion.expansion_options import PocketOptions
import numpy as np


def _boundary_counts(comp: np.ndarray, n: int, open_: np.ndarray,
                     closed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """
    Count per component its pixels touching open_ pixels or the image edge, and closed ones.

    Pixels touch by 4-neighbours.
    """
    cross = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    inside = comp > 0
    touch_open = cv2.dilate(open_.view(np.uint8), cross, borderType=cv2.BORDER_CONSTANT,
                            borderValue=1).view(bool)
    touch_closed = cv2.dilate(closed.view(np.uint8), cross, borderType=cv2.BORDER_CONSTANT,
                              borderValue=0).view(bool)
    return (np.bincount(comp[touch_open & inside], minlength=n),
            np.bincount(comp[touch_closed & inside], minlength=n))


def colour_pockets(mask: np.ndarray, fillable: np.ndarray, hidden: np.ndarray | None,
                   small: np.ndarray,
                   options: PocketOptions, *, max_px: float, open_share: float) -> np.ndarray:
    """
    Find pockets of fillable pixels the mask and the wearer enclose, of the floor's chromaticity.

    Pockets (up to max_px pixels each) of not-mask fillable pixels (nearly: at most open_share of
    their border open) enclosed by mask and hidden pixels (the wearer), of
    the floor's chromaticity at another brightness: the wearer's own shadow, a highlight on the
    floor. The caller keeps fillable to the region it fills (beyond it a pocket is open) and passes
    the box of it; the floor's colour is that of the mask in it.
    """
    out = np.zeros(mask.shape, bool)
    closed = mask if hidden is None else mask | hidden
    fill = fillable & ~mask
    if not np.any(mask) or not np.any(fill):
        return out
    n, comp = cv2.connectedComponents(fill.view(np.uint8), connectivity=4)
    open_px, closed_px = _boundary_counts(comp, n, ~fill & ~closed, closed)
    size = np.bincount(comp.ravel(), minlength=n)
    keep = (open_px <= open_share * (open_px + closed_px)) & (size <= max_px)
    keep[0] = False   # the mask and what may not be floor
    if not np.any(keep):
        return out
    # Chromaticity and brightness of mean colours (b, g, r over their sum).
    ref_bgr = np.array(cv2.mean(small, mask=mask.view(np.uint8))[:3])
    sel = keep[comp]
    labels = comp[sel]
    bgr_sel = small[sel]
    sums = np.stack([np.bincount(labels, weights=bgr_sel[:, k], minlength=n) for k in range(3)],
                    axis=1)
    total = np.maximum(sums.sum(axis=1), 1.0)
    chroma = sums / total[:, None]
    ref_chroma = ref_bgr / max(ref_bgr.sum(), 1.0)
    ratio = total / np.maximum(np.bincount(labels, minlength=n), 1) / max(ref_bgr.sum(), 1.0)
    lo, hi = options.value_ratio
    keep &= (
        (np.abs(chroma - ref_chroma).sum(axis=1) <= options.chroma_max) & (ratio >= lo)
        & (ratio <= hi))
    return keep[comp]


__all__ = ['colour_pockets']

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Colour bins of pixels and the histograms of superpixels.

Hue-Saturation, brightness for greyish pixels.
"""
from __future__ import annotations

import functools

import cv2
from guidance_nodes.floor_expansion.expansion_options import ColourOptions
import numpy as np

# Bins are stored in uint8 images (and looked up with cv2.LUT): at most this many.
MAX_COLOUR_BINS = 256
# The HSV hue of an 8-bit OpenCV image runs 0..179.
HUE_LEVELS = 180
# A 3x3 majority vote keeps a pixel when 5 of its 9 pixels agree.
MAJORITY_OF_9 = 5


@functools.lru_cache(maxsize=4)
def _bin_tables(options: ColourOptions) -> dict[str, np.ndarray]:
    """
    Per 8-bit level, uint8 lookup tables for cv2.LUT over one HSV channel each.

    hue / sat: the chromatic bin's parts (hue bin * saturation_bins, saturation bin); grey (of
    the saturation) and dark (of the value): 255 where a pixel is too grey or dark for a hue;
    value: the first achromatic bin of the brightness level; tint (of the hue) and tinted (of
    the saturation, 255 where it is enough): the coarse tint added to it.
    """
    o = options
    level = np.arange(256)
    on = o.achromatic_value_bins > 0
    tints = o.achromatic_tint_bins
    table = {
        'hue': np.minimum(level * o.hue_bins // HUE_LEVELS, o.hue_bins - 1) * o.saturation_bins,
        'sat': level * o.saturation_bins // 256,
        'grey': ((level < o.achromatic_saturation_max) & on) * 255,
        'dark': ((level < o.achromatic_value_min) & on) * 255,
        'value': o.hue_bins * o.saturation_bins + (level * max(o.achromatic_value_bins, 1) // 256)
        * (1 + tints),
        'tint': (1 + np.minimum(level * tints // HUE_LEVELS, max(tints - 1, 0))) * (tints > 0),
        'tinted': ((level >= o.achromatic_tint_saturation_min) & (tints > 0)) * 255}
    return {k: v.astype(np.uint8) for k, v in table.items()}


def n_colour_bins(options: ColourOptions) -> int:
    """
    Count the colour bins: hue-saturation ones, then brightness levels of (1 + tint) bins each.

    There are achromatic_value_bins brightness levels.
    """
    o = options
    return o.hue_bins * o.saturation_bins + o.achromatic_value_bins * (1 + o.achromatic_tint_bins)


def colour_bins(hsv: np.ndarray, options: ColourOptions) -> tuple[np.ndarray, int]:
    """
    Histogram bin (H, W) uint8 of every pixel, and the number of bins (at most 256).

    The paper's Hue-Saturation bins, for pixels whose hue means something; pixels with too
    little saturation or light for a stable hue (grey floors, shadows) go into brightness bins
    instead of scattering over random hues; those of them with some saturation keep a coarse
    tint (a bluish grey floor is not a beige wall of the same brightness).
    """
    o = options
    n_bins = n_colour_bins(o)
    if n_bins > MAX_COLOUR_BINS:
        raise ValueError(f'{n_bins} colour bins do not fit in 8 bits')
    t = _bin_tables(o)
    h, sat, v = cv2.split(hsv)
    index = cv2.add(cv2.LUT(h, t['hue']), cv2.LUT(sat, t['sat']))
    if o.achromatic_value_bins > 0:
        dark = cv2.LUT(v, t['dark'])
        value = cv2.LUT(v, t['value'])
        if o.achromatic_tint_bins > 0:
            keeps_tint = cv2.bitwise_and(cv2.LUT(sat, t['tinted']), cv2.bitwise_not(dark))
            value = cv2.add(value, cv2.bitwise_and(cv2.LUT(h, t['tint']), keeps_tint))
        cv2.copyTo(value, cv2.bitwise_or(cv2.LUT(sat, t['grey']), dark), index)
    return index, n_bins


def label_histograms(bins: np.ndarray, labels: np.ndarray, n_labels: int,
                     n_bins: int) -> np.ndarray:
    """Normalised histograms (L, n_bins) float32 of the pixels of every label, all at once."""
    flat = labels.astype(np.int64).ravel() * n_bins + bins.ravel()
    hist = np.bincount(flat, minlength=n_labels * n_bins).reshape(n_labels,
                                                                  n_bins).astype(np.float32)
    hist /= np.maximum(hist.sum(axis=1, keepdims=True), 1.0)
    return hist


def similarities(roots_a: np.ndarray, roots_b: np.ndarray) -> np.ndarray:
    """
    Bhattacharyya coefficients (A, B) between rows of square-rooted histograms.

    A matrix product with the second operand contiguous: the nodes run with one BLAS thread,
    where it takes a tenth of an einsum's time (a threaded gemm on busy cores may not).
    """
    return roots_a @ np.ascontiguousarray(roots_b.T)


def _spread(block: np.ndarray, w: float, axis: int) -> np.ndarray:
    """
    Spread w of every bin to each neighbour along axis.

    No wrap: the end bins keep what would spill.
    """
    out = (1 - 2 * w) * block
    lead = (slice(None),) * axis
    out[lead + (slice(1, None),)] += w * block[lead + (slice(None, -1),)]
    out[lead + (slice(None, -1),)] += w * block[lead + (slice(1, None),)]
    out[lead + (0,)] += w * block[lead + (0,)]
    out[lead + (-1,)] += w * block[lead + (-1,)]
    return out


def smooth_histograms(hist: np.ndarray, options: ColourOptions) -> np.ndarray:
    """
    Return histograms (L, n_bins) with part of each bin's count spread to its neighbours.

    bin_smoothing of each bin's count goes to each neighbouring bin.

    Neighbours along hue (circular), saturation and achromatic brightness: a shadow or a lamp
    shifts a floor's colour by a bin or so, which a plain Bhattacharyya coefficient punishes as
    much as a wholly different colour.
    """
    w = options.bin_smoothing
    if w <= 0:
        return hist
    o = options
    n_chroma = o.hue_bins * o.saturation_bins
    chroma = hist[:, :n_chroma].reshape(-1, o.hue_bins, o.saturation_bins)
    out_c = (1 - 2 * w) * chroma + w * (np.roll(chroma, 1, axis=1) + np.roll(chroma, -1, axis=1))
    out_c = _spread(out_c, w, axis=2)
    grey = hist[:, n_chroma:].reshape(len(hist), max(o.achromatic_value_bins, 1), -1)
    out_g = _spread(grey, w, axis=1) if o.achromatic_value_bins > 0 else (1 - 2 * w) * grey
    out_g = out_g.reshape(len(hist), -1)
    return np.concatenate([out_c.reshape(len(hist), -1), out_g], axis=1).astype(np.float32)


def per_bin(bins: np.ndarray, flags: np.ndarray) -> np.ndarray:
    """Look up flags (n_bins,) bool for every pixel's colour bin (uint8 bins: one cv2.LUT)."""
    table = np.zeros(MAX_COLOUR_BINS, np.uint8)
    table[:len(flags)] = flags
    return cv2.LUT(bins, table).view(bool)


def majority(mask: np.ndarray) -> np.ndarray:
    """Take a 3x3 majority vote: isolated pixels of a rare colour (noise) do not punch holes."""
    return cv2.blur(mask.view(np.uint8), (3,
                                          3)) * 9 >= MAJORITY_OF_9 if mask.dtype == bool else mask


__all__ = ['colour_bins', 'label_histograms', 'majority', 'n_colour_bins', 'per_bin',
           'similarities',
           'smooth_histograms']

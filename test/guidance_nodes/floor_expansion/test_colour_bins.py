# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Colour bins of pixels and smoothed histograms.

A pixel's bin: H-S, brightness and a coarse tint for greyish ones.
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.colour_bins import colour_bins
from guidance_nodes.floor_expansion.colour_bins import n_colour_bins
from guidance_nodes.floor_expansion.colour_bins import smooth_histograms
from guidance_nodes.floor_expansion.expansion_options import ColourOptions
import numpy as np


def _hsv_pixels(*hsv: tuple[int, int, int]) -> np.ndarray:
    return np.array(hsv, np.uint8).reshape(1, -1, 3)


def test_colour_bins_keep_hue_saturation_and_a_coarse_tint_for_greyish_pixels():
    o = ColourOptions(hue_bins=16, saturation_bins=8, achromatic_value_bins=8,
                      achromatic_tint_bins=4,
                      achromatic_saturation_max=40, achromatic_tint_saturation_min=16,
                      achromatic_value_min=40)
    bins, n = colour_bins(_hsv_pixels((100, 200, 200), (100, 30, 120), (20, 30, 120), (20, 5, 120),
                                      (100, 5, 120), (100, 200, 20), (100, 30, 200)), o)
    b = bins.ravel().tolist()
    assert n == n_colour_bins(o) == 128 + 8 * 5
    assert b[0] == (100 * 16 // 180) * 8 + 200 * 8 // 256          # chromatic: hue-saturation bin
    assert all(x >= 128 for x in b[1:])                              # the others are achromatic
    # bluish and beige greys differ
    assert b[1] != b[2]
    # plain greys: brightness alone
    assert b[3] == b[4] == 128 + (120 * 8 // 256) * 5
    assert b[5] == 128                                               # too dark for a tint or a hue
    assert b[6] != b[1] and (b[6] - 128) % 5 == (b[1] - 128) % 5     # same tint, brighter
    plain, n_plain = colour_bins(_hsv_pixels((100, 30, 120), (20, 30, 120)),
                                 ColourOptions(achromatic_tint_bins=0))
    # without tints, as the paper's H-S + grey
    assert n_plain == 136 and plain[0, 0] == plain[0, 1]


def test_smoothed_histograms_keep_their_mass_and_forgive_a_one_bin_shift():
    o = ColourOptions(bin_smoothing=0.2)
    n = n_colour_bins(o)
    hist = np.zeros((3, n), np.float32)
    hist[0, 128 + 3 * 5] = 1.0                 # a grey of brightness level 3
    hist[1, 128 + 4 * 5] = 1.0                 # a shade brighter
    hist[2, 5 * 8 + 3] = 1.0                   # a colour
    smooth = smooth_histograms(hist, o)
    assert np.allclose(smooth.sum(axis=1), 1.0) and np.all(smooth >= 0)
    bhatta = np.sqrt(smooth) @ np.sqrt(smooth).T
    # the shade is near; the colour is not
    assert 0.3 < bhatta[0, 1] < 0.9 and bhatta[0, 2] < 1e-6
    assert np.array_equal(smooth_histograms(hist, ColourOptions(bin_smoothing=0.0)), hist)

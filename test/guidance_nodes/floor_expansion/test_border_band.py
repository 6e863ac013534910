# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The band of floor-coloured pixels along the floor's border."""
from __future__ import annotations

from guidance_nodes.floor_expansion.border_band import border_band
import numpy as np


def test_border_band_adds_only_floor_coloured_pixels_next_to_the_floor():
    mask = np.zeros((40, 40), bool)
    mask[10:30, 10:20] = True
    colour_ok = np.zeros_like(mask)
    colour_ok[:, 20:] = True        # right of the floor: floor-coloured
    band = border_band(mask, colour_ok, 2)
    assert band[10:30, 20:22].all() and not band[:, 22:].any()
    assert not band[:, :10].any()   # left of it: another colour

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Pockets of the floor's colour at another brightness (the shadow and far pockets steps)."""
from __future__ import annotations

from guidance_nodes.floor_expansion.expansion_options import PocketOptions
from guidance_nodes.floor_expansion.expansion_options import ShadowPocketOptions
from guidance_nodes.floor_expansion.pockets import colour_pockets
import numpy as np


def test_shadow_pockets_fill_a_darker_pocket_of_the_floor_colour_enclosed_by_floor_and_wearer():
    h, w = 60, 80
    small = np.full((h, w, 3), (90, 120, 160), np.uint8)          # a beige floor
    mask = np.ones((h, w), bool)
    hidden = np.zeros((h, w), bool)
    hidden[50:, 30:50] = True                                      # the wearer, at the bottom
    mask[hidden] = False
    shadow = np.zeros((h, w), bool)
    shadow[35:50, 32:48] = True                                    # touching the wearer
    small[shadow] = (63, 84, 112)                                  # 0.7 of the floor's brightness
    box = np.zeros((h, w), bool)
    box[10:20, 10:20] = True
    # a bluish object: another colour
    small[box] = (160, 120, 90)
    wall = np.zeros((h, w), bool)
    wall[:8, 55:70] = True
    # floor-coloured, but open to the top
    small[wall] = (63, 84, 112)
    mask &= ~(shadow | box | wall)
    fillable = ~hidden
    options, open_share = PocketOptions(), ShadowPocketOptions().open_share
    filled = colour_pockets(mask, fillable, hidden, small, options, max_px=h * w,
                            open_share=open_share)
    assert filled[shadow].all()
    assert not filled[box].any() and not filled[wall].any() and not filled[mask].any()
    assert not colour_pockets(mask, fillable, hidden, small, options, max_px=100,
                              open_share=open_share).any()
    # the near floor ends above the wearer
    open_bottom = fillable & ~(np.arange(h)[:, None] >= 45)
    assert not colour_pockets(mask, open_bottom, None, small, options, max_px=h * w,
                              open_share=open_share)[shadow].any()
    # A pocket half open joins only when that much of its border may be open (far pockets: 0.4).
    assert colour_pockets(mask, open_bottom, None, small, options, max_px=h * w,
                          open_share=1.0)[shadow & open_bottom].all()
    inputs = (mask.copy(), small.copy())
    colour_pockets(mask, fillable, hidden, small, options, max_px=h * w, open_share=open_share)
    assert np.array_equal(inputs[0], mask) and np.array_equal(inputs[1], small)

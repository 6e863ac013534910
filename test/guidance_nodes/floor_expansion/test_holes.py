# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Enclosed holes of the floor (the holes step, off by default)."""
from __future__ import annotations

from guidance_nodes.floor_expansion.holes import enclosed_holes
import numpy as np


def test_enclosed_holes_fill_only_free_pockets_inside_the_floor():
    mask = np.zeros((60, 80), bool)
    mask[10:50, 10:70] = True
    mask[20:25, 20:25] = False      # a free pocket: joins
    mask[20:25, 40:45] = False      # a pocket with an obstacle pixel: stays out
    mask[40:50, 60:70] = False      # a notch open to the outside: stays out
    mask[30:45, 15:35] = False      # a pocket larger than allowed: stays out
    fillable = np.ones_like(mask)
    fillable[22, 42] = False
    holes = enclosed_holes(mask, fillable, max_fraction=0.01)
    assert holes[20:25, 20:25].all()
    assert not holes[20:25,
                     40:45].any() and not holes[40:50,
                                                60:70].any() and not holes[30:45, 15:35].any()
    assert not np.any(holes & mask)
    assert not enclosed_holes(np.zeros_like(mask), fillable, max_fraction=0.01).any()

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Free space stops at a drop edge.

The edge is occupied, nothing past it is free, the sectors end there.
"""
from __future__ import annotations

import math

from guidance_nodes.floor_drops import BEARINGS
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.free_space import compute_free_space
from guidance_nodes.free_space import FREE
from guidance_nodes.free_space import OCCUPIED
from guidance_nodes.sectors import sector_free_distances
import numpy as np
import pytest
from test_free_space import cell_xy
from test_free_space import MODEL
from test_free_space import PLANE
from test_free_space import render_mask
from test_free_space import RIG
from test_free_space import SPEC


def dock_edge(ahead_m: float) -> DropEdge:
    """Make a straight edge across the way, ahead_m ahead (x = ahead_m in user_footprint)."""
    b = np.radians(np.linspace(-90.0, 90.0, BEARINGS))
    with np.errstate(divide='ignore'):
        r = np.where(np.cos(b) > 1e-3, ahead_m / np.cos(b), np.inf).astype(np.float32)
    return DropEdge(r, np.abs(b) < math.radians(30))


def _free_space(drops: DropEdge | None):
    # floor seen to 12 m
    mask = render_mask(lambda x, y: (x > -2.0) & (x < 12.0) & (np.abs(y) < 6.0))
    return compute_free_space(mask, PLANE, RIG.T_fisheye_depth, MODEL, None, SPEC, drops=drops)


def test_the_grid_and_scan_stop_at_the_edge():
    result = _free_space(dock_edge(2.5))
    x, y = cell_xy()
    assert not np.any((result.cells == FREE) & (x >= 2.55)
                      & (np.abs(y) < 3)), 'free cells past the edge'
    edge = (np.abs(x - 2.525) < 0.03) & (np.abs(y) < 3)
    assert np.all(result.cells[edge] == OCCUPIED)
    assert result.scan.ranges_m[90] == pytest.approx(2.5, abs=0.06)   # bearing 0
    # the edge is a hit (occupied)
    assert result.scan.intensities[90] == 1.0
    sectors = sector_free_distances(result.cells, SPEC.resolution_m, SPEC.origin_xy)
    assert sectors[2] < 2.8                                            # Front: the edge, not max


def test_without_a_drop_the_same_floor_is_free_far_ahead():
    """
    The same mask without the edge: Front goes on.

    The test above would fail without the drop.
    """
    result = _free_space(None)
    assert result.scan.ranges_m[90] > 10.0
    assert np.array_equal(_free_space(DropEdge.none()).cells, result.cells)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Stage 2 stops at a drop edge.

The lower level, in the floor's colour, is not grown (issue 16, point 10).
"""
from __future__ import annotations

import math

from guidance_nodes.floor_drops import BEARINGS
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.floor_drops import find_drops
from guidance_nodes.floor_expansion.depth_evidence import past_drop
from guidance_nodes.floor_expansion.working_grid import working_grid
from guidance_nodes.floor_plane import FloorEstimator
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.sim.cases import get_case
from guidance_nodes.sim.generate import DepthSample
from guidance_nodes.sim.generate import FisheyeSample
from guidance_nodes.sim.generate import generate
import numpy as np
import pytest

PITCH = math.radians(45)
PLANE = FloorPlane(np.array([0.0, -math.cos(PITCH), -math.sin(PITCH)]), 1.3)


def test_past_drop_is_every_pixel_whose_floor_point_lies_beyond_the_edge(rig):
    model = fisheye_model(rig.fisheye)
    grid = working_grid(model, 2)
    T = invert_transform(rig.T_fisheye_depth @ footprint_transform(PLANE))
    # a circle 2.5 m around
    edge = DropEdge(np.full(BEARINGS, 2.5, np.float32), np.ones(BEARINGS, bool))
    past = past_drop(grid, T, edge)
    x, y, z = (T[:3, :3] @ grid.rays.reshape(3, -1)).reshape(3, *grid.shape)
    down = grid.valid & (z < -1e-3)
    t = T[2, 3] / -np.where(down, z, -1.0)
    r = np.hypot(T[0, 3] + t * x, T[1, 3] + t * y)
    ahead = down & (T[0, 3] + t * x > 0)
    # Decided on every 2nd working pixel (DROP_STEP_PX), each deciding its 2x2 block.
    exact = ahead & (r >= 2.5)
    assert np.array_equal(past[::2, ::2], exact[::2, ::2])
    assert np.array_equal(past, np.repeat(np.repeat(past[::2, ::2], 2, axis=0), 2,
                                          axis=1)[:past.shape[0], :past.shape[1]])
    assert not past_drop(grid, T, DropEdge.none()).any() and not past_drop(grid, T, None).any()


@pytest.fixture(scope='module')
def dock_frame(rig):
    """Return the loading dock's first capture: depth, fisheye and the true walkable floor."""
    samples = list(generate(get_case('drop1_loading_dock'), rig, frames=1))
    depth = next(s for s in samples if isinstance(s, DepthSample))
    fish = next(s for s in samples if isinstance(s, FisheyeSample))
    return depth.depth_units.astype(np.float32) * np.float32(rig.depth.depth_scale), fish


def test_the_dock_is_expanded_to_its_edge_and_not_over_it(rig, expander, dock_frame):
    depth_units_m, fish = dock_frame
    depth_m = np.where(depth_units_m > 0, depth_units_m, np.nan).astype(np.float32)
    model = depth_model(rig.depth)
    floor = FloorEstimator(model).process(depth_m, 0)
    drops = find_drops(depth_m, model, floor.plane, min_range_m=rig.depth.min_range,
                       max_range_m=rig.depth.max_range)
    assert drops.any
    truth = fish.floor_mask > 0
    shares = {}
    for name, edge in (('with', drops), ('without', None)):
        mask = expander.expand(fish.bgr, floor.plane, floor.floor_mask,
                               obstacle_points=floor.obstacle_points,
                               drops=edge).mask
        shares[name] = (np.count_nonzero(mask & ~truth) / np.count_nonzero(mask),
                        np.count_nonzero(mask & truth) / np.count_nonzero(truth))
    # Without the edge the yard (the same concrete) is grown as floor: a fifth of the mask is
    # false.
    assert shares['without'][0] > 0.1, shares
    assert shares['with'][0] < 0.01 and shares['with'][1] > 0.75, shares

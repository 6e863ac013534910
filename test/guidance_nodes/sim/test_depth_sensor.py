# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The simulated structured-light depth camera on small scenes."""
import math

from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.sim.depth_sensor import render_depth
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Scene
import numpy as np
import pytest
from sensor_scenes import BLACK
from sensor_scenes import GREY
from sensor_scenes import LIGHT
from sensor_scenes import walk_pose


def test_depth_of_a_flat_floor_is_noisy_quantised_and_in_range(rig):
    pose = walk_pose()
    frame = render_depth(Scene('floor', GREY, (), LIGHT), pose.T_world_depth, rig,
                         rng=np.random.default_rng(1))
    d = frame.depth_units
    assert d.dtype == np.uint16 and d.shape == (rig.depth.height, rig.depth.width)
    valid = d > 0
    assert 0.95 < valid.mean() < 1.0                  # speckle dropouts, but mostly returns
    z = d[valid] * rig.depth.depth_scale
    z_true = frame.z_true_m[valid]
    err = z - z_true
    sigma = 1.5e-3 * z_true ** 2
    assert np.abs(err).max() < 0.03 + 6 * sigma.max()
    assert 0.5 < np.std(err / sigma) < 2.5            # noise grows with the square of the range
    assert z.min() >= rig.depth.min_range and z.max() <= rig.depth.max_range


def test_depth_drops_out_on_dark_surfaces_and_beyond_range(rig):
    pose = walk_pose()
    panel = Box((1.2, 0.0, 0.0), (0.3, 0.3, 0.001), 0.0, BLACK, 'mat')   # a black mat on the floor
    frame = render_depth(Scene('dark', GREY, (panel,), LIGHT), pose.T_world_depth, rig,
                         rng=np.random.default_rng(2))
    vv, uu = frame.pixels_vu
    on_mat = np.zeros(frame.depth_units.shape, bool)
    on_mat[vv, uu] = frame.hits.index == 1
    assert on_mat.sum() > 1000
    assert (frame.depth_units[on_mat] == 0).mean() > 0.8
    far = frame.z_true_m > rig.depth.max_range
    assert (frame.depth_units[far] == 0).all()


def test_depth_model_rays_see_the_plane_at_the_rig_height(rig):
    # The rig stands 1.3 m up, pitched 45 deg: the central depth ray meets the floor at 1.3 sqrt 2.
    pose = walk_pose()
    frame = render_depth(Scene('floor', GREY, (), LIGHT), pose.T_world_depth, rig,
                         rng=np.random.default_rng(4))
    model = depth_model(rig.depth)
    v, u = int(round(model.cy)), int(round(model.cx))
    assert frame.z_true_m[v, u] == pytest.approx(1.3 * math.sqrt(2), abs=0.01)

"""The simulated depth and fisheye cameras on small scenes."""
import math

import numpy as np
import pytest

from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
from guidance_nodes.sim.motion import Gait, Walk, fisheye_pose, rig_pose
from guidance_nodes.sim.scene import Box, Light, Lighting, Material, Scene
from guidance_nodes.sim.sensors import render_depth, render_fisheye

GREY = Material('grey', (0.4, 0.4, 0.4), 'paint')
BLACK = Material('black', (0.02, 0.02, 0.02), 'plain', ir_albedo=0.02)
LIGHT = Lighting((0.3, 0.3, 0.3), (Light('point', (1, 1, 1), 1.0, position=(2.0, 0.0, 2.5)),))


@pytest.fixture(scope='module')
def rig():
    return load_rig(default_rig_file())


def _pose():
    return rig_pose(Walk(((0.0, 0.0), (5.0, 0.0)), sway=0.0), Gait.random(np.random.default_rng(0)), 0.0)


def test_depth_of_a_flat_floor_is_noisy_quantised_and_in_range(rig):
    pose = _pose()
    frame = render_depth(Scene('floor', GREY, (), LIGHT), pose.T_world_depth, rig, rng=np.random.default_rng(1))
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
    pose = _pose()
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


def test_fisheye_is_black_outside_the_circle_and_reproducible(rig):
    pose = _pose()
    T = fisheye_pose(pose.T_world_depth, rig.T_fisheye_depth)
    wall = Box((4.0, 0.0, 1.3), (0.06, 5.0, 1.3), 0.0, GREY, 'wall')
    scene = Scene('wall', GREY, (wall,), LIGHT)
    a = render_fisheye(scene, T, rig, rng=np.random.default_rng(3))
    b = render_fisheye(scene, T, rig, rng=np.random.default_rng(3))
    np.testing.assert_array_equal(a.bgr, b.bgr)
    assert a.bgr.shape == (rig.fisheye.height, rig.fisheye.width, 3)
    assert (a.bgr[~a.valid] == 0).all()
    assert a.bgr[a.valid].mean() > 40
    # the point light makes the floor under it brighter than the floor far away
    vv, uu = a.pixels_vu
    floor = a.hits.index == 0
    dist = np.hypot(a.hits.points[:, 0] - 2.0, a.hits.points[:, 1])
    grey = a.bgr[vv, uu].mean(axis=1)
    assert grey[floor & (dist < 0.5)].mean() > grey[floor & (dist > 1.5) & (dist < 2.0)].mean() + 10


def test_depth_model_rays_see_the_plane_at_the_rig_height(rig):
    # The rig stands 1.3 m up, pitched 45 deg: the central depth ray meets the floor at 1.3 sqrt 2.
    pose = _pose()
    frame = render_depth(Scene('floor', GREY, (), LIGHT), pose.T_world_depth, rig, rng=np.random.default_rng(4))
    model = depth_model(rig.depth)
    v, u = int(round(model.cy)), int(round(model.cx))
    assert frame.z_true_m[v, u] == pytest.approx(1.3 * math.sqrt(2), abs=0.01)

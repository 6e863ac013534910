# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The simulated fisheye camera on small scenes."""
from guidance_nodes.sim.motion import fisheye_pose
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Scene
from guidance_nodes.sim.sensors import render_fisheye
import numpy as np
from sensor_scenes import GREY
from sensor_scenes import LIGHT
from sensor_scenes import walk_pose


def test_fisheye_is_black_outside_the_circle_and_reproducible(rig):
    pose = walk_pose()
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
    assert grey[floor & (dist < 0.5)].mean() > grey[floor & (dist > 1.5)
                                                    & (dist < 2.0)].mean() + 10

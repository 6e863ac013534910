# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Ground truth: walkable footprints, the true plane and footprint frame, sector distances."""
import math

from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.sim import truth
from guidance_nodes.sim.motion import Gait
from guidance_nodes.sim.motion import rig_pose
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np
import pytest

M = Material('grey', (0.5, 0.5, 0.5))


def _grid(free_fn, res=truth.GRID_RESOLUTION_M) -> truth.FreeGrid:
    reach = truth.RANGE_CAP_M + 0.5
    empty = truth.FreeGrid(np.zeros((int(round(2 * reach / res)) + 1,
                                     int(round((reach + 0.5) / res))), bool),
                           res, (-0.5, -reach))
    gx, gy = empty.cell_centres()
    return truth.FreeGrid(free_fn(gx, gy), res, empty.origin_xy)


def test_corridor_is_front_max_when_seen_that_far():
    # A corridor 2.6 m wide, floor seen to 25 m: the wedge's walls do not shorten Front.
    # walls: cells at 1.3
    sectors = truth.sector_distances(_grid(lambda x, y: (np.abs(y) < 1.275) & (x < 25)))
    right, front_right, front, front_left, left = sectors
    assert front == pytest.approx(20.0)
    # Left's best bearing is its edge, 54 deg: the strip's outer side meets the wall first.
    edge = (1.3 - 0.35 * math.cos(math.radians(54))) / math.sin(math.radians(54))
    assert left == pytest.approx(edge, abs=0.08) and right == pytest.approx(edge, abs=0.08)
    assert front_left < 5 and front_right < 5


def test_wall_across_and_where_the_wearer_stands():
    # Free up to a wall 3 m ahead; a blocked disc of 0.25 m around the user does not count.
    def free(x, y):
        return (x < 3.0) & (np.hypot(x, y) > 0.25)
    sectors = truth.sector_distances(_grid(free))
    assert sectors[2] == pytest.approx(3.0, abs=0.06)
    # Sideways, the walk runs into unseen cells at x < 0 only through the strip: those are ignored,
    # so Left goes on until the wall's strip reaches the cells at x >= 3.
    assert sectors[4] == pytest.approx(20.0)


def test_bearing_strip_width_is_the_body():
    # A post of 0.2 m at 4 m, 0.5 m left of the path: outside a 0.7 m strip (0.35 + 0.1 < 0.5).
    def free(x, y):
        return np.hypot(x - 4.0, y - 0.5) > 0.1
    walk = truth.bearing_distances(_grid(free), np.array([0.0, 7.0]))
    assert walk[0] == pytest.approx(20.0)
    assert walk[1] == pytest.approx(math.hypot(4.0, 0.5) - 0.1, abs=0.1)


def test_walkable_map_matches_the_exact_footprints():
    solids = (Box((2.0, 0.5, 0.4), (0.4, 0.3, 0.4), 0.7, M, 'box'),
              Box((1.0, -1.0, 0.75), (0.6, 0.4, 0.015), 0.0, M, 'table_top'),
              Box((0.0, 0.0, 2.4), (1.0, 1.0, 0.1), 0.0, M, 'lamp'),        # above head height
              Cylinder((3.0, -1.0), 0.25, 0.0, 1.7, M, 'person'))
    scene = Scene('t', M, solids, Lighting((0.1, 0.1, 0.1), ()))
    xy = np.random.default_rng(1).uniform(-1.5, 4.5, (200_000, 2))
    exact = truth.walkable_xy(scene, xy)
    np.testing.assert_array_equal(truth.WalkableMap(scene)(xy), exact)
    assert exact.mean() < 0.98                       # the footprints are really there
    assert truth.walkable_xy(scene, np.array([[0.0, 0.0]]))[0]   # under the lamp is walkable


def test_footprint_frame_sits_under_the_rig_on_the_true_plane():
    walk = Walk(((0.0, 0.0), (5.0, 2.0)))
    pose = rig_pose(walk, Gait.random(np.random.default_rng(2)), 1.3)
    T_depth_footprint, T_world_footprint = truth.footprint_in_world(pose.T_world_depth)
    cam = pose.T_world_depth[:3, 3]
    origin = T_world_footprint[:3, 3]
    assert origin[2] == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(origin[:2], cam[:2], atol=1e-9)
    np.testing.assert_allclose(T_world_footprint[:3, 2], [0, 0, 1], atol=1e-9)
    # user_footprint x is the optical axis projected onto the floor
    axis = pose.T_world_depth[:3, 2]
    expected = np.array([axis[0], axis[1], 0]) / np.hypot(axis[0], axis[1])
    np.testing.assert_allclose(T_world_footprint[:3, 0], expected, atol=1e-9)
    plane = truth.true_plane(pose.T_world_depth)
    assert plane.height_m == pytest.approx(cam[2], abs=1e-9)
    floor_pt = transform_points(T_depth_footprint, np.array([[1.0, 0.5, 0.0]]))
    assert plane.signed_distance(floor_pt)[0] == pytest.approx(0.0, abs=1e-9)


def _chest_fisheye(height_m: float = 1.3, pitch_deg: float = 45.0) -> np.ndarray:
    """
    Return T_world_fisheye of a camera above the world origin looking along +x, pitched down.

    Optical z forward.
    """
    c, s = math.cos(math.radians(pitch_deg)), math.sin(math.radians(pitch_deg))
    T = np.eye(4)
    # optical x, y, z in the world
    T[:3, :3] = np.column_stack([(0.0, -1.0, 0.0), (-s, 0.0, -c), (c, 0.0, -s)])
    T[:3, 3] = (0.0, 0.0, height_m)
    return T


def test_walkable_cells_in_view_follow_the_scene_geometry():
    from guidance_nodes.geometry.camera_models import fisheye_model
    from guidance_nodes.paths import default_rig_file
    from guidance_nodes.rig import load_rig

    # A wall across at x = 5 (taller than the camera), a box 0.5 m high over 2 <= x <= 2.4, |y| <=
    # 0.2.
    solids = (Box((5.05, 0.0, 1.3), (0.05, 10.0, 1.3), 0.0, M, 'wall'),
              Box((2.2, 0.0, 0.25), (0.2, 0.2, 0.25), 0.0, M, 'box'))
    scene = Scene('t', M, solids, Lighting((0.1, 0.1, 0.1), ()))
    model = fisheye_model(load_rig(default_rig_file()).fisheye)
    x = np.arange(-2.975, 8.0, 0.05)
    y = np.arange(-2.975, 3.0, 0.05)
    cells = truth.walkable_cells_in_view(scene, truth.WalkableMap(scene), _chest_fisheye(),
                                         np.eye(4), model, x, y)
    X, Y = np.meshgrid(x, y)
    # The box's shadow: from the camera at 1.3 m, its far top edge (x = 2.4, z = 0.5) hides the
    # floor up to x = 2.4 * 1.3 / 0.8 = 3.9 m straight behind it.
    shadow = (X > 2.45) & (X < 3.85) & (np.abs(Y) < 0.15 * X / 2.4)
    under = (X > 2.0) & (X < 2.4) & (np.abs(Y) < 0.2)
    beyond = X > 5.0
    in_front = (X > 0.5) & (X < 4.95) & (np.abs(Y) < 2.5) & ~shadow & ~under \
        & ~((X > 1.95) & (X < 4.0) & (np.abs(Y) < 0.3
                                      * X / 2.0))      # clear of the box and its shadow
    assert cells[in_front].all()
    assert not cells[shadow].any() and not cells[under].any() and not cells[beyond].any()
    # floor seen again past the shadow
    assert cells[(X > 3.95) & (X < 4.9) & (np.abs(Y) < 0.1)].all()
    # Behind: a 182 deg view pitched 45 deg down ends on the floor 1.3 / tan(44 deg) = 1.35 m
    # behind (or at the image's top edge, nearer).
    assert not cells[(X < -1.4) & (np.abs(Y) < 0.3)].any()

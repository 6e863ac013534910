# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Ray casting against boxes, cylinders, the floor plane and the height field."""
import math

from guidance_nodes.sim import raycast
from guidance_nodes.sim.raycast import FLOOR
from guidance_nodes.sim.raycast import NOTHING
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import HeightField
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np
import pytest

M = Material('grey', (0.5, 0.5, 0.5))
LIGHT = Lighting((0.2, 0.2, 0.2), ())


def _scene(solids=(), height_field=None) -> Scene:
    return Scene('test', M, tuple(solids), LIGHT, height_field=height_field)


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_floor_plane_distance_and_normal():
    origin = np.array([0.0, 0.0, 1.3])
    dirs = _unit([[1, 0, -1], [0, 1, -0.5], [1, 0, 0.2]])
    hits = raycast.cast(_scene(), origin, dirs)
    assert hits.index.tolist() == [FLOOR, FLOOR, NOTHING]
    np.testing.assert_allclose(hits.t[:2], [1.3 * math.sqrt(2), 1.3 * math.sqrt(1 + 4)], rtol=1e-5)
    np.testing.assert_allclose(hits.points[:2, 2], 0, atol=1e-5)
    np.testing.assert_allclose(hits.normal[:2], [[0, 0, 1]] * 2, atol=1e-6)
    assert np.isinf(hits.t[2]) and np.isnan(hits.points[2]).all()


def test_turned_box_front_face_and_normal():
    # A wall turned by 90 deg: its 10 cm thickness now runs along x, its face at x = 2.95.
    box = Box((3.0, 0.0, 1.0), (1.0, 0.05, 1.0), math.pi / 2, M, 'wall')
    origin = np.array([0.0, 0.2, 1.0])
    hits = raycast.cast(_scene([box]), origin, _unit([[1, 0, 0], [1, 0.1, 0.05]]))
    assert (hits.index == 1).all()
    np.testing.assert_allclose(hits.points[:, 0], 2.95, atol=1e-5)
    np.testing.assert_allclose(hits.normal, [[-1, 0, 0]] * 2, atol=1e-5)


def test_nearest_of_overlapping_solids_wins_and_floor_behind_is_hidden():
    near = Box((2.0, 0.0, 0.5), (0.1, 0.5, 0.5), 0.0, M, 'box')
    far = Cylinder((4.0, 0.0), 0.3, 0.0, 2.0, M, 'post')
    origin = np.array([0.0, 0.0, 0.5])
    hits = raycast.cast(_scene([far, near]), origin, _unit([[1, 0, 0], [1, 0.12, 0],
                                                            [1, 0, -0.15]]))
    assert hits.index[0] == 2 and hits.t[0] == pytest.approx(1.9, abs=1e-5)
    # ray 1 passes beside the box (y = 0.19 at x = 1.9 > 0.5? no: 0.228 at 1.9) -> still the box
    assert hits.index[1] == 2
    # ray 2 goes down under the box's bottom? the box reaches the floor, so it is hit first
    assert hits.index[2] == 2


def test_cylinder_side_and_top_cap():
    post = Cylinder((3.0, 0.0), 0.25, 0.0, 1.0, M, 'post')
    origin = np.array([0.0, 0.0, 0.5])
    hits = raycast.cast(_scene([post]), origin, _unit([[1, 0, 0]]))
    assert hits.t[0] == pytest.approx(2.75, abs=1e-5)
    np.testing.assert_allclose(hits.normal[0], [-1, 0, 0], atol=1e-5)
    top = raycast.cast(_scene([post]), np.array([3.0, 0.1, 2.0]), _unit([[0, 0, -1]]))
    assert top.index[0] == 1 and top.t[0] == pytest.approx(1.0, abs=1e-5)
    np.testing.assert_allclose(top.normal[0], [0, 0, 1], atol=1e-6)


def test_height_field_hits_lie_on_the_surface():
    field = HeightField.random(np.random.default_rng(3), amplitude_m=0.04, extent_m=6.0, bumps=20)
    rng = np.random.default_rng(4)
    dirs = _unit(np.stack([rng.uniform(-1, 1, 5000), rng.uniform(-1, 1, 5000),
                           -rng.uniform(0.2, 1.5, 5000)], 1))
    hits = raycast.cast(_scene(height_field=field), np.array([0.0, 0.0, 1.3]), dirs)
    ok = hits.index == FLOOR
    assert ok.mean() > 0.99
    surface = field.height(hits.points[ok, :2])
    assert np.abs(hits.points[ok, 2] - surface).max() < 0.002
    assert np.abs(surface).max() > 0.02          # the terrain really is irregular


def test_group_culling_gives_the_same_hits():
    rng = np.random.default_rng(5)
    solids = [Box((rng.uniform(1, 6), rng.uniform(-3, 3), 0.5), (0.3, 0.2, 0.5), rng.uniform(0, 3),
                  M)
              for _ in range(15)] + [Cylinder((2.5, 1.0), 0.2, 0.0, 1.8, M)]
    dirs = _unit(np.stack([np.ones(4096), rng.uniform(-1, 1, 4096), rng.uniform(-0.8, 0.3, 4096)],
                          1))
    order = np.lexsort((np.round(dirs[:, 1], 1), np.round(dirs[:, 2], 1)))
    dirs = dirs[order]
    _keys, sizes = np.unique(np.stack([np.round(dirs[:, 2], 1), np.round(dirs[:, 1], 1)], 1),
                             axis=0, return_counts=True)
    scene = _scene(solids)
    origin = np.array([0.0, 0.0, 1.2])
    plain = raycast.cast(scene, origin, dirs)
    grouped = raycast.cast(scene, origin, dirs, group_sizes=sizes)
    np.testing.assert_array_equal(plain.index, grouped.index)
    np.testing.assert_allclose(plain.t, grouped.t)


def test_occluded_stops_at_t_max():
    wall = Box((2.0, 0.0, 1.0), (0.05, 2.0, 1.0), 0.0, M, 'wall')
    dirs = _unit([[1, 0, 0], [1, 0, 0]])
    blocked = raycast.occluded(_scene([wall]), np.array([0.0, 0.0, 1.0]), dirs,
                               np.array([1.5, 3.0], np.float32))
    assert blocked.tolist() == [False, True]


def test_parallel_shadow_rays_match_per_ray_rays():
    # Sun rays ending at floor points behind a post and a box: grouped parallel rays give
    # exactly what the same rays give one by one (no float32 trouble with far origins).
    solids = [Cylinder((1.0, 0.0), 0.15, 0.0, 1.7, M, 'post'), Box((3.0, 1.0, 0.5),
                                                                   (0.4, 0.3, 0.5), 0.4, M)]
    sun = _unit([0.5, 0.3, -0.8])
    g = np.stack(np.meshgrid(np.linspace(0, 5, 80), np.linspace(-2, 3, 80)), -1).reshape(-1, 2)
    points = np.column_stack([g, np.full(len(g), 0.002)])
    origins = points - sun * 80.0
    limit = np.full(len(points), 79.99, np.float32)
    sizes = np.full(80, 80)
    scene = _scene(solids)
    parallel = raycast.occluded(scene, origins, sun, limit, group_sizes=sizes)
    one_by_one = raycast.occluded(scene, origins, np.tile(sun, (len(points), 1)), limit)
    np.testing.assert_array_equal(parallel, one_by_one)
    assert 0.01 < parallel.mean() < 0.5

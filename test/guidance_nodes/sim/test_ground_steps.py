# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Ground that steps down.

Rays meet treads and risers; the truth takes the lower ground as not walkable.
"""
import math

from guidance_nodes import paths
from guidance_nodes.rig import load_rig
from guidance_nodes.sim import raycast
from guidance_nodes.sim import truth
from guidance_nodes.sim.cases import get_case
from guidance_nodes.sim.generate import FisheyeSample
from guidance_nodes.sim.generate import generate
from guidance_nodes.sim.ground_steps import GroundSteps
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np
import pytest

M = Material('grey', (0.5, 0.5, 0.5))
DOCK = GroundSteps((2.0, 0.0), 0.0, (0.0,), (-0.8,))   # edge at x = 2, the yard 0.8 m down


def _scene(steps: GroundSteps) -> Scene:
    return Scene('t', M, (), Lighting((0.1, 0.1, 0.1), ()), ground_steps=steps)


def test_a_ray_over_the_edge_meets_the_lower_level_and_one_before_it_the_floor():
    origin = np.array([0.0, 0.0, 1.3])
    rays = np.array([[1.0, 0.0, -1.3], [3.0, 0.0, -1.3], [1.0, 0.0, 0.1]])
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    hits = raycast.cast(_scene(DOCK), origin, rays)
    assert hits.index[0] == raycast.FLOOR and hits.points[0] == pytest.approx(
        [1.0, 0.0, 0.0], abs=1e-4
    )
    # Passes over the edge at z = 1.3 - 1.3 * 2 / 3 > 0 and goes on to z = -0.8.
    assert hits.index[1] == raycast.FLOOR and hits.points[1, 2] == pytest.approx(-0.8, abs=1e-4)
    assert hits.points[1, 0] == pytest.approx(3.0 * 2.1 / 1.3, abs=1e-3)
    assert hits.index[2] == raycast.NOTHING


def test_a_ray_from_the_yard_meets_the_docks_riser():
    hits = raycast.cast(_scene(DOCK), np.array([4.0, 0.0, -0.5]), np.array([[-1.0, 0.0, 0.0]]))
    assert hits.t[0] == pytest.approx(2.0, abs=1e-4)
    assert hits.normal[0] == pytest.approx([1.0, 0.0, 0.0])


def test_stairs_heights_and_what_is_walkable():
    # down towards +y
    stairs = GroundSteps.stairs((0.0, 0.0), math.pi / 2, steps=3, rise_m=0.17, tread_m=0.3)
    xy = np.array([[0.0, -0.1], [0.0, 0.1], [5.0, 0.4], [0.0, 0.7], [0.0, 9.0]])
    assert stairs.height(xy) == pytest.approx([0.0, -0.17, -0.34, -0.51, -0.51])
    scene = _scene(stairs)
    assert truth.walkable_xy(scene, xy).tolist() == [True, False, False, False, False]
    assert truth.WalkableMap(scene)(xy).tolist() == [True, False, False, False, False]


def test_rendered_dock_truth_stops_at_the_edge():
    """The truth mask holds no pixel of the yard; the true Front is the distance to the edge."""
    case = get_case('drop1_loading_dock')
    rig = load_rig(paths.default_rig_file())
    sample = next(s for s in generate(case, rig, frames=1) if isinstance(s, FisheyeSample))
    assert sample.floor_mask.any()
    # the edge is the world's line x = 0, the walk along +x
    edge_ahead = -sample.T_world_footprint[0, 3]
    # Front's best bearing is 18 deg off the edge's normal; the strip's corner meets the edge
    # first.
    best = (edge_ahead - truth.STRIP_HALF_WIDTH_M
            * math.sin(math.radians(18))) / math.cos(math.radians(18))
    assert sample.sectors_m[2] == pytest.approx(best, abs=0.1), (sample.sectors_m, edge_ahead)

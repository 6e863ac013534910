# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""3-D lines from a depth image: a simulated box before a wall, whose edges are known exactly."""
from __future__ import annotations

import itertools
import math

from calibration_fixtures import default_rig
from guidance_nodes.calibration.depth_lines import depth_lines
from guidance_nodes.calibration.depth_lines import DepthLine
from guidance_nodes.calibration.depth_lines import fit_line_3d
from guidance_nodes.calibration.depth_lines import same_line
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.sim.depth_sensor import render_depth
from guidance_nodes.sim.motion import Gait
from guidance_nodes.sim.motion import rig_pose
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Light
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np
import pytest

PAINT = Material('paint', (0.5, 0.5, 0.5), 'paint')
LIGHT = Lighting((0.4, 0.4, 0.4), (Light('point', (1, 1, 1), 1.0, position=(1.0, 0.0, 2.5)),))
BOX = Box((1.6, -0.1, 0.25), (0.25, 0.2, 0.25), math.radians(30), PAINT, 'box')
WALL = Box((2.4, 0.0, 1.3), (0.06, 3.0, 1.3), 0.0, PAINT, 'wall')   # its face at x = 2.34


def _box_edges(box: Box) -> list[tuple[np.ndarray, np.ndarray]]:
    """(point, unit direction) of the box's 12 edges in the world."""
    c, s = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    axes = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0,
                                                 1.0]]) * np.asarray(box.half_size)[:, None]
    corners = {signs: np.asarray(box.centre) + np.asarray(signs) @ axes
               for signs in itertools.product((-1, 1), repeat=3)}
    edges = []
    for a, b in itertools.combinations(corners, 2):
        if sum(x != y for x, y in zip(a, b)) == 1:
            d = corners[b] - corners[a]
            edges.append((0.5 * (corners[a] + corners[b]), d / np.linalg.norm(d)))
    return edges


def _true_edges() -> list[tuple[np.ndarray, np.ndarray]]:
    wall_foot = (np.array([2.34, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    return _box_edges(BOX) + [wall_foot]


def _distance_to_line(point: np.ndarray, line: tuple[np.ndarray, np.ndarray]) -> float:
    rel = point - line[0]
    return float(np.linalg.norm(rel - (rel @ line[1]) * line[1]))


def _nearest_edge(line: DepthLine, edges_depth) -> tuple[float, float]:
    """(angle deg, distance m) to the true edge nearest to a found line."""
    best = (90.0, 1e9)
    for p, v in edges_depth:
        angle = math.degrees(math.acos(min(1.0, abs(float(v @ line.direction)))))
        best = min(best, (angle, _distance_to_line(line.point, (p, v))), key=lambda ad: ad[0] / 1.0
                   + ad[1] * 100)
    return best


@pytest.fixture(scope='module')
def seen():
    rig = default_rig()
    pose = rig_pose(Walk(((0.0, 0.0), (5.0, 0.0)), sway=0.0),
                    Gait.random(np.random.default_rng(0)), 0.0)
    scene = Scene('box_before_a_wall', PAINT, (BOX, WALL), LIGHT)
    frame = render_depth(scene, pose.T_world_depth, rig, rng=np.random.default_rng(3))
    depth_m = np.where(frame.depth_units > 0, frame.depth_units * rig.depth.depth_scale,
                       np.nan).astype(np.float32)
    T_depth_world = invert_transform(pose.T_world_depth)
    edges = [(T_depth_world[:3, :3] @ p + T_depth_world[:3, 3], T_depth_world[:3, :3] @ v) for p,
             v in _true_edges()]
    lines, planes = depth_lines(depth_m, depth_model(rig.depth))
    return lines, planes, edges


def test_plane_intersections_are_the_box_and_wall_edges(seen):
    lines, planes, edges = seen
    assert len(planes) >= 4                      # floor, wall, and at least two faces of the box
    found = [ln for ln in lines if ln.kind == 'planes']
    assert len(found) >= 5
    for line in found:                           # every line is a true edge: none made up
        angle, distance = _nearest_edge(line, edges)
        assert angle < 1.0 and distance < 0.01, (line, angle, distance)
        assert (
            line.length_m >= 0.25 and 0 < line.position_sigma_m < 0.01
            and 0 < line.direction_sigma_rad < 0.05)
    wall_foot = edges[-1]
    assert any(_nearest_edge(ln, [wall_foot])[0] < 0.2 for ln in found), 'the wall foot is an edge'


def test_depth_edges_follow_the_box_outline(seen):
    lines, _planes, edges = seen
    outline = [ln for ln in lines if ln.kind == 'depth_edge']
    assert outline, 'the box occludes the floor and the wall: its outline is a depth edge'
    for line in outline:
        angle, distance = _nearest_edge(line, edges)
        assert angle < 3.0 and distance < 0.03, (line, angle, distance)
    # a depth edge that repeats a plane intersection is dropped
    planes = [ln for ln in lines if ln.kind == 'planes']
    assert not any(same_line(a, b) for a in planes for b in outline)


def test_a_flat_floor_has_no_lines():
    rig = default_rig()
    pose = rig_pose(Walk(((0.0, 0.0), (5.0, 0.0)), sway=0.0),
                    Gait.random(np.random.default_rng(0)), 0.0)
    frame = render_depth(Scene('floor', PAINT, (), LIGHT), pose.T_world_depth, rig,
                         rng=np.random.default_rng(4))
    depth_m = np.where(frame.depth_units > 0, frame.depth_units * rig.depth.depth_scale,
                       np.nan).astype(np.float32)
    lines, planes = depth_lines(depth_m, depth_model(rig.depth))
    assert lines == [] and len(planes) == 1
    empty, no_planes = depth_lines(np.full_like(depth_m, np.nan), depth_model(rig.depth))
    assert empty == [] and no_planes == []


def test_a_3d_line_fit_is_exact_on_collinear_points():
    v = np.array([0.6, 0.0, 0.8])
    points = np.array([0.1, 0.2, 1.5]) + np.outer(np.linspace(-0.3, 0.3, 20), v)
    centre, direction, off = fit_line_3d(points)
    assert abs(abs(direction @ v) - 1) < 1e-12 and off.max() < 1e-12
    assert np.allclose(centre, [0.1, 0.2, 1.5])

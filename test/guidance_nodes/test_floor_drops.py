# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Drop edges from depth (floor_drops) on synthetic depth.

A dock, a kerb at an angle, stairs; and what is no drop: a floor with a dark patch or no returns
far away, stray returns, depth noise.
"""
from __future__ import annotations

import math

from guidance_nodes.drop_message import drops_to_scan
from guidance_nodes.drop_message import scan_to_drops
from guidance_nodes.floor_drops import BEARING_MIN_DEG
from guidance_nodes.floor_drops import BEARING_STEP_DEG
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.floor_drops import find_drops
from guidance_nodes.floor_plane_options import DropOptions
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.sim.ground_steps import GroundSteps
from msg_adapters import ROSBAGS
import numpy as np
import pytest

XTION = PinholeModel(width=640, height=480, fx=570.3, fy=570.3, cx=319.5, cy=239.5)
HEIGHT_M, PITCH = 1.3, math.radians(45)
# Depth optical axes in a world frame x forward (horizontal), y left, z up, the camera at (0, 0,
# HEIGHT_M).
R_WORLD_CAM = np.array([[0.0, -math.sin(PITCH), math.cos(PITCH)],
                        [-1.0, 0.0, 0.0],
                        [0.0, -math.cos(PITCH), -math.sin(PITCH)]])
# the floor z = 0 in the depth frame
PLANE = FloorPlane(R_WORLD_CAM.T @ np.array([0.0, 0.0, 1.0]), HEIGHT_M)


def render(
    steps: GroundSteps | None, *, reach_m: float = 8.0, noise: float = 0.0015, seed: int = 0
) -> np.ndarray:
    """
    Render the depth of the ground, a plane or steps down, seen from the camera.

    Float32 m, NaN = no return.
    """
    v, u = np.mgrid[0:XTION.height, 0:XTION.width]
    rays = np.stack(
        [(u - XTION.cx) / XTION.fx, (v - XTION.cy) / XTION.fy, np.ones(u.shape)], -1
    ).reshape(-1, 3)
    norm = np.linalg.norm(rays, axis=1)
    d = (rays / norm[:, None]) @ R_WORLD_CAM.T
    if steps is None:
        t = np.where(d[:, 2] < 0, HEIGHT_M / np.maximum(-d[:, 2], 1e-9), np.inf)
    else:
        t, _normal = steps.hit([0.0, 0.0, HEIGHT_M], [d[:, 0], d[:, 1], d[:, 2]])
    z = t / norm
    z = (
        z + np.random.default_rng(seed).normal(0.0, 1.0, z.shape) * noise
        * np.where(np.isfinite(z), z, 0) ** 2)
    z[~np.isfinite(z) | (z > reach_m)] = np.nan
    return z.reshape(XTION.height, XTION.width).astype(np.float32)


def edge_at(edge: DropEdge, bearing_deg: float) -> float:
    return float(edge.ranges_m[int(round((bearing_deg - BEARING_MIN_DEG) / BEARING_STEP_DEG))])


def test_a_dock_edge_is_found_where_the_floor_ends_and_extended_along_its_line():
    depth = render(GroundSteps((2.5, 0.0), 0.0, (0.0,), (-0.8,)))   # 0.8 m down, 2.5 m ahead
    edge = find_drops(depth, XTION, PLANE)
    # seen over the depth camera's width
    assert edge.any and edge.seen.sum() >= 40
    assert edge_at(edge, 0.0) == pytest.approx(2.5, abs=0.08)
    # Beyond the depth camera's view the straight edge goes on: 60 deg off, it is 2.5 / cos 60
    # away.
    assert not edge.seen[int(round((60 - BEARING_MIN_DEG) / BEARING_STEP_DEG))]
    assert edge_at(edge, 60.0) == pytest.approx(5.0, abs=0.25)
    assert edge.beyond(np.array([3.0, 2.0]), np.array([0.0, 0.0])).tolist() == [True, False]


def test_without_returns_past_the_range_a_dock_gives_no_evidence():
    """
    Past a 0.8 m drop the yard is 4.5 m away and more.

    Cut at a 4 m range, depth holds only floor.
    """
    depth = render(GroundSteps((2.5, 0.0), 0.0, (0.0,), (-0.8,)), reach_m=4.0)
    assert not find_drops(depth, XTION, PLANE).any


def test_a_kerb_met_at_an_angle():
    # 0.15 m down; the kerb's line is 2.2 m from the feet, its normal 30 deg to the right of ahead.
    yaw = math.radians(-30)
    depth = render(GroundSteps((2.2 * math.cos(yaw), 2.2 * math.sin(yaw)), yaw, (0.0,), (-0.15,)))
    edge = find_drops(depth, XTION, PLANE)
    for bearing in (-20.0, 0.0, 15.0):
        assert edge_at(edge, bearing) == pytest.approx(
            2.2 / math.cos(math.radians(bearing) - yaw), abs=0.1
        )


def test_stairs_going_down_stop_at_their_first_edge():
    depth = render(GroundSteps.stairs((2.4, 0.0), 0.0, steps=6, rise_m=0.17, tread_m=0.29))
    edge = find_drops(depth, XTION, PLANE)
    assert edge_at(edge, 0.0) == pytest.approx(2.4, abs=0.08)
    assert edge_at(edge, -15.0) == pytest.approx(2.4 / math.cos(math.radians(15)), abs=0.1)


def test_a_dark_patch_or_no_returns_is_no_drop():
    """Black carpet or sunlight: no returns where the floor is; a drop needs returns from below."""
    flat = render(None)
    assert not find_drops(flat, XTION, PLANE).any
    patch = flat.copy()
    patch[60:200, 100:500] = np.nan        # a dark mat 2.5-3.5 m ahead
    assert not find_drops(patch, XTION, PLANE).any
    far = flat.copy()
    far[:240] = np.nan                     # nothing beyond ~2 m (sunlight)
    assert not find_drops(far, XTION, PLANE).any


def test_stray_returns_below_the_plane_and_noise_are_no_drop():
    noisy = render(None, noise=0.004, seed=3)
    rng = np.random.default_rng(4)
    rows, cols = rng.integers(0, 240, 12), rng.integers(0, 640, 12)
    noisy[rows, cols] = 6.0                # a dozen stray far returns (multipath, speckle)
    assert not find_drops(noisy, XTION, PLANE).any


def test_switched_off_or_without_a_plane_there_is_none():
    depth = render(GroundSteps((2.5, 0.0), 0.0, (0.0,), (-0.8,)))
    assert not find_drops(depth, XTION, None).any
    assert not find_drops(depth, XTION, PLANE, options=DropOptions(enabled=False)).any


def test_the_drops_message_round_trips():
    edge = find_drops(render(GroundSteps((2.5, 0.0), 0.0, (0.0,), (-0.8,))), XTION, PLANE)
    back = scan_to_drops(drops_to_scan(edge, 123, types=ROSBAGS))
    assert np.array_equal(back.ranges_m, edge.ranges_m) and np.array_equal(back.seen, edge.seen)
    # no plane: NaN, read as no drop
    none = scan_to_drops(drops_to_scan(None, 123, types=ROSBAGS))
    assert not none.any

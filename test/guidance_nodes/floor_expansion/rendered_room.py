# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A rendered room for stage 2's tests.

A tiled floor, walls, the wearer, a box or a table (no rclpy).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.floor_plane import FloorEstimator
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.rig import Rig
import numpy as np


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle: points with p[axis] == value in [lo, hi] (world frame, z up)."""

    axis: int
    value: float
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    bgr: tuple[int, int, int]
    floor: bool = False
    table: bool = False       # the floor under it is seen but not walkable


BOX_XY = ((1.2, 0.3), (1.6, 0.8))      # footprint of the box, or of the table top
TABLE_XY = ((0.8, 0.1), (1.4, 0.7))   # inside the depth camera's view


def _cuboid(lo, hi, bgr, *, table: bool = False) -> list[Rect]:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    faces = []
    for axis in range(3):
        for value in (lo[axis], hi[axis]):
            a, b = lo.copy(), hi.copy()
            a[axis] = b[axis] = value
            faces.append(Rect(axis, float(value), tuple(a), tuple(b), bgr, table=table))
    return faces


def room_scene(*, box_bgr=(60, 60, 180), table: bool = False) -> list[Rect]:
    """
    Build a room 3 m wide, 6 m deep.

    Beige tiled floor, blue side walls, a green end wall, the wearer, and a red box standing on the
    floor or a dark table top (legless) 0.7 m above it.
    """
    big = 50.0
    scene = [Rect(2, 0.0, (-big, -1.5, 0), (6, 1.5, 0), (120, 160, 190), floor=True),
             Rect(1, 1.5, (-big, 1.5, 0), (6, 1.5, 3), (200, 120, 60)),
             Rect(1, -1.5, (-big, -1.5, 0), (6, -1.5, 3), (190, 110, 70)),
             Rect(0, 6.0, (6, -1.5, 0), (6, 1.5, 3), (90, 150, 90))]
    # The wearer, whose body the chest-mounted fisheye sees at the bottom of its image circle.
    scene += _cuboid((-0.32, -0.14, 0.0), (-0.07, 0.14, 1.5), (70, 55, 45))
    if table:
        (x0, y0), (x1, y1) = TABLE_XY
        return scene + _cuboid((x0, y0, 0.66), (x1, y1, 0.7), (40, 50, 70), table=True)
    (x0, y0), (x1, y1) = BOX_XY
    return scene + _cuboid((x0, y0, 0.0), (x1, y1, 0.5), box_bgr)


def camera_to_world(pitch_deg: float, height_m: float) -> np.ndarray:
    """T_world_depth: the depth camera at height_m, pitched down, looking along world +x."""
    p = math.radians(pitch_deg)
    z = np.array([math.cos(p), 0.0, -math.sin(p)])
    x = np.array([0.0, -1.0, 0.0])
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
    T[:3, 3] = (0.0, 0.0, height_m)
    return T


def _cast(origin: np.ndarray, dirs: np.ndarray,
          scene: list[Rect]) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit distance and rectangle index of each ray (inf, -1 when nothing is hit)."""
    t_best = np.full(len(dirs), np.inf)
    index = np.full(len(dirs), -1)
    for k, r in enumerate(scene):
        with np.errstate(divide='ignore', invalid='ignore'):
            t = (r.value - origin[r.axis]) / dirs[:, r.axis]
            hit = origin + t[:, None] * dirs
            inside = (t > 1e-6) & np.all((hit >= np.array(r.lo) - 1e-9)
                                         & (hit <= np.array(r.hi) + 1e-9), axis=1)
        better = inside & (t < t_best)
        t_best[better], index[better] = t[better], k
    return t_best, index


@dataclass
class Rendered:
    depth_m: np.ndarray
    bgr: np.ndarray
    truth: np.ndarray          # walkable floor seen by each fisheye pixel
    plane: FloorPlane          # true floor, depth frame
    under_table: np.ndarray    # fisheye pixels whose ray meets the floor under the table


def render(rig: Rig, scene: list[Rect], *, pitch_deg=45.0, height_m=1.3, seed=0) -> Rendered:
    T_world_depth = camera_to_world(pitch_deg, height_m)
    T_world_fisheye = T_world_depth @ invert_transform(rig.T_fisheye_depth)
    dm, fm = depth_model(rig.depth), fisheye_model(rig.fisheye)
    rays_d, _ = dm.pixel_rays()
    t, _ = _cast(T_world_depth[:3, 3],
                 rays_d.reshape(-1, 3).astype(float) @ T_world_depth[:3, :3].T, scene)
    depth = (t * rays_d.reshape(-1, 3)[:, 2]).reshape(dm.height, dm.width).astype(np.float32)
    depth[~np.isfinite(depth) | (depth > rig.depth.max_range)] = np.nan
    rays_f, valid = fm.pixel_rays()
    dirs = np.nan_to_num(rays_f.reshape(-1, 3).astype(float)) @ T_world_fisheye[:3, :3].T
    t, index = _cast(T_world_fisheye[:3, 3], dirs, scene)
    index[~valid.ravel()] = -2
    with np.errstate(invalid='ignore'):
        hit = T_world_fisheye[:3, 3] + np.where(np.isfinite(t), t, 0.0)[:, None] * dirs
    # [-2] outside, [-1] sky
    colours = np.array([r.bgr for r in scene] + [(0, 0, 0), (230, 230, 230)], np.float32)
    image = colours[index]
    on_floor = np.isin(index, [k for k, r in enumerate(scene) if r.floor])
    tiles = (np.floor(hit[:, 0] / 0.5) + np.floor(hit[:, 1] / 0.5)) % 2
    image[on_floor] *= (0.92 + 0.12 * tiles[on_floor])[:, None]
    image[index >= 0] += np.random.default_rng(seed).normal(0, 5.0, (np.count_nonzero(index >= 0),
                                                                     3))
    under_table = np.zeros(len(index), bool)
    for r in (r for r in scene if r.table):
        under_table |= on_floor & np.all((hit[:, :2] >= np.array(r.lo[:2]))
                                         & (hit[:, :2] <= np.array(r.hi[:2])), axis=1)
    shape = (fm.height, fm.width)
    plane = FloorPlane.from_coefficients(*T_world_depth[2, :3], T_world_depth[2, 3])
    return Rendered(depth_m=depth, bgr=np.clip(image, 0,
                                               255).astype(np.uint8).reshape(shape + (3,)),
                    truth=(on_floor & ~under_table).reshape(shape), plane=plane,
                    under_table=under_table.reshape(shape))


def stage1(rig: Rig, depth_m: np.ndarray):
    """Stage 1 on a rendered depth image (its plane must be found)."""
    result = FloorEstimator(depth_model(rig.depth)).process(depth_m, stamp_ns=1)
    assert result.plane is not None, result.reason
    return result


def precision_recall(mask: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    """P and R of a floor mask against the true floor."""
    hit = np.count_nonzero(mask & truth)
    return hit / max(np.count_nonzero(mask), 1), hit / max(np.count_nonzero(truth), 1)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
What the depth camera tells stage 2, on the working grid.

The seed, obstacles, the hidden floor, A1.

The hidden floor includes what lies past a drop edge (floor_drops: stairs down, a kerb, a platform
edge): the fisheye sees the lower level in the floor's colour, but it is not floor from here.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import time

import cv2
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.working_grid import to_working_pixels
from guidance_nodes.floor_expansion.working_grid import WorkingGrid
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.geometry.plane_area import pinhole_floor_area_m2
from guidance_nodes.rig import Rig
import numpy as np

# A ray this close to parallel with the floor (|n . v| below it) is taken to miss it.
PARALLEL_COS = 1e-6
# Fisheye rays that meet the floor this obliquely or less are not looked up in the depth image.
GRAZING_COS = 1e-3
# Floor points nearer than this to the depth camera's image plane project nowhere.
MIN_DEPTH_M = 1e-3
# The camera sits on the wearer's chest: the body's radius stays this much short of reaching it.
BODY_CLEARANCE_M = 0.01
# The wearer's silhouette is coarse: computed on every 4th working pixel and scaled up.
BODY_STEP_PX = 4
# Where the floor drops away: computed on every 2nd working pixel and scaled up.
DROP_STEP_PX = 2


@dataclass(frozen=True)
class DepthEvidence:
    """
    What the depth camera tells stage 2, at working resolution.

    FloorExpander.depth_evidence makes it.
    """

    plane: FloorPlane                   # depth frame
    seeds: np.ndarray                   # (h, w) bool: the depth floor seen by the fisheye
    seen: np.ndarray                    # (h, w) bool: obstacles seen
    # (h, w) bool: floor under obstacles, the wearer's body, past a drop
    hidden: np.ndarray
    a1_m2: float                        # floor area from depth alone
    seed_ms: float = 0.0


def depth_floor_points(depth_mask: np.ndarray, model: PinholeModel, plane: FloorPlane,
                       stride_px: int) -> np.ndarray:
    """
    Return 3-D points (N, 3) of the depth floor mask's pixels, rays cast onto the plane.

    In the depth frame.
    """
    mask = depth_mask[::stride_px, ::stride_px].astype(bool)
    rows, cols = np.nonzero(mask)
    x = (cols * stride_px - model.cx) / model.fx
    y = (rows * stride_px - model.cy) / model.fy
    rays = np.stack([x, y, np.ones_like(x)], axis=1)
    cos_n = rays @ plane.normal
    hit = cos_n < -PARALLEL_COS
    return rays[hit] * (plane.offset / -cos_n[hit])[:, None]


def seed_mask(depth_mask: np.ndarray, depth: PinholeModel, plane: FloorPlane, rig: Rig,
              model: CameraModel,
              grid: WorkingGrid, *, coarse_stride_px: int = 8) -> np.ndarray:
    """
    Return the fisheye pixels whose floor point the depth camera sees as floor.

    A mask at working resolution.

    Each working pixel's ray is cast onto the plane and the point projected into the depth
    image, where the depth floor mask is read (an inverse mapping: every pixel is decided once,
    with no gaps between sparse forward-projected points far away). Only pixels in the box where
    a coarse forward projection of the mask lands are computed.
    """
    out = np.zeros(grid.shape, bool)
    coarse = depth_floor_points(depth_mask, depth, plane, coarse_stride_px)
    if len(coarse) == 0:
        return out
    rc = to_working_pixels(transform_points(rig.T_fisheye_depth, coarse), model, grid)
    if len(rc) == 0:
        return out
    # A coarse sample stands for coarse_stride_px depth pixels around it; a margin covers them.
    margin = coarse_stride_px
    h, w = grid.shape
    r0, c0 = np.maximum(rc.min(axis=0) - margin, 0)
    r1, c1 = np.minimum(rc.max(axis=0) + margin + 1, (h, w))
    x, y, z = (r[r0:r1, c0:c1] for r in grid.rays)
    plane_f = plane.transformed(rig.T_fisheye_depth)
    n = plane_f.normal.astype(np.float32)
    cos_n = x * n[0] + y * n[1] + z * n[2]
    ok = grid.valid[r0:r1, c0:c1] & (cos_n < -GRAZING_COS)
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.float32(plane_f.offset) / -cos_n
    # p_depth = R^T (t v - t_fd): the floor point in the depth frame. transform_points and
    # PinholeModel.project written out over the box in float32 (same pixels; 1.8 ms instead of
    # 3.4 ms per frame through the float64 (N, 3) helpers).
    R = rig.T_fisheye_depth[:3, :3].astype(np.float32)
    o = -(R.T @ rig.T_fisheye_depth[:3, 3]).astype(np.float32)
    px = t * (R[0, 0] * x + R[1, 0] * y + R[2, 0] * z) + o[0]
    py = t * (R[0, 1] * x + R[1, 1] * y + R[2, 1] * z) + o[1]
    pz = t * (R[0, 2] * x + R[1, 2] * y + R[2, 2] * z) + o[2]
    ok &= pz > MIN_DEPTH_M
    with np.errstate(divide='ignore', invalid='ignore'):
        u = np.rint(depth.fx * px / pz + depth.cx)
        v = np.rint(depth.fy * py / pz + depth.cy)
    ok &= (u >= 0) & (u <= depth.width - 1) & (v >= 0) & (v <= depth.height - 1)
    hit = np.zeros(ok.shape, bool)
    hit[ok] = depth_mask[v[ok].astype(np.intp), u[ok].astype(np.intp)] != 0
    out[r0:r1, c0:c1] = hit
    # Close the small gaps the depth mask's own noise leaves.
    return cv2.morphologyEx(out.view(np.uint8), cv2.MORPH_CLOSE,
                            np.ones((3, 3), np.uint8)).astype(bool)


def _rasterise(points_fisheye: np.ndarray, model: CameraModel, grid: WorkingGrid,
               dilate_px: int) -> np.ndarray:
    out = np.zeros(grid.shape, np.uint8)
    if len(points_fisheye):
        rc = to_working_pixels(points_fisheye, model, grid)
        out[rc[:, 0], rc[:, 1]] = 1
    if dilate_px > 0:
        out = cv2.dilate(out, np.ones((2 * dilate_px + 1, 2 * dilate_px + 1), np.uint8))
    return out.astype(bool)


def obstacle_masks(obstacle_points: np.ndarray | None, plane: FloorPlane, rig: Rig,
                   model: CameraModel,
                   grid: WorkingGrid, dilate_px: int, *,
                   min_height_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """
    Return working pixels where obstacle points are seen, and the floor under them.

    The obstacle points are in the depth frame, above the floor.

    The first: an obstacle is not floor, and the floor it hides from the fisheye (lower than
    the depth camera) cannot seed. The second: the points dropped vertically onto the plane,
    the floor under a table that is seen but not walkable (the paper's Discussion).
    """
    if obstacle_points is None or len(obstacle_points) == 0:
        return np.zeros(grid.shape, bool), np.zeros(grid.shape, bool)
    p = np.asarray(obstacle_points, dtype=np.float64)
    p = p[np.all(np.isfinite(p), axis=1)]
    height = plane.signed_distance(p)
    if min_height_m > 0:
        # Floor noise or a slightly tilted plane lifts far floor points just over stage 1's
        # threshold: a band of such points would cut the floor in two.
        keep = np.abs(height) >= min_height_m
        p, height = p[keep], height[keep]
    feet = p - np.outer(height, plane.normal)
    seen = _rasterise(transform_points(rig.T_fisheye_depth, p), model, grid, dilate_px)
    under = _rasterise(transform_points(rig.T_fisheye_depth, feet), model, grid, dilate_px)
    return seen, under


def wearer_body(grid: WorkingGrid, T_footprint_fisheye: np.ndarray, *, radius_m: float,
                offset_m: float,
                step: int = BODY_STEP_PX) -> np.ndarray:
    """
    Working pixels that see the wearer.

    A vertical cylinder offset_m behind the camera's foot point.

    The rig hangs on the chest, so rays going backwards and down meet the wearer's torso and
    legs before the floor; their floor is hidden. Computed on every step-th working pixel
    (the silhouette is coarse) and scaled back up.
    """
    if radius_m <= 0:
        return np.zeros(grid.shape, bool)
    R, o = T_footprint_fisheye[:3, :3], T_footprint_fisheye[:3, 3]
    x, y, z = (r[::step, ::step] for r in grid.rays)
    dx, dy, dz = (R[i, 0] * x + R[i, 1] * y + R[i, 2] * z for i in range(3))
    ox, oy = o[0] + offset_m, o[1]   # cylinder axis through (-offset_m, 0)
    # The camera sits on the wearer's chest: never inside the body, at most on its surface.
    radius = min(radius_m, math.hypot(ox, oy) - BODY_CLEARANCE_M)
    a = dx * dx + dy * dy
    b = 2.0 * (ox * dx + oy * dy)
    c = ox * ox + oy * oy - radius * radius
    with np.errstate(invalid='ignore', divide='ignore'):
        t = (-b - np.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
        hit = (t > 0) & (o[2] + t * dz >= 0.0)
    small = (hit & grid.valid[::step, ::step]).view(np.uint8)
    h, w = grid.shape
    return cv2.resize(small, (w, h), interpolation=cv2.INTER_NEAREST).astype(bool)


def past_drop(grid: WorkingGrid, T_footprint_fisheye: np.ndarray, drops: DropEdge
              | None) -> np.ndarray:
    """
    Return working pixels whose ray meets the floor plane at or past a drop edge.

    The drop edge is given in user_footprint bearings.

    The ray goes over the edge and on to the lower level, which is not walkable from here; a pixel
    that sees something standing before the edge is cut too, and it is no floor anyway.
    """
    if drops is None or not drops.any:
        return np.zeros(grid.shape, bool)
    R, o = T_footprint_fisheye[:3, :3].astype(np.float32), T_footprint_fisheye[:3, 3].astype(
        np.float32
    )
    # Every DROP_STEP_PX-th working pixel, scaled back up: the edge lands within a working pixel.
    x, y, z = (r[::DROP_STEP_PX, ::DROP_STEP_PX] for r in grid.rays)
    # the ray's vertical component in user_footprint
    dz = R[2, 0] * x + R[2, 1] * y + R[2, 2] * z
    down = grid.valid[::DROP_STEP_PX, ::DROP_STEP_PX] & (dz < -GRAZING_COS)
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.where(down, o[2] / -dz, np.float32(0))
    fx = o[0] + t * (R[0, 0] * x + R[0, 1] * y + R[0, 2] * z)
    fy = o[1] + t * (R[1, 0] * x + R[1, 1] * y + R[1, 2] * z)
    small = (down & drops.beyond(fx, fy)).view(np.uint8)
    h, w = grid.shape
    return cv2.resize(small, (w, h), interpolation=cv2.INTER_NEAREST).astype(bool)


def depth_evidence(plane: FloorPlane | None, depth_mask: np.ndarray | None,
                   obstacle_points: np.ndarray | None,
                   *, rig: Rig, depth: PinholeModel, model: CameraModel, grid: WorkingGrid,
                   options: ExpansionOptions, drops: DropEdge
                   | None = None) -> DepthEvidence | Failure:
    """
    Put the depth outputs on the working grid, or tell why they are no use.

    The outputs: the plane, the floor mask, the obstacle points (depth frame) and the drop edge.
    """
    if plane is None:
        return Failure(Reason.NO_PLANE, 'no floor plane for this capture')
    depth_shape = (depth.height, depth.width)
    if depth_mask is None or depth_mask.shape != depth_shape:
        got = None if depth_mask is None else depth_mask.shape
        return Failure(Reason.BAD_DEPTH_MASK,
                       f'depth floor mask is {got}, the rig says {depth_shape}')
    t0 = time.perf_counter()
    nf = options.not_floor
    a1 = pinhole_floor_area_m2(depth_mask, depth, plane, max_range_m=options.areas.max_distance_m,
                               stride_px=options.areas.stride_px)
    seeds = seed_mask(depth_mask, depth, plane, rig, model, grid,
                      coarse_stride_px=options.seed.stride_px)
    seen, under = obstacle_masks(obstacle_points, plane, rig, model, grid, nf.obstacle_dilate_px,
                                 min_height_m=nf.obstacle_min_height_m)
    T_footprint_fisheye = invert_transform(rig.T_fisheye_depth @ footprint_transform(plane))
    body = wearer_body(grid, T_footprint_fisheye, radius_m=nf.body_radius_m,
                       offset_m=nf.body_offset_m)
    hidden = under | body | past_drop(grid, T_footprint_fisheye, drops)
    seeds &= ~(seen | hidden)
    return DepthEvidence(plane=plane, seeds=seeds, seen=seen, hidden=hidden, a1_m2=a1,
                         seed_ms=(time.perf_counter() - t0) * 1e3)


__all__ = ['DepthEvidence', 'depth_evidence', 'depth_floor_points', 'obstacle_masks', 'past_drop',
           'seed_mask',
           'wearer_body']

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The rig's structured-light depth camera (an Xtion) in the simulator.

Depth is z along the optical axis with noise in disparity (sigma_z about 1.5e-3 z^2) and the
sensor's 1/8-pixel disparity steps, millimetre units, and no return (0) in the projector's
shadow, at depth edges, on dark, glassy or specular surfaces and outside [min_range, max_range].
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.rig import Rig
from guidance_nodes.sim import raycast
from guidance_nodes.sim.raycast import Hits
from guidance_nodes.sim.scene import Scene
from guidance_nodes.sim.sensors import hit_materials
from guidance_nodes.sim.sensors import subset_groups
from guidance_nodes.sim.sensors import tile_layout
import numpy as np

PROJECTOR_BASELINE_M = 0.075    # structured-light projector beside the IR camera (+x)
DISPARITY_SIGMA_PX = 0.064      # with f = 570 px and b = 7.5 cm: sigma_z = 1.5e-3 z^2
DISPARITY_STEP_PX = 0.125       # the sensor reports disparity in 1/8 pixel


@dataclass
class DepthFrame:
    depth_units: np.ndarray  # (H, W) uint16, depth_scale units, 0 = no return
    z_true_m: np.ndarray     # (H, W) float32 noiseless z (NaN where nothing is hit)
    hits: Hits               # in the order of pixels_vu
    pixels_vu: tuple[np.ndarray, np.ndarray]


def render_depth(scene: Scene, T_world_depth: np.ndarray, rig: Rig, *,
                 rng: np.random.Generator) -> DepthFrame:
    """
    Render the structured-light depth image.

    uint16 in units of rig.depth.depth_scale, 0 = no return.
    """
    intr = rig.depth
    model = depth_model(intr)
    rays_cam, valid = model.pixel_rays()
    H, W = rays_cam.shape[:2]
    vv, uu, sizes = tile_layout(valid)
    R, origin = T_world_depth[:3, :3].astype(np.float32), T_world_depth[:3, 3].astype(np.float32)
    flat = rays_cam[vv, uu]
    directions = np.ascontiguousarray(flat @ R.T)
    hits = raycast.cast(scene, origin, directions, skip_kinds=('wearer',), group_sizes=sizes)
    z = (hits.t * flat[:, 2]).astype(np.float32)
    z_img = np.full((H, W), np.nan, np.float32)
    z_img[vv, uu] = np.where(np.isfinite(z), z, np.nan)
    z_true = z_img

    materials, mats = hit_materials(scene, hits)
    returns = np.array([m.depth_return for m in materials] + [False], bool)[mats]
    ir = np.array([m.ir_albedo for m in materials] + [0.0], np.float32)[mats]
    rho = np.array([m.reflectivity for m in materials] + [0.0], np.float32)[mats]
    cos_i = np.abs((hits.normal * directions).sum(axis=1))
    u = rng.random(len(z), dtype=np.float32)
    drop = ~returns | ~np.isfinite(z)
    drop |= u < np.clip((0.18 - ir) / 0.12, 0, 0.95)                    # dark surfaces
    drop |= cos_i < 0.17                                               # grazing (> 80 deg)
    drop |= (rho > 0.1) & (u < np.clip((0.5 - cos_i) * 2.5 * rho * 4, 0, 0.9))   # specular
    drop |= rng.random(len(z), dtype=np.float32) < scene.depth_speckle
    drop |= _projector_shadow(scene, T_world_depth, hits, sizes)
    drop_img = np.ones((H, W), bool)
    drop_img[vv, uu] = drop

    f = np.float32(intr.fx)
    b = np.float32(PROJECTOR_BASELINE_M)
    with np.errstate(divide='ignore', invalid='ignore'):
        disparity = f * b / z_true
    correlated = cv2.GaussianBlur(rng.standard_normal((H, W), dtype=np.float32), (0, 0), 3.0) * 3.0
    noise = DISPARITY_SIGMA_PX * (0.8 * rng.standard_normal((H, W), dtype=np.float32) + 0.6
                                  * correlated)
    disparity_q = np.round((disparity + noise) / DISPARITY_STEP_PX) * DISPARITY_STEP_PX
    with np.errstate(divide='ignore', invalid='ignore'):
        z_meas = f * b / disparity_q
    drop = drop_img | _edge_dropouts(z_true, rng)
    # An Xtion returns depth past the rig's max_range (where the floor stage stops trusting it);
    # a scene with depth_reach_m keeps those returns, as the drop cases do.
    drop |= (
        ~np.isfinite(z_meas) | (z_meas < intr.min_range)
        | (z_meas > max(intr.max_range, scene.depth_reach_m)))
    units = np.where(drop, 0, np.rint(z_meas / intr.depth_scale))
    depth_units = np.clip(units, 0, 65535).astype(np.uint16)
    return DepthFrame(depth_units=depth_units, z_true_m=z_true, hits=hits, pixels_vu=(vv, uu))


def _projector_shadow(scene: Scene, T_world_depth: np.ndarray, hits: Hits,
                      group_sizes: np.ndarray) -> np.ndarray:
    """Points the projector (beside the IR camera) cannot light: no pattern, no depth."""
    projector = (T_world_depth[:3, :3] @ np.array([PROJECTOR_BASELINE_M, 0, 0])
                 + T_world_depth[:3, 3])
    rows = np.flatnonzero(np.isfinite(hits.t))
    out = np.zeros(len(hits.t), bool)
    if not len(rows):
        return out
    delta = hits.points[rows] - projector.astype(np.float32)
    dist = np.linalg.norm(delta, axis=1)
    blocked = raycast.occluded(scene, projector.astype(np.float32), delta / dist[:, None],
                               (dist - 0.02).astype(np.float32), skip_kinds=('wearer',),
                               group_sizes=subset_groups(group_sizes, rows))
    out[rows] = blocked
    return out


def _edge_dropouts(z_true: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Pixels next to a depth jump lose their return half of the time (1-2 px wide)."""
    z = np.nan_to_num(z_true, nan=0.0)
    zmax = cv2.dilate(z, np.ones((3, 3), np.uint8))
    zmin = cv2.erode(np.where(z > 0, z, 1e3).astype(np.float32), np.ones((3, 3), np.uint8))
    jump = (zmax - zmin) > 0.05 * np.maximum(z, 0.3)
    wide = cv2.dilate(jump.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    return (jump & (rng.random(z.shape) < 0.7)) | (wide & (rng.random(z.shape) < 0.25))

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The rig's fisheye colour camera, and what both sensors share (the tile layout, hit materials).

Ray cast every pixel of the model's image circle, shade (ambient, point and
directional lights with distance falloff, shadows toward the lights, Blinn-Phong highlights,
mirrored reflections on polished floors, emissive windows, sky), then the camera: exposure,
vignetting, saturation, gamma, slight blur, noise; black outside the image circle.
Shadows and reflections are cast for every second pixel and interpolated (penumbra-like).
The depth camera is in ``depth_sensor``.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.rig import Rig
from guidance_nodes.sim import raycast
from guidance_nodes.sim.raycast import FLOOR
from guidance_nodes.sim.raycast import Hits
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
from guidance_nodes.sim.textures import albedo
import numpy as np

_SHADOW_BIAS_M = 2e-3
_SUN_OFFSET_M = 80.0            # parallel sun rays start this far up-sun of each point


@dataclass
class FisheyeFrame:
    bgr: np.ndarray          # (H, W, 3) uint8
    hits: Hits               # one entry per valid pixel, in the order of pixels_vu
    pixels_vu: tuple[np.ndarray, np.ndarray]   # rows and columns of the valid pixels
    valid: np.ndarray        # (H, W) bool, inside the image circle
    rays_world: np.ndarray   # (M, 3) the valid pixels' rays in the world frame
    origin: np.ndarray       # (3,) camera centre in the world


_LAYOUTS: dict = {}
TILE_PX = 16
_GAMMA_LUT = (np.linspace(0, 1, 4096, dtype=np.float32) ** np.float32(1 / 2.2)
              * 255).astype(np.float32)


def tile_layout(valid: np.ndarray, tile_px: int = TILE_PX) -> tuple[np.ndarray, np.ndarray,
                                                                    np.ndarray]:
    """
    Rows, columns of the valid pixels ordered tile by tile, and the pixel count of each tile.

    Casting rays in this order lets the ray caster cull whole tiles (raycast group_sizes).
    """
    key = (valid.shape, valid.tobytes().__hash__(), tile_px)
    if key not in _LAYOUTS:
        vv, uu = np.nonzero(valid)
        tiles_per_row = (valid.shape[1] + tile_px - 1) // tile_px
        tile = (vv // tile_px) * tiles_per_row + uu // tile_px
        order = np.argsort(tile, kind='stable')
        _ids, sizes = np.unique(tile[order], return_counts=True)
        _LAYOUTS[key] = (vv[order], uu[order], sizes)
    return _LAYOUTS[key]


# --------------------------------------------------------------------------- materials

def material_table(scene: Scene) -> tuple[list[Material], dict[Material, int], np.ndarray]:
    """Distinct materials (floor first, then decals, then solids), their ids, each solid's id."""
    materials: list[Material] = []
    ids: dict[Material, int] = {}
    for m in [scene.floor_material, *(d.material for d in scene.decals),
              *(s.material for s in scene.solids)]:
        if m not in ids:
            ids[m] = len(materials)
            materials.append(m)
    solid_ids = np.array([ids[s.material] for s in scene.solids], np.int32)
    return materials, ids, solid_ids


def hit_materials(scene: Scene, hits: Hits) -> tuple[list[Material], np.ndarray]:
    """Material id per ray (-1 for nothing); floor decals override the floor material."""
    materials, ids, solid_ids = material_table(scene)
    mat = np.full(len(hits.t), -1, np.int32)
    solid = hits.index > 0
    mat[solid] = solid_ids[hits.index[solid] - 1]
    floor = np.flatnonzero(hits.index == FLOOR)
    mat[floor] = 0
    if len(floor) and scene.decals:
        xy = hits.points[floor, :2]
        for decal in scene.decals:
            c, s = np.cos(decal.yaw_rad), np.sin(decal.yaw_rad)
            d = xy - np.asarray(decal.centre_xy, np.float32)
            lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
            inside = (np.abs(lx) <= decal.half_size_xy[0]) & (np.abs(ly) <= decal.half_size_xy[1])
            mat[floor[inside]] = ids[decal.material]
    return materials, mat


# --------------------------------------------------------------------------- shading

def subset_groups(group_sizes: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Group sizes of a sorted subset of tile-ordered rays (empty groups dropped)."""
    group_of = np.repeat(np.arange(len(group_sizes)), group_sizes)
    counts = np.bincount(group_of[rows], minlength=len(group_sizes))
    return counts[counts > 0]


def _shadow_factors(scene: Scene, hits: Hits, rows: np.ndarray,
                    group_sizes: np.ndarray) -> list[np.ndarray]:
    """
    1 = lit, 0 = shadowed, per shadow-casting light, for the hits at rows.

    Shadow rays are cast from a point light toward the points (all rays share an origin) or,
    for a directional light, as parallel rays ending at the points; either way the tile
    culling of the ray caster applies.
    """
    out = []
    p = hits.points[rows] + hits.normal[rows] * np.float32(_SHADOW_BIAS_M)
    n = hits.normal[rows]
    groups = subset_groups(group_sizes, rows)
    for light in scene.lighting.lights:
        if not light.shadows:
            out.append(np.ones(len(rows), np.float32))
            continue
        if light.kind == 'directional':
            # Parallel rays from a plane well above the scene down to each point.
            d = np.asarray(light.direction, np.float32)
            d = d / np.linalg.norm(d)
            facing = n @ d < 0
            blocked = raycast.occluded(scene, p - d * np.float32(_SUN_OFFSET_M), d,
                                       np.full(len(rows), _SUN_OFFSET_M - 0.01, np.float32),
                                       skip_kinds=('window_pane',), group_sizes=groups)
        else:
            source = np.asarray(light.position, np.float32)
            delta = p - source
            dist = np.linalg.norm(delta, axis=1)
            dirs = delta / np.maximum(dist, 1e-6)[:, None]
            facing = (dirs * n).sum(axis=1) < 0
            blocked = raycast.occluded(scene, source, dirs, (dist - 0.01).astype(np.float32),
                                       skip_kinds=('window_pane',), group_sizes=groups)
        out.append((facing & ~blocked).astype(np.float32))
    return out


def _direct_light(scene: Scene, points, normals, view, mats, materials, shadows=None, *,
                  specular: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Irradiance (N, 3) (ambient + lights, shadowed) and Blinn-Phong highlights (N, 3)."""
    lighting = scene.lighting
    n = len(points)
    px, py, pz = (np.ascontiguousarray(points[:, i]) for i in range(3))
    nx, ny, nz = (np.ascontiguousarray(normals[:, i]) for i in range(3))
    hemi = np.float32(0.7) + np.float32(0.3) * np.clip(nz, -1, 1)
    diffuse = hemi[:, None] * np.asarray(lighting.ambient_bgr, np.float32)[None, :]
    spec = np.zeros((n, 3), np.float32)
    ks = np.array([m.specular for m in materials] + [0.0], np.float32)[mats]
    glossy = np.flatnonzero(ks > 0) if specular else np.zeros(0, np.int64)
    shin = np.array([m.shininess for m in materials] + [1.0], np.float32)[mats[glossy]]
    for k, light in enumerate(lighting.lights):
        if light.kind == 'directional':
            to_light = -np.asarray(light.direction, np.float32)
            to_light = to_light / np.linalg.norm(to_light)
            lx, ly, lz = (np.full(n, v, np.float32) for v in to_light)
            power = np.full(n, np.float32(light.intensity))
        else:
            lx, ly, lz = (np.float32(light.position[i]) - c for i, c in enumerate((px, py, pz)))
            d2 = lx * lx + ly * ly + lz * lz
            inv = 1 / np.sqrt(np.maximum(d2, np.float32(1e-12)))
            lx, ly, lz = lx * inv, ly * inv, lz * inv
            power = np.float32(light.intensity) / (1 + d2 / np.float32(light.falloff_m ** 2))
        ndl = np.maximum(nx * lx + ny * ly + nz * lz, 0)
        if shadows is not None:
            power = power * shadows[k]
        colour = np.asarray(light.colour_bgr, np.float32)[None, :]
        diffuse += (power * ndl)[:, None] * colour
        if len(glossy):
            hx, hy, hz = lx[glossy] + view[glossy,
                                           0], ly[glossy] + view[glossy,
                                                                 1], lz[glossy] + view[glossy, 2]
            norm = np.sqrt(hx * hx + hy * hy + hz * hz) + np.float32(1e-6)
            ndh = np.clip((nx[glossy] * hx + ny[glossy] * hy + nz[glossy] * hz) / norm, 0, 1)
            w = ks[glossy] * power[glossy] * (ndl[glossy] > 0) * ndh ** shin
            spec[glossy] += w[:, None] * colour
    if lighting.dark_regions:
        f = lighting.region_factor(points)[:, None]
        diffuse *= f
        spec *= f
    return diffuse, spec


def _sky(scene: Scene, directions: np.ndarray) -> np.ndarray:
    sky = np.asarray(scene.lighting.sky_bgr, np.float32)
    elevation = np.clip(directions[:, 2], 0, 1)
    horizon = np.array([1.0, 1.0, 1.0], np.float32) * sky.max()
    w = (1 - elevation) ** 3
    return sky[None, :] * (1 - w)[:, None] + horizon[None, :] * w[:, None]


def _footprints(hits: Hits, directions: np.ndarray, pixel_rad: float) -> np.ndarray:
    cos_inc = np.abs((hits.normal * directions).sum(axis=1))
    return np.where(np.isfinite(hits.t), hits.t
                    * np.float32(pixel_rad) / np.maximum(cos_inc, 0.05),
                    np.float32(1.0)).astype(np.float32)


def radiance(scene: Scene, hits: Hits, directions: np.ndarray, *, pixel_rad: float,
             shadows: list[np.ndarray] | None, specular: bool = True) -> np.ndarray:
    """Linear BGR radiance toward the camera for each ray (N, 3)."""
    materials, mats = hit_materials(scene, hits)
    n = len(hits.t)
    colour = np.zeros((n, 3), np.float32)
    fp = _footprints(hits, directions, pixel_rad)
    alb = np.zeros((n, 3), np.float32)
    emissive = np.zeros(n, np.float32)
    for m_id, material in enumerate(materials):
        rows = np.flatnonzero(mats == m_id)
        if len(rows):
            alb[rows] = albedo(material, hits.uv[rows], fp[rows])
            emissive[rows] = material.emissive
    hit = mats >= 0
    rows = np.flatnonzero(hit)
    if len(rows):
        sh = None if shadows is None else [s[rows] for s in shadows]
        diff, spec = _direct_light(scene, hits.points[rows], hits.normal[rows], -directions[rows],
                                   mats[rows], materials, sh, specular=specular)
        colour[rows] = alb[rows] * diff + spec + alb[rows] * emissive[rows, None]
    sky = np.flatnonzero(~hit)
    if len(sky):
        colour[sky] = _sky(scene, directions[sky])
    return colour


def _upsample(values: np.ndarray, sample_px: np.ndarray, shape: tuple[int, int], stride: int,
              default: float) -> np.ndarray:
    """Normalised bilinear upsampling of values (N, C) known at every stride-th pixel (u, v)."""
    h, w = (shape[0] + stride - 1) // stride, (shape[1] + stride - 1) // stride
    values = values.reshape(len(values), -1).astype(np.float32)
    chans = values.shape[1]
    acc = np.zeros((h, w, chans + 1), np.float32)
    r, c = sample_px[:, 1] // stride, sample_px[:, 0] // stride
    acc[r, c, :chans] = values
    acc[r, c, chans] = 1
    up = cv2.resize(acc, (shape[1], shape[0]), interpolation=cv2.INTER_LINEAR)
    up = up.reshape(shape[0], shape[1], chans + 1)
    weight = up[..., chans:]
    out = up[..., :chans] / np.maximum(weight, np.float32(1e-3))
    return np.where(weight > 1e-3, out, np.float32(default))


def render_fisheye(scene: Scene, T_world_fisheye: np.ndarray, rig: Rig, *,
                   rng: np.random.Generator,
                   stride: int = 2, blur_sigma_px: float = 0.7) -> FisheyeFrame:
    """
    Render the fisheye image of the scene from this pose.

    BGR uint8, black outside the circle.
    """
    model = fisheye_model(rig.fisheye)
    rays_cam, valid = model.pixel_rays()
    H, W = valid.shape
    vv, uu, sizes = tile_layout(valid)
    R, origin = T_world_fisheye[:3,
                                :3].astype(np.float32), T_world_fisheye[:3, 3].astype(np.float32)
    directions = np.ascontiguousarray(rays_cam[vv, uu] @ R.T)
    hits = raycast.cast(scene, origin, directions, group_sizes=sizes)
    pixel_rad = float(model.max_angle_rad / max(1.0, _circle_radius_px(model)))

    pixels = np.stack([uu, vv], axis=1)
    sub = np.flatnonzero((uu % stride == 0) & (vv % stride == 0))
    sub_hit = sub[np.isfinite(hits.t[sub])]
    shadows = None
    if any(light.shadows for light in scene.lighting.lights):
        factors = np.stack(_shadow_factors(scene, hits, sub_hit, sizes), axis=1)
        up = _upsample(factors, pixels[sub_hit], (H, W), stride, 1.0)[vv, uu]
        shadows = [np.ascontiguousarray(up[:, k]) for k in range(up.shape[1])]
    colour = radiance(scene, hits, directions, pixel_rad=pixel_rad, shadows=shadows)
    colour = _add_reflections(scene, hits, directions, colour, pixels, sub, (H, W), stride,
                              (vv, uu),
                              pixel_rad)

    image = np.zeros((H, W, 3), np.float32)
    image[vv, uu] = colour * (np.float32(scene.lighting.exposure)
                              * _vignette(model)[vv, uu])[:, None]
    # gamma through a lookup table (pow on 4 M values is slow)
    index = np.clip(image * 4095, 0, 4095).astype(np.int16)
    image = _GAMMA_LUT[index]
    image = cv2.GaussianBlur(image, (0, 0), blur_sigma_px)
    noise_sigma = scene.lighting.noise_sigma
    shot = np.sqrt(np.float32(noise_sigma ** 2) + np.float32(0.04 * noise_sigma) * image)
    image += shot * rng.standard_normal(image.shape, dtype=np.float32)
    bgr = np.clip(image + 0.5, 0, 255).astype(np.uint8)
    bgr[~valid] = 0
    return FisheyeFrame(bgr=bgr, hits=hits, pixels_vu=(vv, uu), valid=valid, rays_world=directions,
                        origin=origin)


_VIGNETTES: dict = {}


def _vignette(model) -> np.ndarray:
    """Lens fall-off toward the rim of the image circle (1 on the axis)."""
    if id(model) not in _VIGNETTES:
        rays, valid = model.pixel_rays()
        theta = np.arccos(np.clip(rays[..., 2], -1, 1))
        _VIGNETTES[id(model)] = np.where(valid, 1 - 0.45 * (theta / model.max_angle_rad) ** 2.5,
                                         0).astype(np.float32)
    return _VIGNETTES[id(model)]


def _circle_radius_px(model) -> float:
    fx = getattr(model, 'fx', None)
    if fx:
        return fx * model.max_angle_rad
    return 0.5 * min(model.width, model.height)


def _add_reflections(scene, hits, directions, colour, pixels, sub, shape, stride, pixels_vu,
                     pixel_rad):
    """Blend a glossy mirror image into reflective surfaces (Schlick's Fresnel weight)."""
    materials, mats = hit_materials(scene, hits)
    rho = np.array([m.reflectivity for m in materials] + [0.0], np.float32)[mats]
    if not (rho > 0).any():
        return colour
    rows = sub[rho[sub] > 0]
    n = hits.normal[rows]
    d = directions[rows]
    r = d - 2 * (d * n).sum(axis=1, keepdims=True) * n
    origins = hits.points[rows] + n * np.float32(_SHADOW_BIAS_M)
    bounce = raycast.cast(scene, origins, r, skip_kinds=('wearer',))
    reflected = radiance(scene, bounce, r, pixel_rad=pixel_rad * 4, shadows=None, specular=False)
    full = _upsample(reflected, pixels[rows], shape, stride, 0.0)
    full = cv2.GaussianBlur(full, (0, 0), 2.0)[pixels_vu]
    cos_i = np.clip(-(directions * hits.normal).sum(axis=1), 0, 1)
    fresnel = np.minimum(rho + (1 - rho) * (1 - cos_i) ** 5, 0.6) * (rho > 0)
    return colour * (1 - fresnel)[:, None] + full * fresnel[:, None]

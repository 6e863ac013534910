# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Procedural surface textures: albedo from a material and surface coordinates in metres.

Every texture is a pure function of (u, v) and a per-material seed, so that a surface looks
the same from every frame. Detail finer than a pixel's footprint on the surface is faded out
(grout lines, speckle) instead of being point-sampled, which would alias into moire.
"""
from __future__ import annotations

import zlib

from guidance_nodes.sim.scene import Material
import numpy as np

_U32 = np.uint32


def material_seed(material: Material) -> int:
    return zlib.crc32(material.name.encode()) & 0x7FFFFFFF


def _hash(ix: np.ndarray, iy: np.ndarray, seed: int) -> np.ndarray:
    """Integer lattice hash -> float32 in [0, 1)."""
    with np.errstate(over='ignore'):
        h = ix.astype(np.int64).astype(_U32) * _U32(374761393) + iy.astype(np.int64).astype(
            _U32
        ) * _U32(668265263)
        h = h + _U32(seed * 2654435761 & 0xFFFFFFFF)
        h = (h ^ (h >> _U32(13))) * _U32(1274126177)
        h = h ^ (h >> _U32(16))
    return (h >> _U32(8)).astype(np.float32) * np.float32(1.0 / (1 << 24))


def value_noise(u: np.ndarray, v: np.ndarray, scale_u: float, scale_v: float,
                seed: int) -> np.ndarray:
    """Smooth noise in [0, 1) with features of scale_u x scale_v metres."""
    x = u / np.float32(scale_u)
    y = v / np.float32(scale_v)
    ix, iy = np.floor(x), np.floor(y)
    fx, fy = x - ix, y - iy
    fx = fx * fx * (3 - 2 * fx)
    fy = fy * fy * (3 - 2 * fy)
    ix, iy = ix.astype(np.int64), iy.astype(np.int64)
    a, b = _hash(ix, iy, seed), _hash(ix + 1, iy, seed)
    c, d = _hash(ix, iy + 1, seed), _hash(ix + 1, iy + 1, seed)
    return (a + (b - a) * fx) + ((c + (d - c) * fx) - (a + (b - a) * fx)) * fy


def _fade(footprint_m: np.ndarray, feature_m: float) -> np.ndarray:
    """1 where a feature of this size is resolved, falling to 0 when pixels are 2x larger."""
    return np.clip(2.0 - footprint_m / np.float32(feature_m), 0, 1).astype(np.float32)


def fbm(u, v, footprint_m, *, scale_m: float, octaves: int, seed: int,
        aspect: float = 1.0) -> np.ndarray:
    """Fractal noise around 0 (about -0.5..0.5), octaves below the pixel footprint faded."""
    total = np.zeros_like(u, dtype=np.float32)
    amp, s = 1.0, scale_m
    norm = 0.0
    for k in range(octaves):
        w = _fade(footprint_m, s * min(1.0, aspect)) * np.float32(amp)
        total += w * (value_noise(u, v, s, s * aspect, seed + 101 * k) - 0.5)
        norm += amp
        amp *= 0.5
        s *= 0.5
    return total / np.float32(norm) * 2


def _lines(coord: np.ndarray, period_m: float, width_m: float,
           footprint_m: np.ndarray) -> np.ndarray:
    """
    Return the anti-aliased coverage in [0, 1] of lines width_m wide every period_m.

    Such lines are grout or plank gaps.
    """
    f = coord / np.float32(period_m)
    dist = np.abs(f - np.round(f)) * np.float32(period_m)          # metres to the nearest line
    fp = np.maximum(footprint_m, np.float32(1e-4))
    sharp = np.clip((np.float32(0.5 * width_m) + 0.5 * fp - dist) / fp, 0, 1)
    mean = np.float32(min(1.0, width_m / period_m))
    blend = np.clip(fp / np.float32(period_m), 0, 1)
    return sharp * (1 - blend) + mean * blend


def _square_wave(coord: np.ndarray, cell_m: float, footprint_m: np.ndarray) -> np.ndarray:
    """
    +1 / -1 on alternate cells cell_m wide (edges at odd multiples of cell_m / 2), anti-aliased.

    Linear across one pixel's footprint at an edge.
    """
    phase = coord / np.float32(2 * cell_m)
    tri = 4 * np.abs(phase - np.floor(phase) - np.float32(0.5)) - 1     # +1 mid-cell, 0 at edges
    return np.clip(tri * np.float32(cell_m) / (2 * np.maximum(footprint_m, np.float32(1e-4))), -1,
                   1)


def _mix(base: np.ndarray, other: np.ndarray, w: np.ndarray) -> np.ndarray:
    return base * (1 - w)[:, None] + other * w[:, None]


def albedo(material: Material, uv: np.ndarray, footprint_m: np.ndarray) -> np.ndarray:
    """Return the linear BGR albedo as (N, 3) float32 at surface coordinates uv (N, 2)."""
    u = np.ascontiguousarray(uv[:, 0], dtype=np.float32)
    v = np.ascontiguousarray(uv[:, 1], dtype=np.float32)
    fp = np.asarray(footprint_m, np.float32)
    seed = material_seed(material)
    base = np.broadcast_to(np.asarray(material.colour_bgr, np.float32), (len(u), 3)).copy()
    second = np.asarray(material.second_bgr or material.colour_bgr, np.float32)
    s, c = material.scale_m, np.float32(material.contrast)
    kind = material.texture

    if kind in ('plain', 'glass', 'sky'):
        return base
    if kind == 'paint':
        tone = 1 + c * fbm(u, v, fp, scale_m=0.6, octaves=5, seed=seed)
        return base * tone[:, None]
    if kind == 'tiles':
        ti, tj = np.floor(u / np.float32(s)), np.floor(v / np.float32(s))
        per_tile = _hash(ti.astype(np.int64), tj.astype(np.int64), seed) - 0.5
        tone = 1 + c * (1.2 * per_tile + 0.8 * fbm(u, v, fp, scale_m=0.08, octaves=4, seed=seed))
        grout = np.maximum(_lines(u, s, 0.006, fp), _lines(v, s, 0.006, fp))
        return _mix(base * tone[:, None], np.broadcast_to(second, base.shape), grout)
    if kind == 'checker':
        return _checker(u, v, fp, base, second, s, c, seed)
    if kind == 'planks':
        row = np.floor(v / np.float32(s))
        shift = _hash(row.astype(np.int64), np.zeros_like(row, np.int64), seed) * 1.5
        col = np.floor((u + shift) / np.float32(1.5))
        per_plank = _hash(row.astype(np.int64), col.astype(np.int64), seed + 7) - 0.5
        grain = fbm(u, v, fp, scale_m=0.25, octaves=4, seed=seed + 3, aspect=0.08)
        tone = 1 + c * (1.3 * per_plank + grain)
        gaps = np.maximum(_lines(v, s, 0.003, fp), _lines(u + shift, 1.5, 0.003, fp))
        return _mix(base * tone[:, None], np.broadcast_to(second, base.shape), 0.8 * gaps)
    if kind == 'wood':   # vertical grain (doors, furniture)
        grain = fbm(u, v, fp, scale_m=0.3, octaves=4, seed=seed, aspect=6.0)
        return base * (1 + c * grain)[:, None]
    if kind in ('carpet', 'fabric'):
        tone = 1 + c * (fbm(u, v, fp, scale_m=0.02, octaves=2, seed=seed)
                        + 0.6 * fbm(u, v, fp, scale_m=0.5, octaves=3, seed=seed + 1))
        return base * tone[:, None]
    if kind == 'concrete':
        tone = 1 + c * (fbm(u, v, fp, scale_m=1.2, octaves=6, seed=seed)
                        + 0.5 * (value_noise(u, v, 0.004, 0.004, seed + 5) - 0.5)
                        * _fade(fp, 0.004))
        seams = np.maximum(_lines(u, s, 0.01, fp), _lines(v, s, 0.01, fp))
        return _mix(base * tone[:, None], np.broadcast_to(second, base.shape), 0.5 * seams)
    if kind == 'gravel':
        return _gravel(u, v, fp, base, second, c, seed)
    if kind == 'terrain':
        return _terrain(u, v, fp, base, second, c, seed)
    if kind == 'picture':   # a framed print: blotches of a few colours
        cells = value_noise(u, v, 0.12, 0.12, seed)
        hue = np.stack([value_noise(u, v, 0.2, 0.2, seed + k) for k in range(3)], axis=1)
        return np.clip(0.15 + 0.8 * hue * (0.6 + 0.6 * cells)[:, None], 0, 1).astype(np.float32)
    raise ValueError(f'unknown texture {kind!r} of material {material.name}')


def _checker(u, v, fp, base: np.ndarray, second: np.ndarray, s: float, c, seed: int) -> np.ndarray:
    """Squares of the two colours alternating, s metres wide, grout between (a chequered floor)."""
    cells = _square_wave(u, s, fp) * _square_wave(v, s, fp) * _fade(fp, s)
    ti, tj = np.floor(u / np.float32(s)), np.floor(v / np.float32(s))
    per_tile = _hash(ti.astype(np.int64), tj.astype(np.int64), seed) - 0.5
    tone = 1 + c * (per_tile + 0.6 * fbm(u, v, fp, scale_m=0.08, octaves=3, seed=seed))
    squares = _mix(base, np.broadcast_to(second, base.shape), 0.5 - 0.5 * cells) * tone[:, None]
    grout = np.maximum(_lines(u - 0.5 * s, s, 0.004, fp), _lines(v - 0.5 * s, s, 0.004, fp))
    return _mix(squares, np.broadcast_to(0.5 * (base + second), base.shape), grout)


def _gravel(u, v, fp, base: np.ndarray, second: np.ndarray, c, seed: int) -> np.ndarray:
    """Stones of the second colour on the base, fading to their mean where a pixel covers many."""
    stones = value_noise(u, v, 0.015, 0.015, seed) * _fade(fp, 0.015)
    mix = np.clip((stones - 0.35) * 2.5, 0, 1)
    col = _mix(base, np.broadcast_to(second, base.shape), mix * _fade(fp, 0.015)
               + 0.5 * (1 - _fade(fp, 0.015)))
    return col * (1 + c * fbm(u, v, fp, scale_m=0.8, octaves=4, seed=seed + 9))[:, None]


def _terrain(u, v, fp, base: np.ndarray, second: np.ndarray, c, seed: int) -> np.ndarray:
    """Gravel and dirt with patches of grass (the second colour)."""
    patches = value_noise(u, v, 1.3, 1.3, seed) + 0.3 * fbm(u, v, fp, scale_m=0.25, octaves=3,
                                                            seed=seed + 2)
    grass = np.clip((patches - 0.55) * 5, 0, 1)
    blades = fbm(u, v, fp, scale_m=0.03, octaves=2, seed=seed + 4)
    stones = fbm(u, v, fp, scale_m=0.02, octaves=2, seed=seed + 6)
    ground = base * (1 + c * (stones + 0.5 * fbm(u, v, fp, scale_m=0.7, octaves=3, seed=seed
                                                 + 8)))[:, None]
    green = second[None, :] * (1 + 2 * c * blades)[:, None]
    return _mix(ground, green, grass)


TEXTURES = ('plain', 'glass', 'sky', 'paint', 'tiles', 'checker', 'planks', 'wood', 'carpet',
            'fabric',
            'concrete', 'gravel', 'terrain', 'picture')

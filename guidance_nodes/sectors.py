# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The contract's five sectors and their walkable free distance, from an occupancy grid.

Grid layout (as msg_adapters.grid_to_occupancy): ``cells`` is (H, W), rows along +y, columns
along +x of user_footprint; cell (r, c) has its centre at
``origin_xy + ((c + 0.5) * resolution_m, (r + 0.5) * resolution_m)``. A cell is free when its
value is 0 (int occupancy: 0 free, 100 occupied, -1 unknown) or True (a boolean walkable grid).
Everything outside the grid is unknown, so not free.

The contract's definition, taken literally on cell centres: for a bearing b the walkable
distance is the smallest along-ray coordinate ``p . (cos b, sin b)`` of a cell that is not free
among the cells whose centre lies in the strip ``|p . (-sin b, cos b)| <= 0.35 m`` on the ray's
side (along >= 0), with x >= 0 and |p| > 0.3 m; capped at 20 m. A sector's free distance is the
largest walkable distance over its bearings in 1 deg steps, edges included.

A bearing whose nearest strip cell is already not free has walkable distance 0: no floor is seen
to walk on there (that cell's along-ray coordinate, a few centimetres beside the feet, would
read as a distance). So a grid without a free cell gives 0 in every sector: "no floor".
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math

import numpy as np

# LaserScan order (counter-clockwise): ranges = [Right, Front-right, Front, Front-left, Left].
SECTOR_NAMES = ('Right', 'Front-right', 'Front', 'Front-left', 'Left')
SECTOR_BOUNDS_DEG = ((-90, -54), (-54, -18), (-18, 18), (18, 54), (54, 90))
SECTOR_ANGLE_MIN_DEG = -72.0
SECTOR_ANGLE_INCREMENT_DEG = 36.0
FRONT_INDEX = 2

BEARINGS_DEG = np.arange(-90, 91, dtype=np.int64)   # 181 bearings, 1 deg steps
STRIP_WIDTH_M = 0.7
NEAR_EXCLUSION_M = 0.3
RANGE_MAX_M = 20.0

# Distance bins of the paper's Table III: upper edges (inclusive) and spoken words.
BIN_EDGES_M = (1.0, 3.0, 7.0, 15.0)
BIN_WORDS = ('1', '3', '7', '15', 'max')


def distance_bin(distance_m: float) -> int:
    """Index into BIN_WORDS: <= 1 m -> 0, <= 3 -> 1, <= 7 -> 2, <= 15 -> 3, beyond -> 4."""
    return int(np.searchsorted(BIN_EDGES_M, float(distance_m), side='left'))


def distance_bins(distances_m: np.ndarray) -> np.ndarray:
    """distance_bin of every element (vectorised)."""
    return np.searchsorted(BIN_EDGES_M, np.asarray(distances_m, dtype=float), side='left')


def bin_word(distance_m: float) -> str:
    return BIN_WORDS[distance_bin(distance_m)]


@dataclass(frozen=True)
class _StripTable:
    """Per-bearing strip cells sorted by along-ray distance, padded with an always-blocked cell."""

    flat_index: np.ndarray   # (181, L) int32 into the padded grid (H + 2, W + 2), flattened
    along_m: np.ndarray      # (181, L) float32; padding entries hold the cap


@functools.lru_cache(maxsize=8)
def _strip_table(shape: tuple[int, int], resolution_m: float, origin_xy: tuple[float, float],
                 strip_width_m: float, near_exclusion_m: float, range_max_m: float) -> _StripTable:
    """
    Strip cells of every bearing, computed once per grid geometry.

    The grid is padded by one ring of cells that are never free (the unknown outside), so a
    strip that leaves the grid is blocked where it leaves.
    """
    height, width = shape
    half = strip_width_m / 2
    reach = range_max_m + resolution_m
    ox, oy = origin_xy
    per_bearing: list[tuple[np.ndarray, np.ndarray]] = []
    for b_deg in BEARINGS_DEG:
        b = math.radians(float(b_deg))
        d = np.array([math.cos(b), math.sin(b)])
        n = np.array([-d[1], d[0]])
        corners = np.array([s * d + side * n for s in (0.0, reach) for side in (-half, half)])
        c0, c1 = _index_range(corners[:, 0].min(), corners[:, 0].max(), ox, resolution_m, width)
        r0, r1 = _index_range(corners[:, 1].min(), corners[:, 1].max(), oy, resolution_m, height)
        cols = np.arange(c0, c1 + 1)
        rows = np.arange(r0, r1 + 1)
        x = ox + (cols - 0.5) * resolution_m       # centres of padded cells (col = padded index)
        y = oy + (rows - 0.5) * resolution_m
        X, Y = np.meshgrid(x, y)
        along = X * d[0] + Y * d[1]
        lateral = -X * d[1] + Y * d[0]
        keep = ((np.abs(lateral) <= half + 1e-9) & (along >= 0) & (along <= range_max_m)
                & (X >= -1e-9) & (np.hypot(X, Y) > near_exclusion_m))
        R, C = np.meshgrid(rows, cols, indexing='ij')
        flat = (R[keep] * (width + 2) + C[keep]).astype(np.int32)
        a = along[keep].astype(np.float32)
        order = np.argsort(a, kind='stable')
        per_bearing.append((flat[order], a[order]))
    length = max(len(f) for f, _ in per_bearing) + 1
    blocked_cell = 0   # padded (0, 0) is in the ring: never free
    flat_index = np.full((len(BEARINGS_DEG), length), blocked_cell, dtype=np.int32)
    along_m = np.full((len(BEARINGS_DEG), length), range_max_m, dtype=np.float32)
    for i, (f, a) in enumerate(per_bearing):
        flat_index[i, :len(f)] = f
        along_m[i, :len(a)] = a
    flat_index.setflags(write=False)
    along_m.setflags(write=False)
    return _StripTable(flat_index=flat_index, along_m=along_m)


def _index_range(lo_m: float, hi_m: float, origin_m: float, resolution_m: float,
                 size: int) -> tuple[int, int]:
    """
    Return the padded cell indices whose centres may lie in [lo_m, hi_m].

    Padded: 0..size+1, padded = cell + 1.
    """
    lo = math.floor((lo_m - origin_m) / resolution_m + 0.5) - 1
    hi = math.ceil((hi_m - origin_m) / resolution_m + 0.5) + 1
    return max(lo, 0), min(hi, size + 1)


def free_cells(cells: np.ndarray) -> np.ndarray:
    """Boolean free mask: value 0 of an occupancy grid, or True of a boolean walkable grid."""
    c = np.asarray(cells)
    if c.ndim != 2:
        raise ValueError(f'cells must be a 2-D grid, got shape {c.shape}')
    return c.astype(bool) if c.dtype == bool else (c == 0)


def walkable_distances(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float], *,
                       strip_width_m: float = STRIP_WIDTH_M,
                       near_exclusion_m: float = NEAR_EXCLUSION_M,
                       range_max_m: float = RANGE_MAX_M) -> np.ndarray:
    """Walkable distance (m) of each bearing in BEARINGS_DEG (-90..90 deg, 181 values)."""
    free = free_cells(cells)
    # Rounded to the micrometre: a float32 resolution from a message (0.0500000007) is the same
    # grid.
    table = _strip_table(free.shape, round(float(resolution_m), 6),
                         (round(float(origin_xy[0]), 6), round(float(origin_xy[1]), 6)),
                         float(strip_width_m), float(near_exclusion_m), float(range_max_m))
    blocked = np.ones((free.shape[0] + 2, free.shape[1] + 2), dtype=bool)
    blocked[1:-1, 1:-1] = ~free
    hit = blocked.ravel()[table.flat_index]          # (181, L); the last column is always True
    first = np.argmax(hit, axis=1)
    distances = table.along_m[np.arange(len(first)), first].astype(np.float64)
    # Blocked at the strip's nearest cell (ties included): no strip cell free, no floor seen.
    distances[distances <= table.along_m[:, 0]] = 0.0
    return np.minimum(distances, range_max_m)


def sector_free_distances(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float],
                          *,
                          strip_width_m: float = STRIP_WIDTH_M,
                          near_exclusion_m: float = NEAR_EXCLUSION_M,
                          range_max_m: float = RANGE_MAX_M) -> np.ndarray:
    """Free distance (m) of the five sectors, [Right, Front-right, Front, Front-left, Left]."""
    walk = walkable_distances(cells, resolution_m, origin_xy, strip_width_m=strip_width_m,
                              near_exclusion_m=near_exclusion_m, range_max_m=range_max_m)
    return sector_maxima(walk)


def sector_maxima(walkable_m: np.ndarray) -> np.ndarray:
    """Largest walkable distance per sector, edges included, from the 181 per-bearing values."""
    walk = np.asarray(walkable_m, dtype=float)
    out = np.empty(len(SECTOR_BOUNDS_DEG))
    for i, (lo, hi) in enumerate(SECTOR_BOUNDS_DEG):
        out[i] = walk[lo + 90:hi + 91].max()
    return out

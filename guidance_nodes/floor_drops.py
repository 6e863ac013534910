# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Stage 1.

Where the floor drops away ahead (stairs going down, a kerb, a dock or platform edge), from depth.

The floor stage finds one plane; a lower level beyond an edge is of the same colour, so stage 2
would grow it as floor. Depth tells the edge, and only positive evidence counts:

- A return below the floor plane by more than a margin (growing with the square of the range,
  as depth noise does) is a view past an edge: the ray went through the plane's level where there
  was no floor. Where it crossed that level is beyond the edge.
- Per bearing of user_footprint (bins of BEARING_STEP_DEG), the edge is the k-th nearest such
  crossing (k = min_returns, against stray returns), pulled back to the last floor inlier before it
  (at most gap_m): where the floor's inliers end while the rays go on lower.
- Returns past the rig's max_range (where the plane stops trusting depth) count up to reach_m: over
  a 0.8 m drop 2.5 m ahead the lower level is 4-6 m from a chest-high camera.
- A patch without returns (black carpet, sunlight, a dark mat) is no evidence: no drop.
- Edges narrower than min_width_deg are dropped. A straight edge (a line fits it within line_rms_m)
  is extended along its line over the bearings the depth camera does not see, up to extend_max_m:
  the fisheye sees the lower level far to the sides too.

The result, DropEdge, is a per-bearing distance; floor_plane publishes it on /floor/drops (a
LaserScan in user_footprint, drop_message.py), and floor_expansion and free_space cut everything
beyond it. Pure numpy; options are floor_plane_options.DropOptions.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math

import cv2
from guidance_nodes.floor_plane_options import DropOptions
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
import numpy as np

BEARING_MIN_DEG = -90.0
BEARING_STEP_DEG = 0.5
BEARINGS = 361                 # -90 .. 90 deg
STAND_RADIUS_M = 0.3           # crossings nearer than this are under the wearer: not an edge
MIN_LINE_BINS = 6              # bins of seen edge a line is fitted to, at least
# intensities of /floor/drops: seen in depth, extended along the edge's line
SEEN, EXTENDED = 1.0, 0.5


@dataclass(frozen=True, eq=False)
class DropEdge:
    """
    Distance along each bearing to a drop edge.

    Bearing i is BEARING_MIN_DEG + i BEARING_STEP_DEG, in user_footprint.
    """

    ranges_m: np.ndarray       # (BEARINGS,) float32; inf where no drop is known
    seen: np.ndarray           # (BEARINGS,) bool: seen in depth (False where extended or none)

    @classmethod
    def none(cls) -> DropEdge:
        return cls(np.full(BEARINGS, np.inf, np.float32), np.zeros(BEARINGS, bool))

    @property
    def any(self) -> bool:  # noqa: A003  (read as drops.any across the package)
        return bool(np.isfinite(self.ranges_m).any())

    def beyond(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """
        Tell whether floor points (x, y) of user_footprint lie at or beyond the edge.

        x_m and y_m are arrays of one shape.
        """
        x, y = np.asarray(x_m, np.float32), np.asarray(y_m, np.float32)
        return self.beyond_polar(np.hypot(x, y), np.where(x >= 0, bearing_bins(x, y), -1))

    def beyond_polar(self, r_m: np.ndarray, bins: np.ndarray) -> np.ndarray:
        """
        Apply beyond() to points given by distance and bearing bin (-1: not ahead).

        For fixed grids.
        """
        return (bins >= 0) & (r_m >= self.ranges_m[np.maximum(bins, 0)])


def bearing_bins(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Bin index of each point's bearing (-1 outside -90..90 deg)."""
    # NaN: out of range
    b = np.nan_to_num(np.degrees(np.arctan2(y, x)), nan=2 * abs(BEARING_MIN_DEG))
    bins = np.rint((b - BEARING_MIN_DEG) / BEARING_STEP_DEG).astype(np.int64)
    return np.where((bins >= 0) & (bins < BEARINGS), bins, -1)


@functools.lru_cache(maxsize=8)
def _rays(model: PinholeModel, stride_px: int) -> tuple[np.ndarray, np.ndarray]:
    u = (np.arange(0, model.width, stride_px, dtype=np.float32) - model.cx) / model.fx
    v = (np.arange(0, model.height, stride_px, dtype=np.float32) - model.cy) / model.fy
    return np.broadcast_to(u[None, :], (len(v),
                                        len(u))), np.broadcast_to(v[:, None], (len(v), len(u)))


def _to_footprint(T_footprint_depth: np.ndarray, x: np.ndarray, y: np.ndarray,
                  z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(r, bin) of depth-frame points in user_footprint."""
    R, t = T_footprint_depth[:3,
                             :3].astype(np.float32), T_footprint_depth[:3, 3].astype(np.float32)
    fx = R[0, 0] * x + R[0, 1] * y + R[0, 2] * z + t[0]
    fy = R[1, 0] * x + R[1, 1] * y + R[1, 2] * z + t[1]
    return np.hypot(fx, fy), np.where(fx >= 0, bearing_bins(fx, fy), -1)


def _kth_nearest(r: np.ndarray, bins: np.ndarray, k: int) -> np.ndarray:
    """Per bin, the k-th smallest r (inf where a bin has fewer than k)."""
    out = np.full(BEARINGS, np.inf, np.float32)
    keep = bins >= 0
    r, bins = r[keep], bins[keep]
    if len(r) < k:
        return out
    order = np.lexsort((r, bins))
    r, bins = r[order], bins[order]
    counts = np.bincount(bins, minlength=BEARINGS)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    has = counts >= k
    out[has] = r[starts[has] + k - 1]
    return out


def _last_floor_before(cross: np.ndarray, r: np.ndarray, bins: np.ndarray,
                       gap_m: float) -> np.ndarray:
    """Return the edge: the last floor inlier before each bin's crossing, at most gap_m before."""
    ok = (bins >= 0) & (r < cross[np.maximum(bins, 0)])
    last = np.full(BEARINGS, -np.inf, np.float32)
    np.maximum.at(last, bins[ok], r[ok])
    return np.minimum(np.maximum(last, cross - np.float32(gap_m)), cross)


def _wide_enough(edge: np.ndarray, min_width_bins: int) -> np.ndarray:
    """
    Return the edge without runs narrower than min_width_bins.

    Gaps of a bin or two closed (the nearer side).
    """
    has = np.isfinite(edge).astype(np.uint8)[None, :]
    closed = cv2.morphologyEx(has, cv2.MORPH_CLOSE, np.ones((1, 3), np.uint8))
    opened = cv2.morphologyEx(closed, cv2.MORPH_OPEN, np.ones((1, max(1, min_width_bins)),
                                                              np.uint8))[0].astype(bool)
    big = np.float32(1e6)
    nearest = cv2.erode(np.where(np.isfinite(edge), edge, big).astype(np.float32)[None, :],
                        np.ones((1, 3), np.uint8), borderType=cv2.BORDER_REPLICATE)[0]
    return np.where(opened & (nearest < big), nearest, np.inf).astype(np.float32)


def _extend_along_line(edge: np.ndarray, options: DropOptions) -> np.ndarray:
    """
    Continue a straight edge over the bearings where it was not seen.

    Those keep inf otherwise.
    """
    seen = np.isfinite(edge)
    if options.extend_max_m <= 0 or np.count_nonzero(seen) < MIN_LINE_BINS:
        return edge
    b = np.radians(BEARING_MIN_DEG + BEARING_STEP_DEG * np.arange(BEARINGS))
    pts = np.stack([edge[seen] * np.cos(b[seen]), edge[seen] * np.sin(b[seen])],
                   axis=1).astype(np.float64)
    centre = pts.mean(axis=0)
    _w, vectors = np.linalg.eigh(np.einsum('ni,nj->ij', pts - centre, pts - centre))
    normal = vectors[:, 0]
    c = float(normal @ centre)
    if c < 0:
        normal, c = -normal, -c
    rms = math.sqrt(float(np.mean((pts @ normal - c) ** 2)))
    if rms > options.line_rms_m or c < STAND_RADIUS_M:
        return edge
    cos = normal[0] * np.cos(b) + normal[1] * np.sin(b)
    with np.errstate(divide='ignore'):
        r = np.where(cos > 1e-3, c / cos, np.inf)
    r = np.where(r <= options.extend_max_m, r, np.inf)
    return np.where(seen, edge, r).astype(np.float32)


def find_drops(depth_m: np.ndarray, model: PinholeModel, plane: FloorPlane | None, *,
               options: DropOptions = DropOptions(), min_range_m: float = 0.5,
               max_range_m: float = 4.0) -> DropEdge:
    """
    Find the drop edge of one depth frame (metres, NaN = no return) under its floor plane.

    None without one.
    """
    if plane is None or not options.enabled or depth_m.shape != (model.height, model.width):
        return DropEdge.none()
    s = options.stride_px
    z = depth_m[::s, ::s]
    xn, yn = _rays(model, s)
    n = plane.normal.astype(np.float32)
    cos = n[0] * xn + n[1] * yn + n[2]
    with np.errstate(invalid='ignore'):
        valid = np.isfinite(z) & (z >= min_range_m) & (z <= options.reach_m)
        heights = z * cos + np.float32(plane.offset)
        z2 = z * z
        below = valid & (cos < -1e-6) & (heights < -(options.below_min_m + options.below_per_m2
                                                     * z2))
        floor = valid & (z <= max_range_m) & (np.abs(heights) <= options.floor_band_m
                                              + options.below_per_m2 * z2)
    T = invert_transform(footprint_transform(plane))
    # where each ray below crossed the plane's level
    t_cross = np.float32(plane.offset) / -cos[below]
    r_cross, bins_cross = _to_footprint(T, xn[below] * t_cross, yn[below] * t_cross, t_cross)
    near = r_cross < STAND_RADIUS_M
    cross = _kth_nearest(r_cross[~near], bins_cross[~near], options.min_returns)
    if not np.isfinite(cross).any():
        return DropEdge.none()
    r_floor, bins_floor = _to_footprint(T, xn[floor] * z[floor], yn[floor] * z[floor], z[floor])
    edge = _last_floor_before(cross, r_floor, bins_floor, options.gap_m)
    edge = _wide_enough(edge, int(math.ceil(options.min_width_deg / BEARING_STEP_DEG)))
    seen = np.isfinite(edge)
    return DropEdge(_extend_along_line(edge, options), seen)


__all__ = ['BEARINGS', 'BEARING_MIN_DEG', 'BEARING_STEP_DEG', 'DropEdge', 'EXTENDED', 'SEEN',
           'bearing_bins',
           'find_drops']

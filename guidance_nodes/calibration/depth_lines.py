# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
3-D lines from one depth image: intersections of fitted planes, and straight depth edges.

Planes: per-pixel normals from the local covariance of the points (box filters over the organised
cloud), then planes one after another by 1-point RANSAC (a pixel's point and normal are a plane
hypothesis), each refined by least squares on the points near it that face the same way. Two planes
at a clear angle give a line where both have points close to their intersection, over a stretch
of the line they share (a wall's foot, a room's corner, a box's edges). Depth edges: pixels on the
near side of a jump in depth, grouped into straight image segments (a straight 3-D edge is straight
in a pinhole image), lifted to 3-D and fitted by a line (an occluding edge seen against what is
behind it). Lines are (point, unit direction) in the depth frame, with their extent.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import cv2
from guidance_nodes.options import option
import numpy as np


@dataclass(frozen=True)
class DepthLineOptions:
    """Plane segmentation and line extraction on a depth image."""

    stride_px: int = option(2, 'work on every n-th pixel of the depth image', low=1, high=8)
    window_px: int = option(7, 'side of the (strided) window the normals are fitted over', low=3,
                            high=31)
    max_curvature: float = option(
        0.04, 'planar pixel: smallest / total eigenvalue of its window, at most, '
        'at 1.5 m (grows with the square of the range, as the depth noise does)', low=0.0,
        high=0.33)
    plane_threshold_m: float = option(0.012,
                                      'distance of a plane inlier at 1 m (grows with the square '
                                      'of the range, as the depth noise does)', low=0.001,
                                      high=0.2)
    normal_tolerance_deg: float = option(
        20.0, "angle between an inlier's normal and its plane's, at most", low=1.0, high=90.0
    )
    min_plane_points: int = option(250, 'strided pixels of a plane, at least', low=10)
    max_planes: int = option(12, 'planes per image at most', low=1, high=64)
    hypotheses: int = option(150, 'RANSAC hypotheses per plane', low=1, high=10000)
    min_angle_deg: float = option(
        30.0, 'two planes meet in a line when their normals are this far apart', low=5.0, high=90.0
    )
    band_m: float = option(0.04, 'points this close to the intersection line support it',
                           low=0.005, high=0.3)
    min_length_m: float = option(0.25, 'length of a line, at least', low=0.02, high=5.0)
    min_support: int = option(12, 'supporting points of each plane, at least', low=2)
    jump_m: float = option(0.08, 'a depth edge is a jump of at least this (and 5 % of the range)',
                           low=0.01)
    max_edge_rms_m: float = option(0.008, 'depth-edge points lie this close to their line (RMS)',
                                   low=0.001)
    min_range_m: float = option(0.5, 'nearest valid depth', low=0.0)
    max_range_m: float = option(4.0, 'farthest valid depth', low=0.1)
    seed: int = option(0, 'RANSAC seed', low=0)


_PLANE_LINE_POSITION_SIGMA_M = 0.0005      # floors of a plane line's uncertainty (the camera's own
_PLANE_LINE_DIRECTION_SIGMA_RAD = 0.0002   # distortion is not in the fits' residuals)
_MIN_PLANE_WIDTH_M = 0.03                  # RMS spread across a plane's narrower side, at least


@dataclass(frozen=True)
class DepthLine:
    """A straight 3-D edge in the depth frame."""

    point: np.ndarray        # (3,) the middle of the part that was seen, metres
    direction: np.ndarray    # (3,) unit
    length_m: float
    kind: str                # 'planes' (an intersection) or 'depth_edge'
    position_sigma_m: float  # uncertainty of its position across the line
    direction_sigma_rad: float

    @property
    def ends(self) -> np.ndarray:
        """(2, 3) the two ends of the part that was seen."""
        half = 0.5 * self.length_m * self.direction
        return np.stack([self.point - half, self.point + half])


@dataclass(frozen=True)
class PlaneSegment:
    normal: np.ndarray       # (3,) unit, towards the camera
    offset: float            # n . p + offset = 0
    mask: np.ndarray         # (H', W') bool on the strided grid
    points: np.ndarray       # (M, 3) its points
    centre: np.ndarray       # (3,) of the points fitted
    normal_covariance: np.ndarray   # (3, 3) rad^2
    offset_sigma_m: float    # at the centre


def strided_cloud(depth_m: np.ndarray, model,
                  options: DepthLineOptions) -> tuple[np.ndarray, np.ndarray]:
    """
    Return points (H', W', 3) float64 of every stride-th pixel and their validity.

    The range limits are applied.
    """
    s = options.stride_px
    points = model.backproject(depth_m)[::s, ::s].astype(np.float64)
    z = points[..., 2]
    with np.errstate(invalid='ignore'):
        valid = np.isfinite(z) & (z >= options.min_range_m) & (z <= options.max_range_m)
    return np.where(valid[..., None], points, 0.0), valid


def local_normals(points: np.ndarray, valid: np.ndarray,
                  window_px: int) -> tuple[np.ndarray, np.ndarray]:
    """
    Return normals (H', W', 3) towards the camera and curvature (H', W').

    Both come from each window's covariance.
    """
    k = (window_px, window_px)
    m = valid.astype(np.float64)

    def box(a: np.ndarray) -> np.ndarray:
        return cv2.boxFilter(a, cv2.CV_64F, k, normalize=False, borderType=cv2.BORDER_CONSTANT)

    count = box(m)
    safe = np.maximum(count, 1.0)
    mean = np.stack([box(points[..., i] * m) for i in range(3)], axis=-1) / safe[..., None]
    cov = np.empty(points.shape[:2] + (3, 3))
    for i in range(3):
        for j in range(i, 3):
            c = box(points[..., i] * points[..., j] * m) / safe - mean[..., i] * mean[..., j]
            cov[..., i, j] = cov[..., j, i] = c
    values, vectors = np.linalg.eigh(cov)
    normals = vectors[..., :, 0]
    flip = np.einsum('...i,...i->...', normals, mean) > 0
    normals[flip] *= -1
    curvature = values[..., 0] / np.maximum(values.sum(axis=-1), 1e-12)
    enough = valid & (count >= 0.5 * window_px * window_px)
    return normals, np.where(enough, curvature, np.inf)


def _plane_fit(points: np.ndarray) -> tuple[np.ndarray, float, np.ndarray, np.ndarray]:
    """
    Fit a plane by total least squares.

    Returns (normal towards the camera, offset, centre, scatter eigenvalues ascending).
    """
    centre = points.mean(axis=0)
    values, vectors = np.linalg.eigh((points - centre).T @ (points - centre))
    n = vectors[:, 0]
    if n @ centre > 0:
        n = -n
    return n, -float(n @ centre), centre, values


def _inliers(points, normals, z, n, d, options: DepthLineOptions) -> np.ndarray:
    near = np.abs(points @ n + d) <= options.plane_threshold_m * np.maximum(z, 0.5) ** 2
    return near & (normals @ n >= math.cos(math.radians(options.normal_tolerance_deg)))


def _hypothesis(flat_p, flat_n, flat_z, seeds, pool, options, rng) -> tuple[np.ndarray, float]:
    """Find the (normal, offset) of a seed pixel that most pixels of a random sample agree with."""
    hyp = seeds[rng.integers(0, len(seeds), options.hypotheses)]
    sample = pool[rng.integers(0, len(pool), min(len(pool), 3000))]
    n_h = flat_n[hyp]
    d_h = -np.einsum('ij,ij->i', n_h, flat_p[hyp])
    z = np.maximum(flat_z[sample], 0.5)[:, None]
    ok = (np.abs(flat_p[sample] @ n_h.T + d_h) <= options.plane_threshold_m * z ** 2) \
        & (flat_n[sample] @ n_h.T >= math.cos(math.radians(options.normal_tolerance_deg)))
    best = int(np.argmax(ok.sum(axis=0)))
    return n_h[best], float(d_h[best])


def _refit(points: np.ndarray, mask: np.ndarray, n: np.ndarray, d: float) -> PlaneSegment | None:
    """
    Refit a segment's plane by least squares, tightened to 3 robust sigmas.

    Only on its inner points (its rim mixes in the neighbours' points); with the fit's uncertainty.
    None for a sliver, not a face.
    """
    inner = cv2.erode(mask.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    # a strip a few pixels wide: flying pixels at an edge
    if inner.sum() < max(30, 0.2 * mask.sum()):
        return None
    pts = points[inner]
    for _ in range(2):
        r = pts @ n + d
        sigma = max(1.4826 * float(np.median(np.abs(r - np.median(r)))), 1e-4)
        keep = np.abs(r) <= 3 * sigma
        if keep.sum() < 30:
            return None
        n, d, centre, values = _plane_fit(pts[keep])
    sigma = float(np.sqrt(values[0] / max(keep.sum() - 3, 1)))
    if math.sqrt(values[1] / keep.sum()) < _MIN_PLANE_WIDTH_M:   # a sliver, not a face
        return None
    P = np.eye(3) - np.outer(n, n)
    scatter = (pts[keep] - centre).T @ (pts[keep] - centre)
    cov = sigma ** 2 * np.linalg.pinv(P @ scatter @ P, rcond=1e-10, hermitian=True)
    return PlaneSegment(n, d, mask, points[mask], centre, cov, sigma / math.sqrt(keep.sum()))


def segment_planes(points: np.ndarray, valid: np.ndarray,
                   options: DepthLineOptions) -> list[PlaneSegment]:
    """Planes one after another (largest first) by 1-point RANSAC on points with their normals."""
    normals, curvature = local_normals(points, valid, options.window_px)
    rng = np.random.default_rng(options.seed)
    flat_p, flat_n, flat_z = points.reshape(-1, 3), normals.reshape(-1,
                                                                    3), points[..., 2].reshape(-1)
    available = valid.reshape(-1).copy()
    z = np.maximum(points[..., 2], 1.5)
    planar = (curvature <= options.max_curvature * (z / 1.5) ** 2).reshape(-1)
    segments: list[PlaneSegment] = []
    for _ in range(options.max_planes):
        seeds = np.flatnonzero(available & planar)
        pool = np.flatnonzero(available)
        if len(seeds) < options.min_plane_points:
            break
        n, d = _hypothesis(flat_p, flat_n, flat_z, seeds, pool, options, rng)
        segment = None
        for _refine in range(2):
            inl = pool[_inliers(flat_p[pool], flat_n[pool], flat_z[pool], n, d, options)]
            mask = np.zeros(valid.size, bool)
            mask[inl] = True
            mask = _large_parts(mask.reshape(valid.shape), options.min_plane_points)
            if not mask.any():
                break
            segment = _refit(points, mask, n, d)
            if segment is None:
                break
            n, d = segment.normal, segment.offset
        if len(inl) < options.min_plane_points:
            break
        available[inl] = False
        if segment is not None and segment.mask.any():
            segments.append(segment)
    return segments


def _large_parts(mask: np.ndarray, min_pixels: int) -> np.ndarray:
    """Return the connected parts of a mask with at least min_pixels pixels."""
    count, labels, stats, _c = cv2.connectedComponentsWithStats(mask.astype(np.uint8),
                                                                connectivity=8)
    big = np.flatnonzero(stats[:, cv2.CC_STAT_AREA] >= min_pixels)
    big = big[big > 0]
    return np.isin(labels, big)


def _support(points: np.ndarray, p0: np.ndarray, v: np.ndarray, band_m: float) -> np.ndarray:
    """Positions along the line (p0, v) of the points within band_m of it."""
    rel = points - p0
    s = rel @ v
    off = np.linalg.norm(rel - np.outer(s, v), axis=1)
    return s[off <= band_m]


def intersection_line(a: PlaneSegment, b: PlaneSegment,
                      options: DepthLineOptions) -> DepthLine | None:
    """Return the line where two planes meet, when both reach it over a common stretch."""
    cos = abs(float(a.normal @ b.normal))
    if cos > math.cos(math.radians(options.min_angle_deg)):
        return None
    near = cv2.dilate(a.mask.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool) & b.mask
    if not near.any():   # the segments do not touch in the image
        return None
    v = np.cross(a.normal, b.normal)
    v /= np.linalg.norm(v)
    p0 = np.linalg.solve(np.stack([a.normal, b.normal, v]), np.array([-a.offset, -b.offset, 0.0]))
    sa, sb = _support(a.points, p0, v, options.band_m), _support(b.points, p0, v, options.band_m)
    if len(sa) < options.min_support or len(sb) < options.min_support:
        return None
    lo = max(np.percentile(sa, 2), np.percentile(sb, 2))
    hi = min(np.percentile(sa, 98), np.percentile(sb, 98))
    if hi - lo < options.min_length_m:
        return None
    # The shared stretch must be covered by both planes, not only reached at its two ends.
    bins = np.linspace(lo, hi, max(2, int((hi - lo) / 0.03)) + 1)
    covered = (np.histogram(sa, bins)[0] > 0) & (np.histogram(sb, bins)[0] > 0)
    if covered.mean() < 0.5:
        return None
    point = p0 + v * 0.5 * (lo + hi)
    position_sigma, direction_sigma = _line_sigmas(a, b, point)
    return DepthLine(point=point, direction=v, length_m=float(hi - lo), kind='planes',
                     position_sigma_m=position_sigma, direction_sigma_rad=direction_sigma)


def _line_sigmas(a: PlaneSegment, b: PlaneSegment, point: np.ndarray) -> tuple[float, float]:
    """Position and direction uncertainty of two planes' intersection, from the planes' fits."""
    sin2 = max(1.0 - float(a.normal @ b.normal) ** 2, 1e-6)
    var_na, var_nb = float(np.trace(a.normal_covariance)), float(np.trace(b.normal_covariance))
    # A tilted plane moves the line by the tilt times the distance from the plane's centre.
    var_pos = (a.offset_sigma_m ** 2 + var_na * float(np.sum((point - a.centre) ** 2))
               + b.offset_sigma_m ** 2 + var_nb * float(np.sum((point - b.centre) ** 2))) / sin2
    return (max(math.sqrt(var_pos), _PLANE_LINE_POSITION_SIGMA_M),
            max(math.sqrt((var_na + var_nb) / sin2), _PLANE_LINE_DIRECTION_SIGMA_RAD))


def depth_edge_mask(points: np.ndarray, valid: np.ndarray,
                    options: DepthLineOptions) -> np.ndarray:
    """Pixels (strided grid) on the near side of a depth jump within two pixels."""
    z = np.where(valid, points[..., 2], 0.0).astype(np.float32)
    farther = cv2.dilate(z, np.ones((5, 5), np.uint8))
    return valid & (farther - z > np.maximum(options.jump_m, 0.05 * z))


def fit_line_3d(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fit a line to points by least squares: (centre, unit direction, perpendicular distances)."""
    centre = points.mean(axis=0)
    _values, vectors = np.linalg.eigh((points - centre).T @ (points - centre))
    v = vectors[:, 2]
    rel = points - centre
    return centre, v, np.linalg.norm(rel - np.outer(rel @ v, v), axis=1)


def edge_lines(points: np.ndarray, valid: np.ndarray, focal_px: float,
               options: DepthLineOptions) -> list[DepthLine]:
    """Straight occluding edges: Hough segments of the near-side edge pixels, fitted in 3-D."""
    edges = depth_edge_mask(points, valid, options)
    segments = cv2.HoughLinesP(edges.astype(np.uint8) * 255, 1, math.radians(1.0), 12,
                               minLineLength=10, maxLineGap=3)
    if segments is None:
        return []
    rows, cols = np.nonzero(edges)
    out: list[DepthLine] = []
    for x0, y0, x1, y1 in segments.reshape(-1, 4).astype(np.float64):
        d = np.array([x1 - x0, y1 - y0])
        length = np.linalg.norm(d)
        d /= length
        rel = np.stack([cols - x0, rows - y0], axis=1)
        along = rel @ d
        near = (np.abs(rel @ np.array([-d[1], d[0]])) <= 1.5) & (along >= 0) & (along <= length)
        p = points[rows[near], cols[near]]
        if len(p) < options.min_support:
            continue
        for _ in range(2):   # trim points off the line (a corner's other edge)
            centre, v, off = fit_line_3d(p)
            p = p[off <= max(2.5 * float(np.sqrt(np.mean(off ** 2))), 0.002)]
        centre, v, off = fit_line_3d(p)
        s = (p - centre) @ v
        extent = float(s.max() - s.min()) if len(s) else 0.0
        rms = float(np.sqrt(np.mean(off ** 2))) if len(p) else math.inf
        if (
            len(p) >= options.min_support and rms <= options.max_edge_rms_m
            and extent >= options.min_length_m
        ):
            # An edge pixel lies up to a (strided) pixel inside the occluding edge.
            pitch_m = options.stride_px * float(centre[2]) / focal_px
            sigma = max(rms / math.sqrt(len(p)), 0.5 * pitch_m)
            out.append(DepthLine(centre + v * 0.5 * (s.max() + s.min()), v, extent, 'depth_edge',
                                 position_sigma_m=sigma, direction_sigma_rad=2 * sigma / extent))
    return out


def same_line(a: DepthLine, b: DepthLine, *, angle_deg: float = 5.0,
              distance_m: float = 0.03) -> bool:
    """
    Tell whether two lines are within angle_deg of each other and close.

    Close: their middles lie within distance_m of the other line.
    """
    if abs(float(a.direction @ b.direction)) < math.cos(math.radians(angle_deg)):
        return False
    rel = b.point - a.point
    return float(np.linalg.norm(rel - (rel @ a.direction) * a.direction)) <= distance_m


def _distinct(lines: list[DepthLine]) -> list[DepthLine]:
    """Lines with the duplicates of earlier (preferred) or longer lines removed."""
    out: list[DepthLine] = []
    for line in lines:
        if not any(same_line(kept, line) for kept in out):
            out.append(line)
    return out


def depth_lines(depth_m: np.ndarray, model, *, options: DepthLineOptions = DepthLineOptions(),
                with_edges: bool = True) -> tuple[list[DepthLine], list[PlaneSegment]]:
    """
    Find the 3-D lines of one depth image and its planes.

    The lines are plane intersections first, then depth edges.
    """
    points, valid = strided_cloud(depth_m, model, options)
    planes = segment_planes(points, valid, options)
    lines = [line for i, a in enumerate(planes) for b in planes[i + 1:]
             if (line := intersection_line(a, b, options)) is not None]
    lines = sorted(lines, key=lambda ln: -ln.length_m)
    if with_edges:
        lines += sorted(edge_lines(points, valid, model.fx, options), key=lambda ln: -ln.length_m)
    return _distinct(lines), planes

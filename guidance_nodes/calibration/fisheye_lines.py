# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Straight lines in a fisheye image as great circles: edge pixels lifted to rays, circles fitted.

A 3-D line and the fisheye's centre span a plane; its image is the set of rays r with n . r = 0 (a
great circle of the unit sphere), whatever the lens does to it on the sensor. So: Canny edges with
sub-pixel positions (a parabola through the gradient magnitude across the edge), corners and
junctions removed (where the gradient's orientation is not coherent), the rest cut into connected
chains; each chain's pixels are lifted to rays through the calibrated model (fisheye_model, never
cv2.fisheye: this lens has rays beyond 90 deg) and great circles are fitted to them, splitting a
chain that bends (RANSAC inside it); circles on one plane are merged. Their normals are the n_i^F
of the solver.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import cv2
from guidance_nodes.options import option
import numpy as np

_MAX_CIRCLES_PER_CHAIN = 6
_CHAIN_HYPOTHESES = 48
_NOISE_FLOOR_PX = 0.15    # an edge pixel's position is not known better than this (JPEG, blur)


@dataclass(frozen=True)
class FisheyeLineOptions:
    """Edge detection and great-circle fitting on the fisheye image."""

    blur_sigma_px: float = option(1.0, 'Gaussian blur before the gradients', low=0.0, high=5.0)
    canny_low: float = option(
        3.0, 'Canny hysteresis, low threshold: grey levels per pixel (blurred image)', low=0.1
    )
    canny_high: float = option(8.0, 'Canny hysteresis, high threshold: grey levels per pixel',
                               low=0.1)
    coherence_min: float = option(0.6, 'gradient orientation coherence of an edge pixel, at least '
                                  '(corners and junctions have less)', low=0.0, high=1.0)
    rim_px: int = option(4, 'edges this close to the rim of the image circle are dropped', low=0,
                         high=100)
    min_pixels: int = option(40, 'edge pixels of a line, at least', low=5)
    min_arc_deg: float = option(5.0, 'angle a line spans, at least', low=0.5, high=180.0)
    max_residual_px: float = option(1.0, 'edge pixels lie this close to their great circle',
                                    low=0.05, high=10.0)
    max_gap_px: float = option(6.0, 'a line is cut where its pixels leave a larger gap', low=1.0,
                               high=100.0)
    merge_deg: float = option(0.3, 'circles whose planes are this close are one line', low=0.0,
                              high=5.0)


@dataclass(frozen=True)
class GreatCircle:
    """One straight line of the fisheye image: its plane normal n^F and the edge pixels on it."""

    normal: np.ndarray        # (3,) unit, fisheye frame (sign arbitrary)
    pixels: np.ndarray        # (M, 2) sub-pixel (u, v) of its edge pixels
    rays: np.ndarray          # (M, 3) their unit rays
    rms_px: float             # distance of the pixels from the circle, RMS
    arc_deg: float            # angle between its two ends
    covariance: np.ndarray    # (3, 3) of the normal (rad^2), from the fit's residuals

    @property
    def ends(self) -> tuple[np.ndarray, np.ndarray]:
        """Return the rays at the two ends of the arc."""
        phi = arc_angles(self.normal, self.rays)
        return self.rays[int(np.argmin(phi))], self.rays[int(np.argmax(phi))]


def fit_great_circle(rays: np.ndarray) -> np.ndarray:
    """
    Fit the plane through the centre to unit rays (N, 3).

    Its unit normal n minimises sum (n . r)^2.
    """
    _values, vectors = np.linalg.eigh(rays.T @ rays)
    return vectors[:, 0]


def normal_covariance(normal: np.ndarray, rays: np.ndarray, floor_rad: float) -> np.ndarray:
    """
    Covariance (3, 3) of a fitted circle's normal.

    Residual variance x inverse of the rays' scatter in the circle's plane. A short arc leaves its
    tilt about the arc's middle loose.
    """
    e = rays @ normal
    variance = max(float(e @ e) / max(len(e) - 2, 1), floor_rad ** 2)
    P = np.eye(3) - np.outer(normal, normal)
    return variance * np.linalg.pinv(P @ (rays.T @ rays) @ P, rcond=1e-10, hermitian=True)


def arc_angles(normal: np.ndarray, rays: np.ndarray) -> np.ndarray:
    """Angle (rad) of each ray along the circle of `normal`, from the rays' mean direction."""
    mean = rays.mean(axis=0)
    e1 = mean - (mean @ normal) * normal
    e1 /= max(np.linalg.norm(e1), 1e-12)
    e2 = np.cross(normal, e1)
    return np.arctan2(rays @ e2, rays @ e1)


def pixels_per_radian(model) -> float:
    """
    Return the model's image scale near its optical axis (pixels per radian).

    For thresholds in pixels.
    """
    uv, valid = model.project(np.array([[0.0, 0.0, 1.0], [math.sin(0.05), 0.0, math.cos(0.05)]]))
    return float(np.linalg.norm(uv[1] - uv[0]) / 0.05) if valid.all() else 300.0


def edge_pixels(grey: np.ndarray, valid: np.ndarray,
                options: FisheyeLineOptions) -> tuple[np.ndarray, np.ndarray]:
    """Sub-pixel (u, v) of coherent Canny edge pixels (N, 2) and their chain labels (N,)."""
    image = grey.astype(np.float32)
    if options.blur_sigma_px > 0:
        image = cv2.GaussianBlur(image, (0, 0), options.blur_sigma_px)
    gx = cv2.Sobel(image, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(image, cv2.CV_32F, 0, 1, ksize=3)
    edges = cv2.Canny(np.rint(gx).astype(np.int16), np.rint(gy).astype(np.int16),
                      # Sobel gain 8
                      options.canny_low * 8, options.canny_high * 8, L2gradient=True) > 0
    inside = cv2.erode(valid.astype(np.uint8), np.ones((3, 3), np.uint8),
                       iterations=max(1, options.rim_px)) > 0
    edges &= inside & (_coherence(gx, gy) >= options.coherence_min)
    count, labels = cv2.connectedComponents(edges.astype(np.uint8), connectivity=8)
    v, u = np.nonzero(edges)
    lab = labels[v, u]
    sizes = np.bincount(lab, minlength=count)
    keep = sizes[lab] >= options.min_pixels
    u, v, lab = u[keep], v[keep], lab[keep]
    if not len(u):
        return np.zeros((0, 2)), lab
    return _subpixel(np.hypot(gx, gy), gx, gy, u, v), lab


def _coherence(gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """
    Return ((l1 - l2) / (l1 + l2))^2 of the structure tensor.

    It is 1 along a straight edge, low at corners.
    """
    jxx = cv2.GaussianBlur(gx * gx, (0, 0), 1.5)
    jyy = cv2.GaussianBlur(gy * gy, (0, 0), 1.5)
    jxy = cv2.GaussianBlur(gx * gy, (0, 0), 1.5)
    return ((jxx - jyy) ** 2 + 4 * jxy ** 2) / np.maximum((jxx + jyy) ** 2, 1e-6)


def _subpixel(mag: np.ndarray, gx: np.ndarray, gy: np.ndarray, u: np.ndarray,
              v: np.ndarray) -> np.ndarray:
    """Edge positions moved along the gradient to the parabola vertex of its magnitude."""
    g = np.stack([gx[v, u], gy[v, u]], axis=1)
    d = g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-6)
    uv = np.stack([u, v], axis=1).astype(np.float32)

    def sample(points: np.ndarray) -> np.ndarray:
        mx = np.ascontiguousarray(points[:, 0].reshape(1, -1))
        my = np.ascontiguousarray(points[:, 1].reshape(1, -1))
        return cv2.remap(mag, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)[0]

    m0, minus, plus = mag[v, u], sample(uv - d), sample(uv + d)
    curvature = minus - 2 * m0 + plus
    offset = np.where(curvature < -1e-6, 0.5 * (minus
                                                - plus) / np.where(curvature < -1e-6, curvature,
                                                                   -1.0), 0.0)
    return uv.astype(np.float64) + np.clip(offset, -0.5, 0.5)[:, None] * d


def _runs(phi: np.ndarray, max_gap_rad: float) -> list[np.ndarray]:
    """Index sets of the contiguous runs of angles along a circle (cut at larger gaps)."""
    order = np.argsort(phi)
    cuts = np.flatnonzero(np.diff(phi[order]) > max_gap_rad) + 1
    return np.split(order, cuts)


class _Fitter:
    """Great circles of the chains of one image (thresholds converted to angles once)."""

    def __init__(self, model, options: FisheyeLineOptions) -> None:
        self.options = options
        self.scale = pixels_per_radian(model)
        self.tol = options.max_residual_px / self.scale
        self.gap = options.max_gap_px / self.scale
        self.min_arc = math.radians(options.min_arc_deg)
        self.floor = _NOISE_FLOOR_PX / self.scale

    def segment(self, pixels: np.ndarray, rays: np.ndarray) -> GreatCircle | None:
        """Return the circle of these pixels when they fit one closely enough, long enough."""
        if len(rays) < self.options.min_pixels:
            return None
        n = fit_great_circle(rays)
        e = np.abs(rays @ n)
        if e.max() > self.tol:
            return None
        phi = arc_angles(n, rays)
        arc = float(phi.max() - phi.min())
        if arc < self.min_arc:
            return None
        rms = float(np.sqrt(np.mean(e * e))) * self.scale
        return GreatCircle(n, pixels, rays, rms, math.degrees(arc),
                           normal_covariance(n, rays, self.floor))

    def chain(self, pixels: np.ndarray, rays: np.ndarray,
              rng: np.random.Generator) -> list[GreatCircle]:
        """Circles in one chain of edge pixels: whole, or found one by one with RANSAC."""
        whole = self.segment(pixels, rays)
        if whole is not None:
            return [whole]
        out: list[GreatCircle] = []
        remaining = np.arange(len(rays))
        for _ in range(_MAX_CIRCLES_PER_CHAIN):
            if len(remaining) < self.options.min_pixels:
                break
            found = self._best_run(rays[remaining], rng)
            if found is None:
                break
            circle = self.segment(pixels[remaining[found]], rays[remaining[found]])
            if circle is not None:
                out.append(circle)
            remaining = np.delete(remaining, found)
        return out

    def _best_run(self, rays: np.ndarray, rng: np.random.Generator) -> np.ndarray | None:
        """
        Return indices of the longest contiguous run of inliers.

        The inliers are those of the best of a few two-ray circles.
        """
        i = rng.integers(0, len(rays), _CHAIN_HYPOTHESES)
        j = np.clip(i + rng.integers(-40, 41, _CHAIN_HYPOTHESES), 0, len(rays) - 1)
        normals = np.cross(rays[i], rays[j])
        norm = np.linalg.norm(normals, axis=1)
        ok = norm > 1e-4
        if not ok.any():
            return None
        normals = normals[ok] / norm[ok, None]
        counts = np.count_nonzero(np.abs(rays @ normals.T) <= self.tol, axis=0)
        n = normals[int(np.argmax(counts))]
        for _ in range(2):   # refit on the inliers, then take them again
            inl = np.flatnonzero(np.abs(rays @ n) <= self.tol)
            if len(inl) < 3:
                return None
            n = fit_great_circle(rays[inl])
        inl = np.flatnonzero(np.abs(rays @ n) <= self.tol)
        runs = _runs(arc_angles(n, rays[inl]), self.gap)
        best = max(runs, key=len)
        return inl[best] if len(best) >= self.options.min_pixels else None

    def merge(self, circles: list[GreatCircle]) -> list[GreatCircle]:
        """
        Join circles that lie on one plane through the centre.

        Such circles are a line broken by a gap or junction.
        """
        circles = sorted(circles, key=lambda c: -len(c.rays))
        cos_merge = math.cos(math.radians(self.options.merge_deg))
        out: list[GreatCircle] = []
        for c in circles:
            for k, kept in enumerate(out):
                if abs(float(c.normal @ kept.normal)) < cos_merge:
                    continue
                joined = self.segment(np.concatenate([kept.pixels, c.pixels]),
                                      np.concatenate([kept.rays, c.rays]))
                if joined is not None:
                    out[k] = joined
                    break
            else:
                out.append(c)
        return out


def fisheye_lines(bgr: np.ndarray, model, *, options: FisheyeLineOptions = FisheyeLineOptions(),
                  seed: int = 0) -> list[GreatCircle]:
    """Great circles of the straight edges in a fisheye image (BGR or grey), longest first."""
    grey = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY) if bgr.ndim == 3 else bgr
    _rays, valid = model.pixel_rays()
    if grey.shape != valid.shape:
        raise ValueError(
            f'image is {grey.shape[1]}x{grey.shape[0]}, the model'
            f' {valid.shape[1]}x{valid.shape[0]}')
    pixels, labels = edge_pixels(grey, valid, options)
    rays, ok = model.unproject(pixels)
    pixels, rays, labels = pixels[ok], rays[ok], labels[ok]
    fitter = _Fitter(model, options)
    rng = np.random.default_rng(seed)
    order = np.argsort(labels, kind='stable')
    bounds = np.flatnonzero(np.diff(labels[order])) + 1
    circles: list[GreatCircle] = []
    for idx in np.split(order, bounds):
        if len(idx) >= options.min_pixels:
            circles.extend(fitter.chain(pixels[idx], rays[idx], rng))
    return sorted(fitter.merge(circles), key=lambda c: -len(c.rays))


def distance_px(circle: GreatCircle, model) -> np.ndarray:
    """
    Return the image distance (pixels) of each of the circle's edge pixels.

    Measured from the circle drawn through the model.
    """
    on_circle = circle.rays - np.outer(circle.rays @ circle.normal, circle.normal)
    on_circle /= np.linalg.norm(on_circle, axis=1, keepdims=True)
    uv, valid = model.project(on_circle)
    d = np.linalg.norm(uv - circle.pixels, axis=1)
    return np.where(valid, d, np.nan)


def circle_polyline(normal: np.ndarray, start: np.ndarray, end: np.ndarray, model, *,
                    step_deg: float = 0.25) -> np.ndarray:
    """
    Return pixels (K, 2) of the arc of a great circle between two rays, for drawing.

    NaN where unseen.
    """
    e1 = start - (start @ normal) * normal
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    stop = math.atan2(float(end @ e2), float(end @ e1))
    angles = np.linspace(0.0, stop, max(2, int(abs(math.degrees(stop)) / step_deg) + 1))
    rays = np.outer(np.cos(angles), e1) + np.outer(np.sin(angles), e2)
    uv, _valid = model.project(rays)
    return uv

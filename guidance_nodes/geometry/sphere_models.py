# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Fisheye models of points projected through unit spheres: double sphere and unified (Mei).

Both work on whole arrays with the conventions of camera_models (optical frame, (u, v) pixels,
NaN and valid=False outside the field of view, cached pixel_rays()).

Double sphere (Usenko, Demmel, Cremers, 3DV 2018; Basalt ``ds``, Kalibr ``ds``), for a point
(x, y, z) at distance d1 from the centre:
    k = xi d1 + z,  d2 = sqrt(x^2 + y^2 + k^2),  s = alpha d2 + (1 - alpha) k,
    u = fx x / s + cx,  v = fy y / s + cy,
defined where z > -w2 d1 with w1 = alpha / (1 - alpha) (alpha <= 0.5) or (1 - alpha) / alpha,
w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1); its inverse is in closed form.

Unified (Geyer-Daniilidis / Mei 2007; Kalibr ``omni``, OpenCV omnidir; Basalt ``ucm`` with
alpha = xi / (1 + xi)): m = (x, y) / (z + xi d), then Kalibr's radial-tangential distortion
(k1, k2, p1, p2) of m, then u = fx m_d,x + cx, v = fy m_d,y + cy; defined where z > -w d with
w = xi (xi <= 1) or 1 / xi. The distortion is inverted by Newton's method (2x2 per pixel).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.geometry.camera_models import _as_pixels
from guidance_nodes.geometry.camera_models import _as_points
from guidance_nodes.geometry.camera_models import _mark_invalid
from guidance_nodes.geometry.camera_models import FocalModel
import numpy as np

_NEWTON_STEPS = 20
_CONVERGED = 1e-10   # normalised image coordinates: ~1e-7 px at a focal length of 1000 px


def _limit_rad(cos_limit: float) -> float:
    """Return the angle off the axis where a model stops being defined (z > -cos_limit * d)."""
    return math.acos(max(-1.0, min(1.0, -cos_limit)))


@dataclass(frozen=True, eq=False)
class DoubleSphereModel(FocalModel):
    xi: float
    alpha: float
    fov_deg: float

    @property
    def _w2(self) -> float:
        a, xi = self.alpha, self.xi
        w1 = a / (1 - a) if a <= 0.5 else (1 - a) / a
        return (w1 + xi) / math.sqrt(2 * w1 * xi + xi * xi + 1)

    @property
    def max_angle_rad(self) -> float:
        return min(math.radians(self.fov_deg) / 2, _limit_rad(self._w2))

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = _as_points(points)
        x, y, z = p[:, 0], p[:, 1], p[:, 2]
        d1 = np.linalg.norm(p, axis=1)
        k = self.xi * d1 + z
        s = self.alpha * np.sqrt(x * x + y * y + k * k) + (1 - self.alpha) * k
        with np.errstate(divide='ignore', invalid='ignore'):
            uv = np.stack([self.fx * x / s + self.cx, self.fy * y / s + self.cy], axis=1)
        valid = (
            (d1 > 1e-12) & (z > -self._w2 * d1) & (s > 0)
            & (self._off_axis_rad(p) <= self.max_angle_rad)
            & self._in_image(np.nan_to_num(uv, nan=-1e9)))
        return _mark_invalid(uv, valid), valid

    def unproject(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        px = _as_pixels(uv)
        a, xi = self.alpha, self.xi
        mx = (px[:, 0] - self.cx) / self.fx
        my = (px[:, 1] - self.cy) / self.fy
        r2 = mx * mx + my * my
        defined = np.full(len(px), True) if a <= 0.5 else r2 < 1 / (2 * a - 1)
        r2 = np.where(defined, r2, 0.0)
        mz = (1 - a * a * r2) / (a * np.sqrt(1 - (2 * a - 1) * r2) + 1 - a)
        k = (mz * xi + np.sqrt(mz * mz + (1 - xi * xi) * r2)) / (mz * mz + r2)
        rays = np.stack([k * mx, k * my, k * mz - xi], axis=1)
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
        valid = defined & self._in_image(px) & (self._off_axis_rad(rays) <= self.max_angle_rad)
        return _mark_invalid(rays, valid), valid


def radtan_distort(m: np.ndarray, coeffs: tuple[float, float, float, float]) -> np.ndarray:
    """Kalibr's (and OpenCV's) radial-tangential distortion of normalised points (N, 2)."""
    k1, k2, p1, p2 = coeffs
    x, y = m[:, 0], m[:, 1]
    r2 = x * x + y * y
    radial = r2 * (k1 + k2 * r2)
    return np.stack([x + x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                     y + y * radial + 2 * p2 * x * y + p1 * (r2 + 2 * y * y)], axis=1)


def radtan_jacobian(m: np.ndarray, coeffs: tuple[float, float, float, float]) -> np.ndarray:
    """(N, 2, 2) derivative of radtan_distort with respect to (x, y)."""
    k1, k2, p1, p2 = coeffs
    x, y = m[:, 0], m[:, 1]
    r2 = x * x + y * y
    radial = r2 * (k1 + k2 * r2)
    slope = 2 * (k1 + 2 * k2 * r2)           # d(radial)/d(r2) times 2
    cross = x * y * slope + 2 * p1 * x + 2 * p2 * y
    J = np.empty((len(m), 2, 2))
    J[:, 0, 0] = 1 + radial + x * x * slope + 2 * p1 * y + 6 * p2 * x
    J[:, 0, 1] = cross
    J[:, 1, 0] = cross
    J[:, 1, 1] = 1 + radial + y * y * slope + 2 * p2 * x + 6 * p1 * y
    return J


def radtan_undistort(md: np.ndarray, coeffs: tuple[float, float, float,
                                                   float]) -> tuple[np.ndarray, np.ndarray]:
    """Normalised points m with radtan_distort(m) = md (Newton), and where it converged."""
    m = md.copy()
    if not any(coeffs):
        return m, np.full(len(m), True)
    # diverging far outside the image
    with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
        for _ in range(_NEWTON_STEPS):
            residual = radtan_distort(m, coeffs) - md
            # NaN counts as done
            if not np.any(np.linalg.norm(residual, axis=1) >= _CONVERGED / 10):
                break
            J = radtan_jacobian(m, coeffs)
            det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
            safe = np.where(np.abs(det) > 1e-12, det, 1e-12)
            m = m - np.stack([(J[:, 1, 1] * residual[:, 0] - J[:, 0, 1] * residual[:, 1]) / safe,
                              (J[:, 0, 0] * residual[:, 1] - J[:, 1, 0] * residual[:, 0]) / safe],
                             axis=1)
        converged = np.linalg.norm(radtan_distort(m, coeffs) - md, axis=1) < _CONVERGED
        return m, converged & _unfolded(m, coeffs)


def _unfolded(m: np.ndarray, coeffs: tuple[float, float, float, float]) -> np.ndarray:
    """Where the distortion keeps its orientation (beyond a fold two rays would share a pixel)."""
    J = radtan_jacobian(m, coeffs)
    return J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0] > 0


@dataclass(frozen=True, eq=False)
class UnifiedModel(FocalModel):
    xi: float
    radtan: tuple[float, float, float, float]
    fov_deg: float

    @property
    def _w(self) -> float:
        return self.xi if self.xi <= 1 else 1 / self.xi

    @property
    def max_angle_rad(self) -> float:
        return min(math.radians(self.fov_deg) / 2, _limit_rad(self._w))

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = _as_points(points)
        d = np.linalg.norm(p, axis=1)
        denom = p[:, 2] + self.xi * d
        with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
            m = p[:, :2] / denom[:, None]
            md = radtan_distort(m, self.radtan)
            uv = np.stack([self.fx * md[:, 0] + self.cx, self.fy * md[:, 1] + self.cy], axis=1)
            unfolded = _unfolded(np.nan_to_num(m), self.radtan)
        valid = (
            (d > 1e-12) & (p[:, 2] > -self._w * d) & (denom > 0) & unfolded
            & (self._off_axis_rad(p) <= self.max_angle_rad)
            & self._in_image(np.nan_to_num(uv, nan=-1e9)))
        return _mark_invalid(uv, valid), valid

    def unproject(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        px = _as_pixels(uv)
        md = np.stack([(px[:, 0] - self.cx) / self.fx, (px[:, 1] - self.cy) / self.fy], axis=1)
        m, converged = radtan_undistort(md, self.radtan)
        m = np.where(converged[:, None], m, 0.0)
        r2 = np.sum(m * m, axis=1)
        xi = self.xi
        defined = converged if xi <= 1 else converged & (r2 < 1 / (xi * xi - 1))
        r2 = np.where(defined, r2, 0.0)
        factor = (xi + np.sqrt(1 + (1 - xi * xi) * r2)) / (1 + r2)
        rays = np.concatenate([factor[:, None] * m, (factor - xi)[:, None]], axis=1)
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
        valid = defined & self._in_image(px) & (self._off_axis_rad(rays) <= self.max_angle_rad)
        return _mark_invalid(rays, valid), valid


__all__ = ['DoubleSphereModel', 'UnifiedModel', 'radtan_distort', 'radtan_jacobian',
           'radtan_undistort']

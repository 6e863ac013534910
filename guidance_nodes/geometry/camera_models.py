# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Camera models of the rig.

Pinhole (depth), equidistant fisheye and OCamCalib (Scaramuzza); the double sphere and unified
(Mei) fisheye models are in sphere_models.

Every model works on whole arrays: ``project`` maps (N, 3) points in the camera's optical
frame (x right, y down, z forward) to (N, 2) pixels (u = column, v = row, pixel centres at
integers) and ``unproject`` maps (N, 2) pixels to (N, 3) unit rays. Both also return a
validity mask: a point behind the camera or outside the field of view, or a pixel outside the
image or the image circle, is invalid (its coordinates are NaN), never wrapped around.
``pixel_rays()`` gives the rays of every pixel, computed once per model and cached.

OpenCV's cv2.fisheye is not used: it cannot represent directions 90 deg or more off the axis.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from pathlib import Path

from guidance_nodes.errors import CalibrationError
from guidance_nodes.rig import DepthIntrinsics
from guidance_nodes.rig import FisheyeIntrinsics
import numpy as np

_NEWTON_STEPS = 12


class CameraModel:
    """Shared machinery: image size, field of view and cached per-pixel rays."""

    width: int
    height: int
    max_angle_rad: float   # half field of view, from the optical axis

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def unproject(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def pixel_grid(self) -> np.ndarray:
        """(H*W, 2) pixel centres (u, v) in row-major order."""
        v, u = np.mgrid[0:self.height, 0:self.width]
        return np.stack([u.ravel(), v.ravel()], axis=1).astype(np.float64)

    @functools.cached_property
    def _pixel_rays(self) -> tuple[np.ndarray, np.ndarray]:
        rays, valid = self.unproject(self.pixel_grid())
        rays = rays.reshape(self.height, self.width, 3).astype(np.float32)
        rays.setflags(write=False)
        valid = valid.reshape(self.height, self.width)
        valid.setflags(write=False)
        return rays, valid

    def pixel_rays(self) -> tuple[np.ndarray, np.ndarray]:
        """
        Return unit rays (H, W, 3) float32 of every pixel and their validity (H, W).

        Read-only, cached.
        """
        return self._pixel_rays

    def _in_image(self, uv: np.ndarray) -> np.ndarray:
        u, v = uv[:, 0], uv[:, 1]
        return (u >= -0.5) & (u <= self.width - 0.5) & (v >= -0.5) & (v <= self.height - 0.5)

    def _off_axis_rad(self, points: np.ndarray) -> np.ndarray:
        return np.arctan2(np.hypot(points[:, 0], points[:, 1]), points[:, 2])


def _as_points(points: np.ndarray) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f'points must have shape (N, 3), got {p.shape}')
    return p


def _as_pixels(uv: np.ndarray) -> np.ndarray:
    p = np.asarray(uv, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f'pixels must have shape (N, 2), got {p.shape}')
    return p


def _mark_invalid(values: np.ndarray, valid: np.ndarray) -> np.ndarray:
    values[~valid] = np.nan
    return values


@dataclass(frozen=True, eq=False)
class FocalModel(CameraModel):
    """
    A model with focal lengths and a principal point in pixels.

    Every one here but OCamCalib's.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float


@dataclass(frozen=True, eq=False)
class PinholeModel(FocalModel):

    @property
    def max_angle_rad(self) -> float:
        corner = math.hypot(max(self.cx, self.width - self.cx) / self.fx,
                            max(self.cy, self.height - self.cy) / self.fy)
        return math.atan(corner)

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = _as_points(points)
        z = p[:, 2]
        front = z > 1e-9
        with np.errstate(divide='ignore', invalid='ignore'):
            uv = np.stack([self.fx * p[:, 0] / z + self.cx, self.fy * p[:, 1] / z + self.cy],
                          axis=1)
        valid = front & self._in_image(np.nan_to_num(uv, nan=-1e9))
        return _mark_invalid(uv, valid), valid

    def unproject(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        px = _as_pixels(uv)
        rays = np.stack([(px[:, 0] - self.cx) / self.fx, (px[:, 1] - self.cy) / self.fy,
                         np.ones(len(px))], axis=1)
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
        valid = self._in_image(px)
        return _mark_invalid(rays, valid), valid

    def backproject(self, depth_m: np.ndarray) -> np.ndarray:
        """Points (H, W, 3) in metres from a depth image (z along the axis; NaN stays NaN)."""
        if depth_m.shape != (self.height, self.width):
            raise ValueError(f'depth image is {depth_m.shape[1]}x{depth_m.shape[0]}, '
                             f'the model is {self.width}x{self.height}')
        x_over_z, y_over_z = self._normalised_grid
        z = depth_m.astype(np.float32, copy=False)
        return np.stack([x_over_z * z, y_over_z * z, z], axis=-1)

    @functools.cached_property
    def _normalised_grid(self) -> tuple[np.ndarray, np.ndarray]:
        u = (np.arange(self.width, dtype=np.float32) - self.cx) / self.fx
        v = (np.arange(self.height, dtype=np.float32) - self.cy) / self.fy
        return np.broadcast_to(u[None, :], (self.height, self.width)), \
            np.broadcast_to(v[:, None], (self.height, self.width))


@dataclass(frozen=True, eq=False)
class EquidistantModel(FocalModel):
    """Kannala-Brandt: theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)."""

    k: tuple[float, float, float, float]
    fov_deg: float

    @property
    def max_angle_rad(self) -> float:
        return math.radians(self.fov_deg) / 2

    def _distort(self, theta: np.ndarray) -> np.ndarray:
        t2 = theta * theta
        k1, k2, k3, k4 = self.k
        return theta * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))))

    def _distort_slope(self, theta: np.ndarray) -> np.ndarray:
        t2 = theta * theta
        k1, k2, k3, k4 = self.k
        return 1 + t2 * (3 * k1 + t2 * (5 * k2 + t2 * (7 * k3 + t2 * 9 * k4)))

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = _as_points(points)
        theta = self._off_axis_rad(p)
        phi = np.arctan2(p[:, 1], p[:, 0])
        theta_d = self._distort(theta)
        uv = np.stack([self.fx * theta_d * np.cos(phi) + self.cx,
                       self.fy * theta_d * np.sin(phi) + self.cy], axis=1)
        nonzero = np.linalg.norm(p, axis=1) > 1e-12
        valid = nonzero & (theta <= self.max_angle_rad) & self._in_image(uv)
        return _mark_invalid(uv, valid), valid

    def unproject(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        px = _as_pixels(uv)
        mx = (px[:, 0] - self.cx) / self.fx
        my = (px[:, 1] - self.cy) / self.fy
        theta_d = np.hypot(mx, my)
        theta = self._undistort(theta_d)
        phi = np.arctan2(my, mx)
        s = np.sin(theta)
        rays = np.stack([s * np.cos(phi), s * np.sin(phi), np.cos(theta)], axis=1)
        converged = np.abs(self._distort(theta) - theta_d) < 1e-9
        valid = self._in_image(px) & converged & (theta <= self.max_angle_rad) \
            & (self._distort_slope(theta) > 0)
        return _mark_invalid(rays, valid), valid

    def _undistort(self, theta_d: np.ndarray) -> np.ndarray:
        """Solve theta_d = distort(theta) by Newton's method (identity when k = 0)."""
        theta = theta_d.copy()
        if not any(self.k):
            return theta
        for _ in range(_NEWTON_STEPS):
            slope = self._distort_slope(theta)
            theta = theta - (self._distort(theta)
                             - theta_d) / np.where(np.abs(slope) > 1e-9, slope, 1e-9)
        return theta


@dataclass(frozen=True)
class OcamCalib:
    """The contents of OCamCalib's calib_results.txt (row/column convention of the C code)."""

    pol: tuple[float, ...]      # cam2world polynomial, ascending powers of rho; pol[0] < 0
    invpol: tuple[float, ...]   # world2cam polynomial, ascending powers of theta
    xc: float                   # centre row, 0-based
    yc: float                   # centre column, 0-based
    c: float
    d: float
    e: float
    height: int
    width: int


def read_ocam_calib(path: str | Path) -> OcamCalib:
    """
    Parse calib_results.txt.

    Pol, invpol (each as length then coefficients), centre, c d e, size.
    """
    path = Path(path)
    try:
        lines = [ln.split() for ln in path.read_text().splitlines()]
    except OSError as err:
        raise CalibrationError(
            f'cannot read the OCamCalib file {path}: {err.strerror or err}'
        ) from None
    rows = [row for row in lines if row and not row[0].startswith('#')]
    try:
        values = [[float(x) for x in row] for row in rows[:5]]
        pol = tuple(values[0][1:1 + int(values[0][0])])
        invpol = tuple(values[1][1:1 + int(values[1][0])])
        (xc, yc), (c, d, e), (height, width) = values[2][:2], values[3][:3], values[4][:2]
    except (ValueError, IndexError):
        raise CalibrationError(
            f'{path} is not an OCamCalib calib_results.txt (expected 5 data lines: '
            'pol, invpol, centre, affine, size)'
        ) from None
    if len(pol) != int(values[0][0]) or len(invpol) != int(values[1][0]) or not pol or not invpol:
        raise CalibrationError(f'{path}: a polynomial has fewer coefficients than its length says')
    if pol[0] >= 0:
        raise CalibrationError(
            f'{path}: pol[0] must be negative (camera looks along -z), got {pol[0]}'
        )
    return OcamCalib(pol=pol, invpol=invpol, xc=xc, yc=yc, c=c, d=d, e=e,
                     height=int(height), width=int(width))


def ocam_cam2world(calib: OcamCalib, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Compute OCamCalib's cam2world, exactly: unit rays (N, 3) in OCamCalib's own frame."""
    invdet = 1.0 / (calib.c - calib.d * calib.e)
    xp = invdet * ((rows - calib.xc) - calib.d * (cols - calib.yc))
    yp = invdet * (-calib.e * (rows - calib.xc) + calib.c * (cols - calib.yc))
    r = np.hypot(xp, yp)
    zp = np.polynomial.polynomial.polyval(r, calib.pol)
    rays = np.stack([xp, yp, zp], axis=-1)
    return rays / np.linalg.norm(rays, axis=-1, keepdims=True)


def ocam_world2cam(calib: OcamCalib, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Compute OCamCalib's world2cam, exactly: (rows, cols) of points (N, 3) in its own frame."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    norm = np.hypot(x, y)
    on_axis = norm == 0
    safe = np.where(on_axis, 1.0, norm)
    theta = np.arctan(z / safe)
    rho = np.polynomial.polynomial.polyval(theta, calib.invpol)
    xs = np.where(on_axis, 0.0, x / safe * rho)
    ys = np.where(on_axis, 0.0, y / safe * rho)
    return xs * calib.c + ys * calib.d + calib.xc, xs * calib.e + ys + calib.yc


@dataclass(frozen=True, eq=False)
class OcamModel(CameraModel):
    """
    Scaramuzza's model in this contract's optical frame.

    OCamCalib's frame has x along image rows (down), y along columns (right) and the camera
    looking along -z, so x_optical = y_ocam, y_optical = x_ocam, z_optical = -z_ocam; its
    pixel (row, column) is our (v, u). ``project`` starts from OCamCalib's world2cam (the
    invpol approximation) and refines it with Newton steps on cam2world's polynomial, so that
    project and unproject are exact inverses all the way to the edge of the field of view.
    """

    calib: OcamCalib
    fov_deg: float

    @property
    def width(self) -> int:
        return self.calib.width

    @property
    def height(self) -> int:
        return self.calib.height

    @property
    def max_angle_rad(self) -> float:
        return math.radians(self.fov_deg) / 2

    def unproject(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        px = _as_pixels(uv)
        ocam = ocam_cam2world(self.calib, px[:, 1], px[:, 0])
        rays = np.stack([ocam[:, 1], ocam[:, 0], -ocam[:, 2]], axis=1)
        valid = self._in_image(px) & (self._off_axis_rad(rays) <= self.max_angle_rad)
        return _mark_invalid(rays, valid), valid

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = _as_points(points)
        ocam = np.stack([p[:, 1], p[:, 0], -p[:, 2]], axis=1)
        rows, cols = ocam_world2cam(self.calib, ocam)
        rho = self._refine_rho(self._rho_of(rows, cols), self._off_axis_rad(p))
        rows, cols = self._pixel_at(ocam, rho)
        uv = np.stack([cols, rows], axis=1)
        nonzero = np.linalg.norm(p, axis=1) > 1e-12
        valid = nonzero & (self._off_axis_rad(p) <= self.max_angle_rad) & self._in_image(uv) \
            & np.isfinite(uv).all(axis=1)
        return _mark_invalid(uv, valid), valid

    def _rho_of(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        cal = self.calib
        invdet = 1.0 / (cal.c - cal.d * cal.e)
        xp = invdet * ((rows - cal.xc) - cal.d * (cols - cal.yc))
        yp = invdet * (-cal.e * (rows - cal.xc) + cal.c * (cols - cal.yc))
        return np.hypot(xp, yp)

    def _refine_rho(self, rho: np.ndarray, alpha: np.ndarray) -> np.ndarray:
        """
        Refine rho by Newton on g(rho) = atan2(rho, -pol(rho)) - alpha.

        alpha is the angle off the optical axis.
        """
        pol = np.asarray(self.calib.pol)
        dpol = np.polynomial.polynomial.polyder(pol)
        for _ in range(4):
            f = np.polynomial.polynomial.polyval(rho, pol)
            df = np.polynomial.polynomial.polyval(rho, dpol)
            g = np.arctan2(rho, -f) - alpha
            dg = (-f + rho * df) / (rho * rho + f * f)
            rho = rho - g / np.where(np.abs(dg) > 1e-12, dg, 1e-12)
        return rho

    def _pixel_at(self, ocam: np.ndarray, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        cal = self.calib
        norm = np.hypot(ocam[:, 0], ocam[:, 1])
        safe = np.where(norm == 0, 1.0, norm)
        xs = np.where(norm == 0, 0.0, ocam[:, 0] / safe * rho)
        ys = np.where(norm == 0, 0.0, ocam[:, 1] / safe * rho)
        return xs * cal.c + ys * cal.d + cal.xc, xs * cal.e + ys + cal.yc


@functools.lru_cache(maxsize=8)
def depth_model(intrinsics: DepthIntrinsics) -> PinholeModel:
    """Return the depth camera's pinhole model; one instance (and ray cache) per calibration."""
    i = intrinsics
    return PinholeModel(width=i.width, height=i.height, fx=i.fx, fy=i.fy, cx=i.cx, cy=i.cy)


@functools.lru_cache(maxsize=8)
def fisheye_model(intrinsics: FisheyeIntrinsics) -> CameraModel:
    """Return the fisheye's model from the rig; one instance (and ray cache) per calibration."""
    i = intrinsics
    if i.model in ('ds', 'omni'):
        # it builds on this module's CameraModel
        from guidance_nodes.geometry import sphere_models
        if i.model == 'ds':
            return sphere_models.DoubleSphereModel(width=i.width, height=i.height, fx=i.fx,
                                                   fy=i.fy, cx=i.cx,
                                                   cy=i.cy, xi=i.xi, alpha=i.alpha,
                                                   fov_deg=i.fov_deg)
        return sphere_models.UnifiedModel(width=i.width, height=i.height, fx=i.fx, fy=i.fy,
                                          cx=i.cx, cy=i.cy,
                                          xi=i.xi, radtan=i.radtan, fov_deg=i.fov_deg)
    if i.model == 'ocam':
        if i.ocam_file is None:
            raise CalibrationError('fisheye.model is ocam but fisheye.ocam_file is not set')
        calib = read_ocam_calib(i.ocam_file)
        if (calib.width, calib.height) != (i.width, i.height):
            raise CalibrationError(f'{i.ocam_file} is for {calib.width}x{calib.height} images, '
                                   f'the rig says {i.width}x{i.height}')
        return OcamModel(calib=calib, fov_deg=i.fov_deg)
    return EquidistantModel(width=i.width, height=i.height, fx=i.fx, fy=i.fy, cx=i.cx, cy=i.cy,
                            k=i.k, fov_deg=i.fov_deg)

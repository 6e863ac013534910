# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The vertical-preserving view: the fisheye resampled so that world-vertical lines are columns.

The fisheye is resampled into a "cylindrical" view around the floor normal: each column is a
bearing (azimuth) around the normal, each row an elevation angle above the horizontal. Every
world-vertical line then is one image column, whatever the lens and the camera's pitch
(floor_boundary.py and lines.py work on its columns).

Frames: the view frame has the axes of user_footprint (x forward, y left, z up along the floor
normal) and its origin at the fisheye's optical centre.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import math

import cv2
from guidance_nodes.doors.options import ViewSpec
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.projection_table import project_by_table
import numpy as np


@dataclass(frozen=True, eq=False)
class VerticalView:
    """Geometry of one vertical-preserving view and its remap tables into the fisheye."""

    spec: ViewSpec
    T_footprint_fisheye: np.ndarray = field(repr=False)  # 4x4, fisheye points -> user_footprint
    # (H, W) float32 fisheye column per view pixel
    map_u: np.ndarray = field(repr=False)
    map_v: np.ndarray = field(repr=False)
    # (H, W) bool, view pixel inside the fisheye
    valid: np.ndarray = field(repr=False)
    # (width, height) of the fisheye the maps address
    source_size: tuple[int, int] = (0, 0)
    # derived tables, built once
    tables: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def camera_xy(self) -> np.ndarray:
        return self.T_footprint_fisheye[:2, 3]

    @property
    def camera_height_m(self) -> float:
        return float(self.T_footprint_fisheye[2, 3])

    @property
    def azimuth_step_rad(self) -> float:
        return math.radians(2 * self.spec.azimuth_max_deg) / (self.spec.width_px - 1)

    @property
    def elevation_step_rad(self) -> float:
        s = self.spec
        return math.radians(s.elevation_max_deg - s.elevation_min_deg) / (s.height_px - 1)

    def azimuth_of_col(self, col: np.ndarray) -> np.ndarray:
        return math.radians(self.spec.azimuth_max_deg) - np.asarray(col,
                                                                    float) * self.azimuth_step_rad

    def col_of_azimuth(self, azimuth_rad: np.ndarray) -> np.ndarray:
        return (math.radians(self.spec.azimuth_max_deg) - np.asarray(azimuth_rad, float)) \
            / self.azimuth_step_rad

    def elevation_of_row(self, row: np.ndarray) -> np.ndarray:
        return (
            math.radians(self.spec.elevation_max_deg)
            - np.asarray(row, float) * self.elevation_step_rad)

    def row_of_elevation(self, elevation_rad: np.ndarray) -> np.ndarray:
        return (math.radians(self.spec.elevation_max_deg) - np.asarray(elevation_rad, float)) \
            / self.elevation_step_rad

    def pixel_of_points(self, points_footprint: np.ndarray) -> np.ndarray:
        """(col, row) float view coordinates of (..., 3) user_footprint points."""
        rel = np.asarray(points_footprint, float) - self.T_footprint_fisheye[:3, 3]
        azimuth = np.arctan2(rel[..., 1], rel[..., 0])
        elevation = np.arctan2(rel[..., 2], np.hypot(rel[..., 0], rel[..., 1]))
        return np.stack([self.col_of_azimuth(azimuth), self.row_of_elevation(elevation)], axis=-1)

    def sample(self, image: np.ndarray, *, nearest: bool = False,
               rows: tuple[int, int] | None = None) -> np.ndarray:
        """
        Resample the fisheye image (or mask) into this view; outside the fisheye is 0.

        The image may be the fisheye at full size or reduced by an integer factor (a JPEG decoded
        with IMREAD_REDUCED_COLOR_2); `rows` = (first, stop) computes only those view rows (the
        rest stay 0). Nearest sampling rounds to the nearest pixel; bilinear uses fixed-point
        tables.
        """
        h, w = self.spec.height_px, self.spec.width_px
        first, stop = (0, h) if rows is None else (int(np.clip(rows[0], 0, h)),
                                                   int(np.clip(rows[1], 0, h)))
        out = np.zeros((h, w) + image.shape[2:], image.dtype)
        if stop <= first:
            return out
        reduction = self._reduction(image)
        band = slice(first, stop)
        if nearest:
            map_u, map_v = self._maps(reduction, band)
            cv2.remap(image, map_u, map_v, cv2.INTER_NEAREST, dst=out[band],
                      borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        else:   # fixed-point tables: bilinear remaps about twice as fast
            fixed, fraction = cv2.convertMaps(*self._maps(reduction, band), cv2.CV_16SC2)
            cv2.remap(image, fixed, fraction, cv2.INTER_LINEAR, dst=out[band],
                      borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        return out

    def sample_at(self, image: np.ndarray, cols: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """
        Sample the fisheye image bilinearly at float view coordinates.

        The image is full size or reduced, the coordinates of any shape, float32: one interpolation
        from the fisheye, not two through the view.
        """
        reduction = self._reduction(image)
        outside = float(OUTSIDE_PX)
        u = cv2.remap(self.map_u, cols, rows, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                      borderValue=outside)
        v = cv2.remap(self.map_v, cols, rows, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                      borderValue=outside)
        u, v = _reduced(u, reduction), _reduced(v, reduction)
        return cv2.remap(image, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                         borderValue=0)

    def _reduction(self, image: np.ndarray) -> int:
        """
        Return by how much the image is smaller than the fisheye the maps were built for.

        A factor of 1, 2, 4 ...
        """
        w, h = self.source_size
        if w <= 0 or image.shape[1] == w:
            return 1
        factor = max(1, int(round(w / image.shape[1])))
        if image.shape[1] * factor != w or image.shape[0] * factor != h:
            raise ValueError(f'image {image.shape[1]}x{image.shape[0]} is not the fisheye {w}x{h} '
                             'reduced by an integer factor')
        return factor

    def _maps(self, reduction: int, band: slice = slice(None)) -> tuple[np.ndarray, np.ndarray]:
        """Float tables of some view rows into the fisheye reduced by `reduction`."""
        return _reduced(self.map_u[band], reduction), _reduced(self.map_v[band], reduction)

    @property
    def valid_u8(self) -> np.ndarray:
        if 'valid_u8' not in self.tables:
            self.tables['valid_u8'] = self.valid.astype(np.uint8)
        return self.tables['valid_u8']

    @property
    def valid_integral(self) -> np.ndarray:
        """cv2.integral of the validity mask (for counting seen pixels over row spans)."""
        if 'valid_integral' not in self.tables:
            self.tables['valid_integral'] = cv2.integral(self.valid_u8)
        return self.tables['valid_integral']

    @property
    def column_rays(self) -> np.ndarray:
        """(W, 2) unit horizontal direction of each column in user_footprint."""
        if 'column_rays' not in self.tables:
            azimuth = self.azimuth_of_col(np.arange(self.spec.width_px))
            self.tables['column_rays'] = np.stack([np.cos(azimuth), np.sin(azimuth)], axis=1)
        return self.tables['column_rays']


OUTSIDE_PX = np.float32(-10.0)   # table value of view pixels outside the fisheye


def _reduced(coords: np.ndarray, reduction: int) -> np.ndarray:
    """
    Return full-size fisheye coordinates in the fisheye reduced by `reduction`.

    Pixel centres: u is (u + 0.5) / r - 0.5 there; OUTSIDE_PX stays outside.
    """
    if reduction == 1:
        return coords
    return coords * np.float32(1.0 / reduction) + np.float32(0.5 / reduction - 0.5)


def view_transform(plane: FloorPlane, T_fisheye_depth: np.ndarray) -> np.ndarray:
    """T_footprint_fisheye: fisheye-frame points into user_footprint for this floor plane."""
    T_fisheye_footprint = np.asarray(T_fisheye_depth, float) @ footprint_transform(plane)
    return invert_transform(T_fisheye_footprint)


def _coarse_positions(full: int, coarse: int) -> np.ndarray:
    """Where cv2.resize samples a coarse axis of `coarse` values when it makes `full` of them."""
    return (np.arange(coarse) + 0.5) * full / coarse - 0.5


def build_view(model: CameraModel, T_footprint_fisheye: np.ndarray, *,
               spec: ViewSpec = ViewSpec()) -> VerticalView:
    """
    Project a coarse grid of view rays into the fisheye and interpolate it to full size.

    The coarse rays sit where cv2.resize (bilinear) samples them, so that resizing the coarse
    tables is exact bilinear interpolation between projected rays (much cheaper than remap).
    """
    step = max(1, int(spec.coarse_step_px))
    n_cols = max(2, int(math.ceil(spec.width_px / step)))
    n_rows = max(2, int(math.ceil(spec.height_px / step)))
    probe = VerticalView(spec, T_footprint_fisheye, np.empty(0), np.empty(0), np.empty(0))
    azimuth = probe.azimuth_of_col(_coarse_positions(spec.width_px, n_cols))[None, :]
    elevation = probe.elevation_of_row(_coarse_positions(spec.height_px, n_rows))[:, None]
    rays_view = np.stack(np.broadcast_arrays(np.cos(elevation) * np.cos(azimuth),
                                             np.cos(elevation) * np.sin(azimuth),
                                             np.sin(elevation)), axis=-1).reshape(-1, 3)
    R_fisheye_view = T_footprint_fisheye[:3, :3].T
    # far outside: interpolation stays invalid
    uv = project_by_table(model, rays_view @ R_fisheye_view.T)
    size = (spec.width_px, spec.height_px)
    map_u = cv2.resize(uv[:, 0].reshape(n_rows, n_cols), size, interpolation=cv2.INTER_LINEAR)
    map_v = cv2.resize(uv[:, 1].reshape(n_rows, n_cols), size, interpolation=cv2.INTER_LINEAR)
    valid = (map_u >= 0) & (map_u <= model.width - 1) & (map_v >= 0) & (map_v <= model.height - 1)
    outside = ~valid
    np.copyto(map_u, OUTSIDE_PX, where=outside)   # samples nothing of the image, reduced or not
    np.copyto(map_v, OUTSIDE_PX, where=outside)
    for a in (map_u, map_v, valid):
        a.setflags(write=False)
    return VerticalView(spec, np.asarray(T_footprint_fisheye, float), map_u, map_v, valid,
                        source_size=(model.width, model.height))


class ViewCache:
    """Rebuilds the view's tables only when the floor plane tilted more than a tolerance."""

    def __init__(self, *, spec: ViewSpec = ViewSpec()) -> None:
        self.spec = spec
        self._key: tuple | None = None
        self._view: VerticalView | None = None
        self.builds = 0

    def get(self, model: CameraModel, T_footprint_fisheye: np.ndarray) -> VerticalView:
        """
        Return the view for this camera pose.

        The tables depend on its rotation only, so a pose that turned less than
        spec.rebuild_tilt_deg reuses them with the cached rotation and the new position.
        """
        key = (id(model), model.width, model.height)
        view = self._view
        if view is None or self._key != key or not self._close(view.T_footprint_fisheye,
                                                               T_footprint_fisheye):
            view = build_view(model, T_footprint_fisheye, spec=self.spec)
            self._key, self._view = key, view
            self.builds += 1
        elif not np.array_equal(view.T_footprint_fisheye[:3, 3], T_footprint_fisheye[:3, 3]):
            T = view.T_footprint_fisheye.copy()
            T[:3, 3] = T_footprint_fisheye[:3, 3]
            view = replace(view, T_footprint_fisheye=T)   # shares the tables
        return view

    def _close(self, T_a: np.ndarray, T_b: np.ndarray) -> bool:
        R = T_a[:3, :3].T @ T_b[:3, :3]
        angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2))))
        return angle <= self.spec.rebuild_tilt_deg

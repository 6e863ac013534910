"""Vertical lines of the scene from the fisheye, found through a vertical-preserving view.

The fisheye is resampled into a "cylindrical" view around the floor normal: each column is a
bearing (azimuth) around the normal, each row an elevation angle above the horizontal. Every
world-vertical line then is one image column, whatever the lens and the camera's pitch. The
floor boundary of each column (where the expanded floor mask ends) gives the foot of a vertical
line standing there, hence its position on the floor, and the span of rows a 2 m tall door post
at that distance would cover; a line is a column whose horizontal colour gradient is strong over
most of that span.

Frames: the view frame has the axes of user_footprint (x forward, y left, z up along the floor
normal) and its origin at the fisheye's optical centre.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import cv2
import numpy as np

from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.floor_frame import FloorPlane, footprint_transform, invert_transform
from guidance_nodes.geometry.projection_table import project_by_table


@dataclass(frozen=True)
class ViewSpec:
    """Size and angular extent of the vertical-preserving view."""

    width_px: int = 720
    height_px: int = 480
    azimuth_max_deg: float = 90.0      # columns span +azimuth_max (left) .. -azimuth_max (right)
    elevation_min_deg: float = -70.0   # bottom row
    elevation_max_deg: float = 50.0    # top row
    coarse_step_px: int = 6            # the tables are projected every coarse_step_px and interpolated


@dataclass(frozen=True, eq=False)
class VerticalView:
    """Geometry of one vertical-preserving view and its remap tables into the fisheye."""

    spec: ViewSpec
    T_footprint_fisheye: np.ndarray = field(repr=False)  # 4x4, fisheye points -> user_footprint
    map_u: np.ndarray = field(repr=False)                # (H, W) float32 fisheye column per view pixel
    map_v: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)                # (H, W) bool, view pixel inside the fisheye
    source_size: tuple[int, int] = (0, 0)                # (width, height) of the fisheye the maps address
    tables: dict = field(default_factory=dict, repr=False, compare=False)   # derived tables, built once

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
        return math.radians(self.spec.azimuth_max_deg) - np.asarray(col, float) * self.azimuth_step_rad

    def col_of_azimuth(self, azimuth_rad: np.ndarray) -> np.ndarray:
        return (math.radians(self.spec.azimuth_max_deg) - np.asarray(azimuth_rad, float)) \
            / self.azimuth_step_rad

    def elevation_of_row(self, row: np.ndarray) -> np.ndarray:
        return math.radians(self.spec.elevation_max_deg) - np.asarray(row, float) * self.elevation_step_rad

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
        """The fisheye image (or mask) resampled into this view; outside the fisheye is 0.

        The image may be the fisheye at full size or reduced by an integer factor (a JPEG decoded
        with IMREAD_REDUCED_COLOR_2); `rows` = (first, stop) computes only those view rows (the
        rest stay 0). Nearest sampling rounds to the nearest pixel; bilinear uses fixed-point tables.
        """
        h, w = self.spec.height_px, self.spec.width_px
        first, stop = (0, h) if rows is None else (int(np.clip(rows[0], 0, h)), int(np.clip(rows[1], 0, h)))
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
        """The fisheye image (full size or reduced) bilinearly sampled at float view coordinates
        (any shape, float32): one interpolation from the fisheye, not two through the view."""
        reduction = self._reduction(image)
        outside = float(OUTSIDE_PX)
        u = cv2.remap(self.map_u, cols, rows, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=outside)
        v = cv2.remap(self.map_v, cols, rows, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=outside)
        u, v = _reduced(u, reduction), _reduced(v, reduction)
        return cv2.remap(image, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)

    def _reduction(self, image: np.ndarray) -> int:
        """By how much the image is smaller than the fisheye the maps were built for (1, 2, 4 ...)."""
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
    """Full-size fisheye coordinates in the fisheye reduced by `reduction` (pixel centres: u is
    (u + 0.5) / r - 0.5 there; OUTSIDE_PX stays outside)."""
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
    """Project a coarse grid of view rays into the fisheye and interpolate it to full size.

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
    uv = project_by_table(model, rays_view @ R_fisheye_view.T)   # far outside: interpolation stays invalid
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

    def __init__(self, *, spec: ViewSpec = ViewSpec(), max_tilt_deg: float = 0.5) -> None:
        self.spec = spec
        self.max_tilt_deg = max_tilt_deg
        self._key: tuple | None = None
        self._view: VerticalView | None = None
        self.builds = 0

    def get(self, model: CameraModel, T_footprint_fisheye: np.ndarray) -> VerticalView:
        """The view for this camera pose: the tables depend on its rotation only, so a pose that
        turned less than max_tilt_deg reuses them with the cached rotation and the new position."""
        key = (id(model), model.width, model.height)
        view = self._view
        if view is None or self._key != key or not self._close(view.T_footprint_fisheye, T_footprint_fisheye):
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
        return angle <= self.max_tilt_deg


@dataclass(frozen=True)
class FloorBoundary:
    """Per view column: the row where the floor seen from below ends, and its foot on the floor."""

    row: np.ndarray          # (W,) float, the last floor row (NaN where no usable boundary)
    distance_m: np.ndarray   # (W,) horizontal distance from the camera to the foot (NaN if none)
    foot_xy: np.ndarray      # (W, 2) foot in user_footprint (NaN if none)


def floor_boundary(view: VerticalView, floor_view: np.ndarray, *, close_px: int = 9,
                   min_depression_deg: float = 1.0, max_distance_m: float = 10.0,
                   first_row: int = 0) -> FloorBoundary:
    """Top of the floor run that starts at the lowest floor pixel of each column (only rows from
    first_row on are looked at: the rest of floor_view may be left unsampled)."""
    below = floor_view[first_row:]
    if close_px > 1:   # bridge small holes (markers, reflections) so a run does not stop early
        below = cv2.morphologyEx(below, cv2.MORPH_CLOSE, np.ones((close_px, 1), np.uint8))
    floor = below > 0
    h, w = floor_view.shape
    row1 = np.arange(first_row + 1, h + 1, dtype=np.int16)[:, None]   # row index + 1 (0: none)
    lowest = np.max(floor * row1, axis=0) - 1                     # lowest floor row, -1 if none
    any_floor = lowest >= 0
    gap = ~floor & (row1 <= lowest[None, :])                      # non-floor above the lowest floor
    above_gap = np.max(gap * row1, axis=0) - 1
    above_gap[any_floor & (above_gap < first_row)] = first_row - 1   # the run reaches first_row
    top = (above_gap + 1).astype(float)
    top[~any_floor] = np.nan
    # The boundary must lie inside the fisheye: the pixel above it must be a seen non-floor pixel.
    seen_above = np.zeros(w, bool)
    idx = np.nan_to_num(top, nan=0).astype(int)
    has_above = np.isfinite(top) & (idx >= 1)
    seen_above[has_above] = view.valid[idx[has_above] - 1, np.nonzero(has_above)[0]]
    top[~seen_above] = np.nan
    elevation = view.elevation_of_row(top)
    depression = -elevation
    with np.errstate(invalid='ignore', divide='ignore'):
        distance = view.camera_height_m / np.tan(depression)
    usable = np.isfinite(top) & (depression > math.radians(min_depression_deg)) & (distance <= max_distance_m)
    top[~usable] = np.nan
    distance = np.where(usable, distance, np.nan)
    azimuth = view.azimuth_of_col(np.arange(w))
    foot = view.camera_xy[None, :] + distance[:, None] * np.stack([np.cos(azimuth), np.sin(azimuth)], axis=1)
    return FloorBoundary(row=top, distance_m=distance, foot_xy=foot)


@dataclass(frozen=True)
class VerticalLine:
    """A world-vertical line: its view column, bearing, feet on the floor and edge support.

    The floor boundary just left and just right of the line (in the view) may differ: a jamb
    of a recessed door has the recess wall on one side and the door's bottom on the other, a
    jamb of an open door the wall on one side and floor seen through the opening on the other.
    """

    col: int
    azimuth_rad: float
    distance_m: float       # nearest floor boundary close to the line (the span it was scored on)
    distance_left_m: float  # median boundary distance just left of the line in the view (NaN: none)
    distance_right_m: float
    score: float            # share of the span's rows with a strong horizontal gradient

    def foot_xy(self, camera_xy: np.ndarray, distance_m: float) -> np.ndarray:
        """The line's foot at a given horizontal distance from the camera."""
        return np.asarray(camera_xy) + distance_m * np.array([math.cos(self.azimuth_rad),
                                                              math.sin(self.azimuth_rad)])


@dataclass(frozen=True)
class LineOptions:
    gradient_min: float = 40.0          # Sobel-x magnitude (max over B, G, R) counted as an edge
    span_low_m: float = 0.15            # the span checked for edge support, heights above the floor
    span_high_m: float = 1.85
    min_score: float = 0.7              # share of the span's rows with an edge
    min_span_px: int = 12               # shorter spans (far away) are not trusted
    foot_window_px: int = 4             # the foot of a line: the nearest floor boundary this close
    min_separation_px: int = 3          # non-maximum suppression along the columns
    min_seen: float = 0.9               # share of a span inside the fisheye for it to be scored


def edge_map(view_bgr: np.ndarray, *, gradient_min: float) -> np.ndarray:
    """uint8 (H, W): 1 where the horizontal colour gradient is strong (a vertical edge)."""
    magnitude = cv2.convertScaleAbs(cv2.Sobel(view_bgr, cv2.CV_16S, 1, 0, ksize=3))   # saturates at 255
    if magnitude.ndim == 3:
        b, g, r = cv2.split(magnitude)
        magnitude = cv2.max(cv2.max(b, g), r)
    _, edges = cv2.threshold(magnitude, float(gradient_min) - 0.5, 1, cv2.THRESH_BINARY)
    return cv2.dilate(edges, np.ones((1, 3), np.uint8))   # one column of slack for a slight tilt


def column_sums(integral: np.ndarray, row0: np.ndarray, row1: np.ndarray) -> np.ndarray:
    """Per column c: sum of rows row0[c] .. row1[c] - 1 of the image whose cv2.integral is given."""
    cols = np.arange(integral.shape[1] - 1)
    at = lambda r: integral[r, cols + 1] - integral[r, cols]   # noqa: E731 (column c's running sum)
    return at(row1) - at(row0)


def nearest_foot(boundary: FloorBoundary, window_px: int) -> np.ndarray:
    """Per column: the index of the nearest boundary foot within +-window (the wall side of a jamb)."""
    w = len(boundary.distance_m)
    dist = np.nan_to_num(boundary.distance_m, nan=np.inf)
    offsets = np.arange(-window_px, window_px + 1)
    cand = np.clip(np.arange(w)[:, None] + offsets[None, :], 0, w - 1)
    best = cand[np.arange(w), np.argmin(dist[cand], axis=1)]
    return best


def nearest_foot_distance(boundary: FloorBoundary, window_px: int) -> np.ndarray:
    """Per column: the distance of the nearest boundary foot within +-window (NaN if none), as
    boundary.distance_m[nearest_foot(...)], by one minimum filter."""
    dist = np.nan_to_num(boundary.distance_m, nan=np.inf).astype(np.float32)[None, :]
    near = cv2.erode(dist, np.ones((1, 2 * window_px + 1), np.uint8), borderType=cv2.BORDER_REPLICATE)[0]
    return np.where(np.isfinite(near), near, np.nan).astype(float)


def vertical_lines(view: VerticalView, view_bgr: np.ndarray, boundary: FloorBoundary, *,
                   options: LineOptions = LineOptions(), spans: tuple | None = None
                   ) -> tuple[list[VerticalLine], np.ndarray]:
    """Columns with edge support over the span of a door post standing on the floor boundary.

    Edges are computed only over the rows some column's span covers.
    """
    w = view_bgr.shape[1]
    distance, r0, r1, ok = spans if spans is not None else line_spans(view, boundary, options)
    span = r1 - r0
    if not ok.any():
        return [], np.zeros(w)
    top, bottom = int(r0[ok].min()), int(r1[ok].max())
    support = column_sums(_edge_integral(view, view_bgr, top, bottom, options.gradient_min),
                          np.clip(r0 - top, 0, bottom - top), np.clip(r1 - top, 0, bottom - top))
    score = np.where(ok, support / np.maximum(span, 1), 0.0)
    lines = []
    for c in _peaks(score, options.min_score, options.min_separation_px):
        left = boundary.distance_m[max(0, c - 1 - options.foot_window_px):max(0, c - 1)]
        right = boundary.distance_m[c + 2:c + 2 + options.foot_window_px]
        lines.append(VerticalLine(col=int(c), azimuth_rad=float(view.azimuth_of_col(_peak_centre(score, c))),
                                  distance_m=float(distance[c]), distance_left_m=_median(left),
                                  distance_right_m=_median(right), score=float(score[c])))
    return lines, score


def line_spans(view: VerticalView, boundary: FloorBoundary, options: LineOptions = LineOptions()
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per column: the foot distance, the view rows r0 .. r1 - 1 a door post standing there covers,
    and whether the column can be scored (span long enough and seen)."""
    h = view.spec.height_px
    distance = nearest_foot_distance(boundary, options.foot_window_px)
    height = view.camera_height_m
    with np.errstate(invalid='ignore'):
        row_low = view.row_of_elevation(np.arctan2(options.span_low_m - height, distance))
        row_high = view.row_of_elevation(np.arctan2(options.span_high_m - height, distance))
    ok = np.isfinite(distance)
    r0 = np.clip(np.nan_to_num(row_high, nan=0).round().astype(int), 0, h)
    r1 = np.clip(np.nan_to_num(row_low, nan=0).round().astype(int) + 1, 0, h)
    seen = column_sums(view.valid_integral, r0, r1)
    ok &= (r1 - r0 >= options.min_span_px) & (seen >= options.min_seen * (r1 - r0))
    return distance, r0, r1, ok


def edge_rows(view: VerticalView, spans: tuple) -> tuple[int, int]:
    """(first, stop) view rows the line stage reads for these line_spans (a row more each side for
    the Sobel)."""
    _distance, r0, r1, ok = spans
    if not ok.any():
        return 0, 0
    return max(int(r0[ok].min()) - 1, 0), min(int(r1[ok].max()) + 1, view.spec.height_px)


def _edge_integral(view: VerticalView, view_bgr: np.ndarray, top: int, bottom: int,
                   gradient_min: float) -> np.ndarray:
    """cv2.integral of the seen edge map over view rows top .. bottom - 1 (exactly as over the whole
    view: the crop keeps one row more on each side for the 3x3 Sobel)."""
    h = view_bgr.shape[0]
    lo, hi = max(top - 1, 0), min(bottom + 1, h)
    edges = edge_map(view_bgr[lo:hi], gradient_min=gradient_min)[top - lo:top - lo + bottom - top]
    return cv2.integral(cv2.bitwise_and(edges, view.valid_u8[top:bottom]))


def _peak_centre(score: np.ndarray, col: int) -> float:
    """Sub-column position of the line whose score peaks at col (the first column of a plateau):
    the middle of the plateau (the edge map is dilated by a column each side)."""
    end = col
    while end + 1 < len(score) and score[end + 1] >= score[col] - 1e-9:
        end += 1
    lo, hi = max(col - 2, 0), min(end + 3, len(score))
    weights = np.maximum(score[lo:hi] - 0.5 * score[col], 0.0)
    return float(np.arange(lo, hi) @ weights / weights.sum())


def _median(values: np.ndarray) -> float:
    """Median of the finite values when they are the majority, else NaN."""
    finite = values[np.isfinite(values)]
    return small_median(finite) if len(finite) * 2 > len(values) else float('nan')


def small_median(values: np.ndarray) -> float:
    """np.median of a short 1-D array of finite values, without np.median's overhead."""
    v = sorted(values.tolist())
    k = len(v) // 2
    return float(v[k]) if len(v) % 2 else (v[k - 1] + v[k]) / 2


def _peaks(score: np.ndarray, min_score: float, separation: int) -> np.ndarray:
    """Columns that are the maximum of their +-separation neighbourhood and above min_score."""
    kernel = np.ones(2 * separation + 1, np.float32)[None, :]
    local_max = cv2.dilate(score.astype(np.float32)[None, :], kernel)[0]
    peak = (score >= min_score) & (score >= local_max - 1e-9)
    cols = np.nonzero(peak)[0]
    # Plateaus: keep the first column of each run of equal maxima.
    keep = np.ones(len(cols), bool)
    keep[1:] = np.diff(cols) > separation
    return cols[keep]

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Free space in user_footprint from the expanded floor: an occupancy grid and a free-space scan.

Every grid cell is a point on the floor plane; the fisheye pixel that sees it tells what is
there. Casting each floor pixel's ray onto the plane (forward) leaves holes far away, where
one pixel covers many cells; looking up, for each cell, the pixel its centre projects to
(backward) gives the same answer where pixels are dense and no holes where they are sparse.
The projection goes through the model's projection table (geometry.projection_table), built
once from its own ``project``, so any model (equidistant, ocam) costs the same per frame.

Labels: a cell seen as floor is free (0). A cell seen through a non-floor pixel is hidden
behind whatever that pixel shows (every floor point is below the horizon, so such a pixel
shows something standing on the floor nearer to the camera): the non-floor cells next to free
cells are where the floor stops, the base of the wall or obstacle, and become occupied (100);
the rest of the shadow stays unknown (-1), as does everything outside the field of view.
Depth obstacle points, projected vertically onto the floor, are occupied over anything else.
The wearer's own legs hide the floor right around their feet from the chest-worn fisheye; cells
whose line of sight crosses a box standing for the legs (FreeSpaceOptions.wearer_*) are floor
the wearer stands on, and count as free when any floor is seen at all.
Where the floor drops away (floor_drops.DropEdge: stairs down, a kerb, a platform edge) the first
cells past the edge are occupied, as a wall's foot, and nothing beyond it is free (unknown).
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math

import cv2
from guidance_nodes.errors import GuidanceError
from guidance_nodes.floor_drops import bearing_bins
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.geometry.projection_table import look_up
from guidance_nodes.geometry.projection_table import ray_table
from guidance_nodes.geometry.projection_table import table_coordinates
from guidance_nodes.options import option
import numpy as np

FREE = 0
OCCUPIED = 100
UNKNOWN = -1

SCAN_ANGLE_MIN_DEG = -90.0
SCAN_ANGLE_INCREMENT_DEG = 1.0
SCAN_BEAMS = 181
SCAN_RANGE_MAX_M = 20.0
# REP 117 intensities: a ray that ends at an occupied cell (an obstacle, or the base of what stands
# where the seen floor stops) is a hit; one that ends where the floor is no longer seen (unknown)
# is not, nor is a ray free to range_max (+inf) or one with no floor seen on it at all (NaN).
SCAN_HIT_INTENSITY = 1.0
SCAN_NO_HIT_INTENSITY = 0.0


@dataclass(frozen=True)
class GridSpec:
    """Extent and resolution of the grid in user_footprint (rows along +y, columns along +x)."""

    resolution_m: float = option(0.05, 'cell size (m; the contract wants 0.05 or finer)',
                                 low=0.005, high=1.0)
    x_behind_m: float = option(2.0, 'grid extent behind the user (m)', low=0.0, high=100.0)
    x_ahead_m: float = option(20.5, 'grid extent ahead (m; >= 15, 20.5 lets sectors reach max)',
                              low=0.1,
                              high=100.0)
    y_side_m: float = option(20.5, 'grid extent to each side (m; >= 10)', low=0.1, high=100.0)

    def __post_init__(self) -> None:
        if not (self.resolution_m > 0 and math.isfinite(self.resolution_m)):
            raise GuidanceError(
                f'grid resolution_m must be a positive number, got {self.resolution_m}'
            )
        if self.x_behind_m < 0 or self.x_ahead_m <= 0 or self.y_side_m <= 0:
            raise GuidanceError(
                'grid extent must be x_behind_m >= 0, x_ahead_m > 0, y_side_m > 0, '
                f'got {self.x_behind_m}, {self.x_ahead_m}, {self.y_side_m}')

    @property
    def shape(self) -> tuple[int, int]:
        return (int(round(2 * self.y_side_m / self.resolution_m)),
                int(round((self.x_behind_m + self.x_ahead_m) / self.resolution_m)))

    @property
    def origin_xy(self) -> tuple[float, float]:
        """Outer corner of cell (0, 0), as OccupancyGrid.info.origin."""
        return (-self.x_behind_m, -self.y_side_m)

    def cell_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """Return x of each column (W,) and y of each row (H,), metres."""
        rows, cols = self.shape
        ox, oy = self.origin_xy
        return (ox + (np.arange(cols) + 0.5) * self.resolution_m,
                oy + (np.arange(rows) + 0.5) * self.resolution_m)

    def cell_of(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rows, cols, inside) of points (N, 2) in user_footprint."""
        ox, oy = self.origin_xy
        cols = np.floor((xy[:, 0] - ox) / self.resolution_m)
        rows = np.floor((xy[:, 1] - oy) / self.resolution_m)
        h, w = self.shape
        inside = (cols >= 0) & (cols < w) & (rows >= 0) & (rows < h)
        return rows.astype(np.int64), cols.astype(np.int64), inside


@dataclass(frozen=True)
class FreeSpaceOptions:
    """How the expanded floor and the depth obstacles become cells and a scan."""

    floor_threshold: int = option(128, 'mask value at or above which a pixel is floor', low=1,
                                  high=255)
    obstacle_min_height_m: float = option(
        0.05, 'depth points lower than this are not obstacles (floor noise; m)', low=0.0, high=3.0
    )
    obstacle_max_height_m: float = option(
        2.2, 'depth points higher than this are not obstacles (a walking person passes under; m)',
        low=0.0, high=5.0)
    obstacle_inflate_cells: int = option(
        0, 'grow depth obstacle cells by this many cells (a safety margin)', low=0, high=50
    )
    obstacle_gap_cells: int = option(1, 'close gaps up to this many cells between obstacle cells',
                                     low=0, high=50)
    scan_start_m: float = option(
        0.3, 'the scan starts beyond where the wearer stands: its range_min (m)', low=0.0,
        high=20.0)
    # The wearer's own legs and feet, a box in user_footprint: the floor they hide from the
    # fisheye (within ~0.8 m) is floor the wearer stands and walks on, so it counts as free.
    wearer_x_m: tuple[float, float] = option((-0.5, 0.15),
                                             "the wearer's legs: a box from x0 to x1 "
                                             '(user_footprint; m) ...', low=-5.0, high=5.0)
    wearer_half_width_m: float = option(0.22, '... this wide to each side (m) ...', low=0.0,
                                        high=2.0)
    wearer_top_m: float = option(0.9,
                                 '... and this high; floor it hides counts as free (m; 0: off)',
                                 low=0.0, high=3.0)

    def __post_init__(self) -> None:
        if len(self.wearer_x_m) != 2 or self.wearer_x_m[0] > self.wearer_x_m[1]:
            raise GuidanceError(
                f'wearer_x_m must be [x0, x1] with x0 <= x1, got {list(self.wearer_x_m)}'
            )
        if self.obstacle_min_height_m > self.obstacle_max_height_m:
            raise GuidanceError(
                f'obstacle_min_height_m ({self.obstacle_min_height_m}) must not exceed '
                f'obstacle_max_height_m ({self.obstacle_max_height_m})')


@dataclass(frozen=True)
class FreeSpaceScan:
    """The free distance per bearing -90..90 deg as REP 117 has it, with its intensities."""

    ranges_m: np.ndarray      # (181,) float32: metres, +inf free to range_max, NaN nothing seen
    # (181,) float32: SCAN_HIT_INTENSITY where the ray ends at an occupied cell
    intensities: np.ndarray


def no_information_scan() -> FreeSpaceScan:
    """
    Return the scan of a capture without floor information.

    Every range NaN (REP 117: no measurement).
    """
    return FreeSpaceScan(np.full(SCAN_BEAMS, np.nan, np.float32), np.zeros(SCAN_BEAMS, np.float32))


@dataclass(frozen=True)
class FreeSpaceResult:
    cells: np.ndarray     # (H, W) int8: 0 free, 100 occupied, -1 unknown
    scan: FreeSpaceScan   # free distance per bearing -90..90 deg
    reason: str = ''      # why the grid is degenerate ('' when floor was seen)

    @property
    def ok(self) -> bool:
        return not self.reason


def cell_pixels(model: CameraModel, T_fisheye_footprint: np.ndarray,
                spec: GridSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Fisheye pixel (u, v) that sees each cell centre on the floor, and whether it is in view.

    The cell -> pixel map is smooth, so it is looked up on every second cell and bilinearly
    interpolated in between (0.3-0.5 px from the exact projection within 10 m, 4x less work).
    """
    rows, cols = spec.shape
    (ox, oy), step = spec.origin_xy, 2 * spec.resolution_m
    x = ox + step * (np.arange((cols + 1) // 2) + 0.5)      # centres of 2x2 blocks of cells
    y = oy + step * (np.arange((rows + 1) // 2) + 0.5)
    u, v, valid = _lookup_pixels(model, T_fisheye_footprint, x, y)
    # With scale 2, cv2.resize puts coarse centre i at fine coordinate 2 i + 0.5: the cell centres.
    fine = cv2.resize(cv2.merge([u, v, valid]), None, fx=2, fy=2,
                      interpolation=cv2.INTER_LINEAR)[:rows, :cols]
    u, v, valid = cv2.split(fine)
    # Cells near the edge of the view interpolate with invalid entries: unknown.
    return u, v, valid > 0.999


def _lookup_pixels(model: CameraModel, T_fisheye_footprint: np.ndarray, x: np.ndarray,
                   y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Look up (u, v, validity as 0/1 float32) of floor points (x[col], y[row]).

    Through the model's projection table.
    """
    R = T_fisheye_footprint[:3, :3].astype(np.float32)
    t = T_fisheye_footprint[:3, 3].astype(np.float32)
    x32, y32 = x.astype(np.float32), y.astype(np.float32)
    # Floor points (x, y, 0) in the fisheye frame, separably: rows carry y, columns carry x.
    X = np.add.outer(y32 * R[0, 1] + t[0], x32 * R[0, 0])
    Y = np.add.outer(y32 * R[1, 1] + t[1], x32 * R[1, 0])
    Z = np.add.outer(y32 * R[2, 1] + t[2], x32 * R[2, 0])
    u, v, inside = look_up(model, *table_coordinates(model, X, Y, Z))
    return u, v, inside.astype(np.float32)


def wearer_shadow(spec: GridSpec, camera_fp: np.ndarray, options: FreeSpaceOptions) -> np.ndarray:
    """
    Mark cells whose line of sight from the camera crosses the wearer's box.

    The camera at camera_fp, in user_footprint.
    """
    hidden = np.zeros(spec.shape, dtype=bool)
    top = options.wearer_top_m
    if top <= 0 or camera_fp[2] <= top:
        return hidden
    (x0, x1), half = options.wearer_x_m, options.wearer_half_width_m
    # Nothing beyond where a ray over the box's farthest top corner meets the floor is hidden.
    corner = max(math.hypot(x - camera_fp[0], y - camera_fp[1]) for x in (x0, x1)
                 for y in (-half, half))
    reach = corner * camera_fp[2] / (camera_fp[2] - top)
    x, y = spec.cell_centres()
    cols = np.flatnonzero(np.abs(x - camera_fp[0]) <= reach)
    rows = np.flatnonzero(np.abs(y - camera_fp[1]) <= reach)
    if not len(cols) or not len(rows):
        return hidden
    X, Y = np.meshgrid(x[cols], y[rows])
    # Slab test on the segment camera -> cell, t in [0, 1]; z is in the box below its top.
    t_lo = np.full(X.shape, (camera_fp[2] - top) / camera_fp[2])
    t_hi = np.ones(X.shape)
    for p, o, lo, hi in ((X, camera_fp[0], x0, x1), (Y, camera_fp[1], -half, half)):
        d = p - o
        with np.errstate(divide='ignore', invalid='ignore'):
            ta, tb = (lo - o) / d, (hi - o) / d
        inside_slab = (o >= lo) & (o <= hi)
        t_lo = np.maximum(t_lo, np.where(d == 0, np.where(inside_slab, 0.0, np.inf),
                                         np.minimum(ta, tb)))
        t_hi = np.minimum(t_hi, np.where(d == 0, np.where(inside_slab, 1.0, -np.inf),
                                         np.maximum(ta, tb)))
    hidden[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1] = t_lo <= t_hi
    return hidden


def prepare_tables(model: CameraModel, spec: GridSpec, *,
                   options: FreeSpaceOptions = FreeSpaceOptions()) -> None:
    """
    Build the per-model and per-grid lookup tables now.

    A node does this at start-up, not on frame 1.
    """
    ray_table(model)
    _scan_table(spec, float(options.scan_start_m), float(SCAN_RANGE_MAX_M))


def compute_free_space(floor_mask: np.ndarray, plane: FloorPlane | None,
                       T_fisheye_depth: np.ndarray,
                       model: CameraModel, obstacle_points: np.ndarray | None, spec: GridSpec, *,
                       options: FreeSpaceOptions = FreeSpaceOptions(),
                       drops: DropEdge | None = None) -> FreeSpaceResult:
    """
    Compute the occupancy grid and scan of one capture.

    Degenerate (all unknown, scan NaN) with a reason.

    drops: where the floor drops away (user_footprint of this plane): occupied along it, not free
    past it.
    """
    shape = spec.shape
    unknown = np.full(shape, UNKNOWN, dtype=np.int8)
    if plane is None:
        return FreeSpaceResult(unknown, no_information_scan(), 'no floor plane')
    mask = np.asarray(floor_mask)
    if mask.shape != (model.height, model.width):
        return FreeSpaceResult(unknown, no_information_scan(),
                               f'expanded mask is {mask.shape[1::-1]} pixels, the fisheye is '
                               f'{model.width}x{model.height}')
    T_depth_footprint = footprint_transform(plane)
    T_fisheye_footprint = np.asarray(T_fisheye_depth, float) @ T_depth_footprint
    u, v, in_view = cell_pixels(model, T_fisheye_footprint, spec)
    mask8 = mask if mask.dtype == np.uint8 else np.clip(mask, 0, 255).astype(np.uint8)
    seen = cv2.remap(mask8, u, v, cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    free = in_view & (seen >= options.floor_threshold)
    not_floor = in_view & ~free
    if free.any():   # the floor the wearer's legs hide is the floor seen around them
        hidden = wearer_shadow(spec, invert_transform(T_fisheye_footprint)[:3, 3],
                               options) & not_floor
        free |= hidden
        not_floor &= ~hidden
    near_free = cv2.dilate(free.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    cells = unknown
    cells[free] = FREE
    cells[not_floor & near_free] = OCCUPIED
    _mark_depth_obstacles(cells, obstacle_points, invert_transform(T_depth_footprint), spec,
                          options)
    _mark_drop_edge(cells, drops, spec)
    if not free.any():   # depth obstacles alone say nothing about where the wearer can walk
        return FreeSpaceResult(cells, no_information_scan(), 'no floor seen in the expanded mask')
    return FreeSpaceResult(cells, free_space_scan(cells, spec, start_m=options.scan_start_m))


def _mark_depth_obstacles(cells: np.ndarray, obstacle_points: np.ndarray | None,
                          T_footprint_depth: np.ndarray, spec: GridSpec,
                          options: FreeSpaceOptions) -> None:
    """Set the cells below obstacle points (depth frame) to OCCUPIED, in place on our own grid."""
    if obstacle_points is None or len(obstacle_points) == 0:
        return
    p = transform_points(T_footprint_depth, np.asarray(obstacle_points, float).reshape(-1, 3))
    keep = np.isfinite(p).all(axis=1) & (p[:, 2] >= options.obstacle_min_height_m) \
        & (p[:, 2] <= options.obstacle_max_height_m)
    rows, cols, inside = spec.cell_of(p[keep, :2])
    hit = np.zeros(cells.shape, dtype=np.uint8)
    hit[rows[inside], cols[inside]] = 1
    # Far away the points are sparser than the cells: closing joins them into a solid outline
    # without moving a wall's edge, which an oblique strip would meet cell / sin(angle) sooner.
    if options.obstacle_gap_cells > 0:
        k = 2 * options.obstacle_gap_cells + 1
        hit = cv2.morphologyEx(hit, cv2.MORPH_CLOSE, np.ones((k, k), np.uint8))
    if options.obstacle_inflate_cells > 0:
        k = 2 * options.obstacle_inflate_cells + 1
        hit = cv2.dilate(hit, np.ones((k, k), np.uint8))
    cells[hit.astype(bool)] = OCCUPIED


@functools.lru_cache(maxsize=4)
def _cell_polar(spec: GridSpec) -> tuple[np.ndarray, np.ndarray]:
    """Return the distance (H, W) float32 and bearing bin (-1 behind) of every cell centre."""
    x, y = spec.cell_centres()
    gx, gy = np.meshgrid(x.astype(np.float32), y.astype(np.float32))
    return np.hypot(gx, gy), np.where(gx >= 0, bearing_bins(gx, gy), -1)


def _mark_drop_edge(cells: np.ndarray, drops: DropEdge | None, spec: GridSpec) -> None:
    """
    In place on our own grid.

    Cells past a drop edge are not free; the first ones past it are occupied.
    """
    if drops is None or not drops.any:
        return
    past = drops.beyond_polar(*_cell_polar(spec))
    # The edge itself: past cells next to cells before it (a wall's foot; the scan's ray ends
    # there).
    edge = past & cv2.dilate((~past).view(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    cells[past & (cells == FREE)] = UNKNOWN
    cells[edge] = OCCUPIED


@dataclass(frozen=True)
class _ScanTable:
    # (181, S) int32 into the padded grid; outside the grid -> a blocked cell
    flat_index: np.ndarray
    range_m: np.ndarray      # (S,) float32 distance of each sample


@functools.lru_cache(maxsize=8)
def _scan_table(spec: GridSpec, start_m: float, range_max_m: float) -> _ScanTable:
    """Sample every quarter cell along each bearing's thin ray, as padded-grid cell indices."""
    step = spec.resolution_m / 4
    r = np.arange(start_m, range_max_m + step / 2, step)
    b = np.radians(SCAN_ANGLE_MIN_DEG + SCAN_ANGLE_INCREMENT_DEG * np.arange(SCAN_BEAMS))
    xy = np.stack([np.outer(np.cos(b), r), np.outer(np.sin(b), r)], axis=-1).reshape(-1, 2)
    rows, cols, inside = spec.cell_of(xy)
    width = spec.shape[1] + 2
    flat = np.where(inside, (rows + 1) * width + cols + 1, 0).reshape(SCAN_BEAMS, len(r))
    flat = np.concatenate([flat, np.zeros((SCAN_BEAMS, 1), flat.dtype)], axis=1)   # always blocked
    ranges = np.append(r, range_max_m).astype(np.float32)
    return _ScanTable(flat.astype(np.int32), ranges)


def free_space_scan(cells: np.ndarray, spec: GridSpec, *, start_m: float = 0.3,
                    range_max_m: float = SCAN_RANGE_MAX_M) -> FreeSpaceScan:
    """
    Measure the free distance along each bearing -90..90 deg to the first cell not free.

    A thin ray from start_m. REP 117: that cell's distance, intensity 1 when it is occupied and 0
    when unknown (the floor is no longer seen there; so is everything outside the grid); +inf for
    a ray free to range_max; NaN for a ray whose first cell is unknown already (no floor seen on
    it: no measurement).
    """
    table = _scan_table(spec, float(start_m), float(range_max_m))
    padded = np.full((cells.shape[0] + 2, cells.shape[1] + 2), UNKNOWN, dtype=np.int8)
    padded[1:-1, 1:-1] = cells
    values = padded.ravel()[table.flat_index]       # (181, S + 1); the last column: past range_max
    first = np.argmax(values != FREE, axis=1)
    end = values[np.arange(SCAN_BEAMS), first]
    free_to_max = first == table.flat_index.shape[1] - 1
    occupied = (end == OCCUPIED) & ~free_to_max
    ranges = np.minimum(table.range_m[first], np.float32(range_max_m))
    ranges[free_to_max] = np.inf
    ranges[(first == 0) & ~occupied] = np.nan
    intensities = np.where(occupied, SCAN_HIT_INTENSITY, SCAN_NO_HIT_INTENSITY).astype(np.float32)
    return FreeSpaceScan(ranges.astype(np.float32), intensities)

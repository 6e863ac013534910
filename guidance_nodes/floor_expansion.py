"""Stage 2: expand the depth camera's floor across the fisheye image by colour.

The paper's method: the depth floor mask, cast onto the floor plane and projected into the
fisheye, seeds a region growing over SEEDS superpixels; a superpixel joins when its
Hue-Saturation histogram resembles the seed's reference histograms and it lies below the
horizon (rays with v . n < 0) inside the image circle; the floor under obstacles (obstacle
points dropped vertically onto the plane) is removed. Beyond the paper, for precision:
- one reference per seed superpixel, from its seed pixels only (a floor of several colours
  keeps them all; an obstacle's foot inside a seed superpixel does not become a floor colour),
  and a required similarity learnt from how alike the seed's superpixels are;
- greyish pixels go to brightness bins (a hue of a grey pixel is noise) split by a coarse tint
  when they have some saturation (a bluish grey floor is not a beige wall of its brightness),
  and a superpixel's brightness must lie in the seed's range (a dark bookcase of the floor's
  hue is not floor);
- histograms are compared after spreading a share of every bin to its neighbours, so a shadow
  or a lamp shifting the floor's colour by a bin is not a different colour;
- what lies above the horizon is certainly not floor: a superpixel that looks as much like
  that as like the seed (grey tiles under white walls) is kept only where a marker watershed
  (seed against above-the-horizon and seen obstacles) gives it to the seed, so the border
  falls on the edge where floor meets wall;
- obstacles seen by the depth camera are no floor, and neither is the wearer's own body; but
  points barely over stage 1's height threshold (floor noise, a slightly tilted plane) are
  ignored, as a band of them would cut the floor in two;
- the watershed floods from the near grown floor too (not only from the depth seed), and a thin
  band of floor-coloured pixels along the grown floor's border joins it (superpixel borders);
- a lamp's bright band across a corridor's floor stops the flood (its two edges beat a door's weak
  foot): grown floor far ahead that the flood lost, unlike what lies above the horizon, floods again,
  and the band itself (a pocket of the floor's chromaticity between floor) joins.
Everything runs on a downscaled copy of the image (work_scale) and is scaled back up.
"""
from __future__ import annotations

import functools
import math
import time
from collections import deque
from dataclasses import dataclass, field

import cv2
import numpy as np

from guidance_nodes.geometry.camera_models import CameraModel, PinholeModel, depth_model, fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane, footprint_transform, invert_transform, transform_points
from guidance_nodes.geometry.plane_area import area_on_plane_m2, pinhole_floor_area_m2, solid_angles
from guidance_nodes.rig import Rig


@dataclass(frozen=True)
class ExpansionOptions:
    work_scale: int = 2                 # process the fisheye image at 1/work_scale
    # SEEDS superpixels
    superpixels: int = 800
    seeds_levels: int = 3
    seeds_prior: int = 2                # boundary smoothness, 0..5
    seeds_histogram_bins: int = 5
    seeds_iterations: int = 1
    # colour histograms
    hue_bins: int = 16
    saturation_bins: int = 8
    achromatic_value_bins: int = 8      # brightness bins for greyish pixels (0: plain H-S, as the paper)
    achromatic_saturation_max: int = 40 # below this saturation (0..255) a pixel's hue is unstable
    achromatic_value_min: int = 40      # ... and below this brightness
    achromatic_tint_bins: int = 4       # greyish pixels with some saturation keep this coarse a hue (0: off)
    achromatic_tint_saturation_min: int = 24   # ... the saturation (0..255) they need for it
    sharp_contrast: bool = True         # compare with what is surely not floor unsmoothed
    bin_smoothing: float = 0.15         # share of a bin's count spread to each neighbouring bin (0..0.33):
                                        # a shadow shifts brightness and saturation by a bin or so
    # seed
    seed_stride_px: int = 8             # every n-th depth floor pixel, projected, bounds the seed's box
    seed_min_fraction: float = 0.5      # share of a superpixel the seed must cover
    max_references: int = 64
    # region growing
    similarity_min: float = 0.70        # Bhattacharyya coefficient to a reference histogram, at least
    adaptive_slack: float = 0.05        # ... or as alike as the seed's superpixels are to each other, less this
    similarity_cap: float = 0.92        # ... but never more than this
    neighbour_similarity_min: float = 0.80  # or this close to the floor neighbour admitting it
    neighbour_reference_min: float = 0.50   # while still this close to a reference
    value_ratio: float = 1.25           # brightness (V) within the seed's range widened by this factor
    neighbour_value_ratio: float = 1.08 # ... or this close to the floor neighbour admitting it
    contrast_margin: float = -0.1       # similarity to the seed minus that to above the horizon (-1: off)
    pixel_support_min: float = 0.002    # a floor pixel's colour bin holds this share of a reference
    # where colour is ambiguous, the edge decides
    watershed: bool = True              # keep what a seed-against-not-floor watershed gives the seed
    watershed_contrast: float = 0.15    # ambiguous: similarity to the seed minus to above the horizon
    # Grown floor this close to the wearer (m, along the floor) floods as floor too: the depth seed
    # alone loses near floor behind a sunlit patch's strong edge to a weak floor-wall edge (0: off).
    watershed_near_m: float = 0.85
    # A lamp's bright band across a corridor's floor hands the floor beyond it (flooded from a door's
    # weak foot) to the walls: grown floor far ahead (border_min_m, border_cone_deg) that the flood
    # lost floods again as floor when it tells the seed from what lies above the horizon this well
    # at least, at a brightness this close to the seed's (-1: off).
    watershed_far_contrast: float = 0.06
    watershed_far_value_ratio: tuple[float, float] = (0.9, 1.3)   # its brightness over the seed's median
    watershed_far_max_m: float = 8.0    # ... up to this far (m): further, superpixels span the floor and the wall
    watershed_far_share: float = 0.95   # ... the share of its superpixel's pixels that must lie in that range
    watershed_far_lost_share: float = 0.4   # ... and that the first flood lost (only lost floor floods again)
    watershed_blur_px: int = 2          # smooth first: thin grout lines must not beat the wall's edge
    border_completion: bool = True      # refused superpixels on the floor's border give their floor pixels
    border_similarity_min: float = 0.5  # ... when at least this close to a reference
    border_min_m: float = 2.0           # ... at least this far ahead (m, along the view direction; 0: anywhere)
    border_cone_deg: float = 20.0       # ... within this bearing of the camera's view direction
    border_rings: int = 3               # ... ring after ring of superpixels (the next ring when ...)
    border_pass_share: float = 0.5      # ... this share of a ring superpixel joined
    fill_holes: bool = False            # refused pockets wholly inside the floor, free of obstacles, join it
                                        # (off: on the bags they are mostly small objects depth cannot see)
    max_hole_fraction: float = 0.002    # ... up to this share of the working image each
    border_band_px: int = 2             # floor-coloured pixels this close to the floor join it (0: off)
    border_support_min: float = 0.02    # ... their colour bin holding this share of a reference
    # The wearer's shadow (or a lamp's highlight) near the feet: a pocket of the floor's chromaticity,
    # darker or brighter, enclosed by floor and the wearer, within this range (m; 0: off)
    shadow_near_m: float = 1.5
    shadow_value_ratio: tuple[float, float] = (0.4, 1.6)   # its brightness over the floor's
    shadow_chroma_max: float = 0.03     # its chromaticity (b, g, r over their sum) this close to the floor's (L1)
    shadow_max_fraction: float = 0.05   # up to this share of the working image each
    shadow_open_share: float = 0.15     # at most this share of its border open (not floor nor the wearer)
    # A lamp's bright band across the floor far ahead (border_min_m, border_cone_deg): a pocket of the
    # floor's chromaticity (the shadow_* limits) between floor, on the watershed's floor side.
    far_pockets: bool = True
    far_open_share: float = 0.4         # ... at most this share of its border open (it spans the corridor)
    # geometry
    horizon_margin_deg: float = 1.0     # floor rays point at least this far below the horizon
    below_horizon_fraction: float = 0.5 # share of a superpixel's pixels that must be below it
    obstacle_dilate_px: int = 2         # at working resolution
    obstacle_min_height_m: float = 0.07 # obstacle points lower than this above the plane are ignored
    body_radius_m: float = 0.12         # the wearer, a cylinder behind the rig that hides the floor (0: off)
    body_offset_m: float = 0.18         # its axis this far behind the camera's foot point (front 6 cm)
    max_area_distance_m: float = 20.0   # floor beyond this range is not counted in A1/A2
    area_stride_px: int = 4             # A1 from every n-th depth pixel (its footprint varies smoothly)


@dataclass(frozen=True)
class DepthEvidence:
    """What the depth camera tells stage 2, at working resolution (FloorExpander.depth_evidence)."""

    plane: FloorPlane                   # depth frame
    seeds: np.ndarray                   # (h, w) bool: the depth floor seen by the fisheye
    seen: np.ndarray                    # (h, w) bool: obstacles seen
    hidden: np.ndarray                  # (h, w) bool: floor under obstacles and the wearer's body
    a1_m2: float                        # floor area from depth alone
    seed_ms: float = 0.0


@dataclass(frozen=True)
class ExpansionResult:
    mask: np.ndarray                    # (H, W) bool, fisheye pixels of expanded floor
    reason: str = ''                    # why the mask is empty, when it is
    a1_m2: float = 0.0                  # floor area from depth alone
    a2_m2: float = 0.0                  # floor area after expansion
    seed_superpixels: int = 0
    floor_superpixels: int = 0
    debug: dict = field(default_factory=dict, repr=False)   # working-resolution arrays for pictures
    timings_ms: dict[str, float] = field(default_factory=dict)

    @property
    def area_ratio(self) -> float:
        """AR = A2 / A1 (0 when there is no depth floor)."""
        return self.a2_m2 / self.a1_m2 if self.a1_m2 > 0 else 0.0


@dataclass(frozen=True, eq=False)
class WorkingGrid:
    """Rays, validity and solid angles of the downscaled fisheye pixel grid."""

    scale: int
    rays: np.ndarray        # (3, h, w) float32 unit rays, fisheye frame, one contiguous plane per axis
    valid: np.ndarray       # (h, w) inside the image circle
    omega: np.ndarray       # (h, w) solid angle of each working pixel (scale^2 pixels)

    @property
    def shape(self) -> tuple[int, int]:
        return self.valid.shape


@functools.lru_cache(maxsize=8)
def working_grid(model: CameraModel, scale: int) -> WorkingGrid:
    """The working grid of a fisheye model: pixel (i, j) covers full pixels scale*i .. scale*i+scale-1."""
    h, w = model.height // scale, model.width // scale
    v, u = np.mgrid[0:h, 0:w]
    centre = (scale - 1) / 2.0
    uv = np.stack([u.ravel() * scale + centre, v.ravel() * scale + centre], axis=1).astype(np.float64)
    rays, valid = model.unproject(uv)
    rays = rays.reshape(h, w, 3).astype(np.float32)
    valid = valid.reshape(h, w)
    return WorkingGrid(scale=scale, rays=np.ascontiguousarray(rays.transpose(2, 0, 1)), valid=valid,
                       omega=solid_angles(rays, valid))


def ray_plane_cosines(grid: WorkingGrid, plane_fisheye: FloorPlane) -> np.ndarray:
    """n . v of every working pixel's ray (negative: the ray points below the horizon); NaN outside."""
    n = plane_fisheye.normal.astype(np.float32)
    x, y, z = grid.rays
    return x * n[0] + y * n[1] + z * n[2]


def below_horizon(cos_n: np.ndarray, valid: np.ndarray, margin_deg: float) -> np.ndarray:
    """Pixels whose ray points below the horizon by margin_deg (v . n < -sin(margin)), inside the circle."""
    with np.errstate(invalid='ignore'):
        return valid & (cos_n < -math.sin(math.radians(margin_deg)))


def within_m(cos_n: np.ndarray, height_m: float, distance_m: float) -> np.ndarray:
    """Pixels whose ray meets the floor at most distance_m (along the floor) from the camera's foot."""
    with np.errstate(invalid='ignore'):
        return -cos_n >= height_m / math.hypot(height_m, distance_m)


def _to_working_pixels(points_fisheye: np.ndarray, model: CameraModel, grid: WorkingGrid) -> np.ndarray:
    """Working-grid (row, col) of fisheye-frame points that project into the image, (N, 2) int."""
    uv, ok = model.project(points_fisheye)
    uv = uv[ok]
    h, w = grid.shape
    col = np.clip(np.floor((uv[:, 0] + 0.5) / grid.scale).astype(np.int64), 0, w - 1)
    row = np.clip(np.floor((uv[:, 1] + 0.5) / grid.scale).astype(np.int64), 0, h - 1)
    return np.stack([row, col], axis=1)


def depth_floor_points(depth_mask: np.ndarray, model: PinholeModel, plane: FloorPlane,
                       stride_px: int) -> np.ndarray:
    """3-D points (N, 3) of the depth floor mask's pixels, their rays cast onto the plane (depth frame)."""
    mask = depth_mask[::stride_px, ::stride_px].astype(bool)
    rows, cols = np.nonzero(mask)
    x = (cols * stride_px - model.cx) / model.fx
    y = (rows * stride_px - model.cy) / model.fy
    rays = np.stack([x, y, np.ones_like(x)], axis=1)
    cos_n = rays @ plane.normal
    hit = cos_n < -1e-6
    return rays[hit] * (plane.offset / -cos_n[hit])[:, None]


def seed_mask(depth_mask: np.ndarray, depth: PinholeModel, plane: FloorPlane, rig: Rig, model: CameraModel,
              grid: WorkingGrid, *, coarse_stride_px: int = 8) -> np.ndarray:
    """Working-resolution mask of the fisheye pixels whose floor point the depth camera sees as floor.

    Each working pixel's ray is cast onto the plane and the point projected into the depth
    image, where the depth floor mask is read (an inverse mapping: every pixel is decided once,
    with no gaps between sparse forward-projected points far away). Only pixels in the box where
    a coarse forward projection of the mask lands are computed.
    """
    out = np.zeros(grid.shape, bool)
    coarse = depth_floor_points(depth_mask, depth, plane, coarse_stride_px)
    if len(coarse) == 0:
        return out
    rc = _to_working_pixels(transform_points(rig.T_fisheye_depth, coarse), model, grid)
    if len(rc) == 0:
        return out
    # A coarse sample stands for coarse_stride_px depth pixels around it; a margin covers them.
    margin = coarse_stride_px
    h, w = grid.shape
    r0, c0 = np.maximum(rc.min(axis=0) - margin, 0)
    r1, c1 = np.minimum(rc.max(axis=0) + margin + 1, (h, w))
    x, y, z = (r[r0:r1, c0:c1] for r in grid.rays)
    plane_f = plane.transformed(rig.T_fisheye_depth)
    n = plane_f.normal.astype(np.float32)
    cos_n = x * n[0] + y * n[1] + z * n[2]
    ok = grid.valid[r0:r1, c0:c1] & (cos_n < -1e-3)
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.float32(plane_f.offset) / -cos_n
    # p_depth = R^T (t v - t_fd): the floor point in the depth frame. transform_points and
    # PinholeModel.project written out over the box in float32 (same pixels; 1.8 ms instead of
    # 3.4 ms per frame through the float64 (N, 3) helpers).
    R = rig.T_fisheye_depth[:3, :3].astype(np.float32)
    o = -(R.T @ rig.T_fisheye_depth[:3, 3]).astype(np.float32)
    px = t * (R[0, 0] * x + R[1, 0] * y + R[2, 0] * z) + o[0]
    py = t * (R[0, 1] * x + R[1, 1] * y + R[2, 1] * z) + o[1]
    pz = t * (R[0, 2] * x + R[1, 2] * y + R[2, 2] * z) + o[2]
    ok &= pz > 1e-3
    with np.errstate(divide='ignore', invalid='ignore'):
        u = np.rint(depth.fx * px / pz + depth.cx)
        v = np.rint(depth.fy * py / pz + depth.cy)
    ok &= (u >= 0) & (u <= depth.width - 1) & (v >= 0) & (v <= depth.height - 1)
    hit = np.zeros(ok.shape, bool)
    hit[ok] = depth_mask[v[ok].astype(np.intp), u[ok].astype(np.intp)] != 0
    out[r0:r1, c0:c1] = hit
    # Close the small gaps the depth mask's own noise leaves.
    return cv2.morphologyEx(out.view(np.uint8), cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8)).astype(bool)


def _rasterise(points_fisheye: np.ndarray, model: CameraModel, grid: WorkingGrid, dilate_px: int) -> np.ndarray:
    out = np.zeros(grid.shape, np.uint8)
    if len(points_fisheye):
        rc = _to_working_pixels(points_fisheye, model, grid)
        out[rc[:, 0], rc[:, 1]] = 1
    if dilate_px > 0:
        out = cv2.dilate(out, np.ones((2 * dilate_px + 1, 2 * dilate_px + 1), np.uint8))
    return out.astype(bool)


def obstacle_masks(obstacle_points: np.ndarray | None, plane: FloorPlane, rig: Rig, model: CameraModel,
                   grid: WorkingGrid, dilate_px: int, *, min_height_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Working pixels where obstacle points (depth frame, above the floor) are seen, and the floor under them.

    The first: an obstacle is not floor, and the floor it hides from the fisheye (lower than
    the depth camera) cannot seed. The second: the points dropped vertically onto the plane,
    the floor under a table that is seen but not walkable (the paper's Discussion).
    """
    if obstacle_points is None or len(obstacle_points) == 0:
        return np.zeros(grid.shape, bool), np.zeros(grid.shape, bool)
    p = np.asarray(obstacle_points, dtype=np.float64)
    p = p[np.all(np.isfinite(p), axis=1)]
    height = plane.signed_distance(p)
    if min_height_m > 0:
        # Floor noise or a slightly tilted plane lifts far floor points just over stage 1's
        # threshold: a band of such points would cut the floor in two.
        keep = np.abs(height) >= min_height_m
        p, height = p[keep], height[keep]
    feet = p - np.outer(height, plane.normal)
    seen = _rasterise(transform_points(rig.T_fisheye_depth, p), model, grid, dilate_px)
    under = _rasterise(transform_points(rig.T_fisheye_depth, feet), model, grid, dilate_px)
    return seen, under


def wearer_body(grid: WorkingGrid, T_footprint_fisheye: np.ndarray, *, radius_m: float, offset_m: float,
                step: int = 4) -> np.ndarray:
    """Working pixels that see the wearer: a vertical cylinder offset_m behind the camera's foot point.

    The rig hangs on the chest, so rays going backwards and down meet the wearer's torso and
    legs before the floor; their floor is hidden. Computed on every step-th working pixel
    (the silhouette is coarse) and scaled back up.
    """
    if radius_m <= 0:
        return np.zeros(grid.shape, bool)
    R, o = T_footprint_fisheye[:3, :3], T_footprint_fisheye[:3, 3]
    x, y, z = (r[::step, ::step] for r in grid.rays)
    dx, dy, dz = (R[i, 0] * x + R[i, 1] * y + R[i, 2] * z for i in range(3))
    ox, oy = o[0] + offset_m, o[1]   # cylinder axis through (-offset_m, 0)
    # The camera sits on the wearer's chest: never inside the body, at most on its surface.
    radius = min(radius_m, math.hypot(ox, oy) - 0.01)
    a = dx * dx + dy * dy
    b = 2.0 * (ox * dx + oy * dy)
    c = ox * ox + oy * oy - radius * radius
    with np.errstate(invalid='ignore', divide='ignore'):
        t = (-b - np.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
        hit = (t > 0) & (o[2] + t * dz >= 0.0)
    small = (hit & grid.valid[::step, ::step]).view(np.uint8)
    h, w = grid.shape
    return cv2.resize(small, (w, h), interpolation=cv2.INTER_NEAREST).astype(bool)


class SuperpixelEngine:
    """SEEDS superpixels for one image size (the OpenCV object is built once and reused)."""

    def __init__(self, width: int, height: int, options: ExpansionOptions) -> None:
        self.options = options
        self._seeds = cv2.ximgproc.createSuperpixelSEEDS(
            width, height, 3, options.superpixels, options.seeds_levels, options.seeds_prior,
            options.seeds_histogram_bins, False)

    def labels(self, image: np.ndarray) -> tuple[np.ndarray, int]:
        """Labels (h, w) int32 and their count, for a 3-channel uint8 image of this engine's size."""
        self._seeds.iterate(image, self.options.seeds_iterations)
        return self._seeds.getLabels(), int(self._seeds.getNumberOfSuperpixels())


@functools.lru_cache(maxsize=4)
def _bin_tables(options: ExpansionOptions) -> dict[str, np.ndarray]:
    """Per 8-bit level, uint8 lookup tables for cv2.LUT over one HSV channel each.

    hue / sat: the chromatic bin's parts (hue bin * saturation_bins, saturation bin); grey (of
    the saturation) and dark (of the value): 255 where a pixel is too grey or dark for a hue;
    value: the first achromatic bin of the brightness level; tint (of the hue) and tinted (of
    the saturation, 255 where it is enough): the coarse tint added to it.
    """
    o = options
    level = np.arange(256)
    on = o.achromatic_value_bins > 0
    tints = o.achromatic_tint_bins
    table = {
        'hue': np.minimum(level * o.hue_bins // 180, o.hue_bins - 1) * o.saturation_bins,
        'sat': level * o.saturation_bins // 256,
        'grey': ((level < o.achromatic_saturation_max) & on) * 255,
        'dark': ((level < o.achromatic_value_min) & on) * 255,
        'value': o.hue_bins * o.saturation_bins + (level * max(o.achromatic_value_bins, 1) // 256) * (1 + tints),
        'tint': (1 + np.minimum(level * tints // 180, max(tints - 1, 0))) * (tints > 0),
        'tinted': ((level >= o.achromatic_tint_saturation_min) & (tints > 0)) * 255,
    }
    return {k: v.astype(np.uint8) for k, v in table.items()}


def n_colour_bins(options: ExpansionOptions) -> int:
    """Hue-saturation bins, then achromatic_value_bins brightness levels of (1 + tint) bins each."""
    o = options
    return o.hue_bins * o.saturation_bins + o.achromatic_value_bins * (1 + o.achromatic_tint_bins)


def colour_bins(hsv: np.ndarray, options: ExpansionOptions) -> tuple[np.ndarray, int]:
    """Histogram bin (H, W) uint8 of every pixel, and the number of bins (at most 256).

    The paper's Hue-Saturation bins, for pixels whose hue means something; pixels with too
    little saturation or light for a stable hue (grey floors, shadows) go into brightness bins
    instead of scattering over random hues; those of them with some saturation keep a coarse
    tint (a bluish grey floor is not a beige wall of the same brightness).
    """
    o = options
    n_bins = n_colour_bins(o)
    if n_bins > 256:
        raise ValueError(f'{n_bins} colour bins do not fit in 8 bits')
    t = _bin_tables(o)
    h, sat, v = cv2.split(hsv)
    index = cv2.add(cv2.LUT(h, t['hue']), cv2.LUT(sat, t['sat']))
    if o.achromatic_value_bins > 0:
        dark = cv2.LUT(v, t['dark'])
        value = cv2.LUT(v, t['value'])
        if o.achromatic_tint_bins > 0:
            keeps_tint = cv2.bitwise_and(cv2.LUT(sat, t['tinted']), cv2.bitwise_not(dark))
            value = cv2.add(value, cv2.bitwise_and(cv2.LUT(h, t['tint']), keeps_tint))
        cv2.copyTo(value, cv2.bitwise_or(cv2.LUT(sat, t['grey']), dark), index)
    return index, n_bins


def label_histograms(bins: np.ndarray, labels: np.ndarray, n_labels: int, n_bins: int) -> np.ndarray:
    """Normalised histograms (L, n_bins) float32 of the pixels of every label, all at once."""
    flat = labels.astype(np.int64).ravel() * n_bins + bins.ravel()
    hist = np.bincount(flat, minlength=n_labels * n_bins).reshape(n_labels, n_bins).astype(np.float32)
    hist /= np.maximum(hist.sum(axis=1, keepdims=True), 1.0)
    return hist


def similarities(roots_a: np.ndarray, roots_b: np.ndarray) -> np.ndarray:
    """Bhattacharyya coefficients (A, B) between rows of square-rooted histograms.

    A matrix product with the second operand contiguous: the nodes run with one BLAS thread,
    where it takes a tenth of an einsum's time (a threaded gemm on busy cores may not).
    """
    return roots_a @ np.ascontiguousarray(roots_b.T)


def smooth_histograms(hist: np.ndarray, options: ExpansionOptions) -> np.ndarray:
    """Histograms (L, n_bins) with bin_smoothing of each bin's count spread to each neighbouring bin.

    Neighbours along hue (circular), saturation and achromatic brightness: a shadow or a lamp
    shifts a floor's colour by a bin or so, which a plain Bhattacharyya coefficient punishes as
    much as a wholly different colour.
    """
    w = options.bin_smoothing
    if w <= 0:
        return hist
    o = options
    n_chroma = o.hue_bins * o.saturation_bins
    chroma = hist[:, :n_chroma].reshape(-1, o.hue_bins, o.saturation_bins)
    out_c = (1 - 2 * w) * chroma + w * (np.roll(chroma, 1, axis=1) + np.roll(chroma, -1, axis=1))
    # Saturation and brightness do not wrap: the end bins keep what would spill over.
    sat = out_c
    out_c = (1 - 2 * w) * sat
    out_c[:, :, 1:] += w * sat[:, :, :-1]
    out_c[:, :, :-1] += w * sat[:, :, 1:]
    out_c[:, :, 0] += w * sat[:, :, 0]
    out_c[:, :, -1] += w * sat[:, :, -1]
    grey = hist[:, n_chroma:].reshape(len(hist), max(o.achromatic_value_bins, 1), -1)
    out_g = (1 - 2 * w) * grey
    if o.achromatic_value_bins > 0:
        out_g[:, 1:] += w * grey[:, :-1]
        out_g[:, :-1] += w * grey[:, 1:]
        out_g[:, 0] += w * grey[:, 0]
        out_g[:, -1] += w * grey[:, -1]
    out_g = out_g.reshape(len(hist), -1)
    return np.concatenate([out_c.reshape(len(hist), -1), out_g], axis=1).astype(np.float32)


def adjacency(labels: np.ndarray, n_labels: int) -> tuple[np.ndarray, np.ndarray]:
    """CSR adjacency of superpixels (4-neighbouring pixels with different labels): (starts, neighbours)."""
    flat = labels.ravel()
    w = labels.shape[1]
    right = np.flatnonzero(labels[:, :-1] != labels[:, 1:])
    right += right // (w - 1)          # index of the left pixel in the whole image
    down = np.flatnonzero(labels[:-1] != labels[1:])
    a = np.concatenate([flat[right], flat[down]]).astype(np.int64)
    b = np.concatenate([flat[right + 1], flat[down + w]]).astype(np.int64)
    touching = np.zeros(n_labels * n_labels, bool)
    touching[a * n_labels + b] = True
    touching[b * n_labels + a] = True
    src, dst = np.nonzero(touching.reshape(n_labels, n_labels))
    return np.searchsorted(src, np.arange(n_labels + 1)), dst


def _touching(selected: np.ndarray, starts: np.ndarray, neighbours: np.ndarray) -> np.ndarray:
    """Superpixels adjacent to a selected one (CSR adjacency)."""
    src = np.repeat(np.arange(len(starts) - 1), np.diff(starts))
    out = np.zeros(len(selected), bool)
    out[neighbours[selected[src]]] = True
    return out


def _per_bin(bins: np.ndarray, flags: np.ndarray) -> np.ndarray:
    """flags (n_bins,) bool looked up for every pixel's colour bin (uint8 bins: one cv2.LUT)."""
    table = np.zeros(256, np.uint8)
    table[:len(flags)] = flags
    return cv2.LUT(bins, table).view(bool)


def _smooth(mask: np.ndarray) -> np.ndarray:
    """A 3x3 majority vote: isolated pixels of a rare colour (noise) do not punch holes."""
    return cv2.blur(mask.view(np.uint8), (3, 3)) * 9 >= 5 if mask.dtype == bool else mask


def enclosed_holes(mask: np.ndarray, fillable: np.ndarray, *, max_fraction: float) -> np.ndarray:
    """Pockets of not-mask wholly surrounded by mask, every pixel fillable, each small enough.

    A pocket that touches the image's edge, holds a pixel that may not be floor (above the
    horizon, outside the circle, an obstacle, the wearer) or is larger than max_fraction of the
    image stays out: only refused patches inside the floor (a shadow, a sunlit tile) join.
    """
    if not np.any(mask):
        return np.zeros(mask.shape, bool)
    n, comp = cv2.connectedComponents((~mask).view(np.uint8), connectivity=4)
    bad = np.zeros(n, bool)
    bad[comp[~fillable & ~mask]] = True
    for edge in (comp[0], comp[-1], comp[:, 0], comp[:, -1]):
        bad[edge] = True
    bad |= np.bincount(comp.ravel(), minlength=n) > max_fraction * mask.size
    bad[comp[mask]] = True   # the label of mask pixels themselves
    return ~bad[comp]


def _boundary_counts(comp: np.ndarray, n: int, open_: np.ndarray, closed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per component, how many of its pixels touch (4-neighbours) open_ pixels or the image edge,
    and how many touch closed ones."""
    cross = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    inside = comp > 0
    touch_open = cv2.dilate(open_.view(np.uint8), cross, borderType=cv2.BORDER_CONSTANT, borderValue=1).view(bool)
    touch_closed = cv2.dilate(closed.view(np.uint8), cross, borderType=cv2.BORDER_CONSTANT, borderValue=0).view(bool)
    return (np.bincount(comp[touch_open & inside], minlength=n),
            np.bincount(comp[touch_closed & inside], minlength=n))


def shadow_pockets(mask: np.ndarray, fillable: np.ndarray, hidden: np.ndarray | None, small: np.ndarray,
                   options: ExpansionOptions, *, max_px: float, open_share: float | None = None) -> np.ndarray:
    """Pockets (up to max_px pixels each) of not-mask fillable pixels (nearly) enclosed by mask and hidden pixels (the wearer),
    of the floor's chromaticity at another brightness: the wearer's own shadow, a highlight on the
    floor. The caller keeps fillable to the near floor (beyond it a pocket is open) and passes the
    box of it; the floor's colour is that of the mask in it."""
    o = options
    out = np.zeros(mask.shape, bool)
    closed = mask if hidden is None else mask | hidden
    fill = fillable & ~mask
    ref = mask
    if not np.any(ref) or not np.any(fill):
        return out
    n, comp = cv2.connectedComponents(fill.view(np.uint8), connectivity=4)
    open_px, closed_px = _boundary_counts(comp, n, ~fill & ~closed, closed)
    size = np.bincount(comp.ravel(), minlength=n)
    open_share = o.shadow_open_share if open_share is None else open_share
    keep = (open_px <= open_share * (open_px + closed_px)) & (size <= max_px)
    keep[0] = False   # the mask and what may not be floor
    if not np.any(keep):
        return out
    # Chromaticity and brightness of mean colours (b, g, r over their sum).
    ref_bgr = np.array(cv2.mean(small, mask=ref.view(np.uint8))[:3])
    sel = keep[comp]
    labels = comp[sel]
    bgr_sel = small[sel]
    sums = np.stack([np.bincount(labels, weights=bgr_sel[:, k], minlength=n) for k in range(3)], axis=1)
    total = np.maximum(sums.sum(axis=1), 1.0)
    chroma = sums / total[:, None]
    ref_chroma = ref_bgr / max(ref_bgr.sum(), 1.0)
    ratio = total / np.maximum(np.bincount(labels, minlength=n), 1) / max(ref_bgr.sum(), 1.0)
    lo, hi = o.shadow_value_ratio
    keep &= (np.abs(chroma - ref_chroma).sum(axis=1) <= o.shadow_chroma_max) & (ratio >= lo) & (ratio <= hi)
    return keep[comp]


def border_band(mask: np.ndarray, colour_ok: np.ndarray, band_px: int) -> np.ndarray:
    """Pixels within band_px of mask whose colour a reference holds (superpixel borders)."""
    k = np.ones((2 * band_px + 1, 2 * band_px + 1), np.uint8)
    return cv2.dilate(mask.view(np.uint8), k).astype(bool) & colour_ok


def grow_region(starts: np.ndarray, neighbours: np.ndarray, seeds: np.ndarray, allowed: np.ndarray,
                reference_similarity: np.ndarray, roots: np.ndarray, value: np.ndarray,
                value_ok: np.ndarray, options: ExpansionOptions, *, similarity_min: float,
                reference_min: float) -> np.ndarray:
    """Seeded region growing over superpixels (a BFS over superpixels, not pixels).

    A neighbour joins when allowed (below the horizon) and close to a reference histogram with a
    brightness the seed has; or, less close to the references, very close in colour and
    brightness to the floor superpixel that reaches it (so that a floor darkening slowly into
    a shadow is followed step by step, but a dark bookcase of the floor's hue is not).
    """
    floor = seeds & allowed
    queue = deque(np.flatnonzero(floor).tolist())
    strong = (reference_similarity >= similarity_min) & value_ok
    weak = reference_similarity >= reference_min
    step = math.log(options.neighbour_value_ratio)
    log_value = np.log(np.maximum(value, 1.0))
    while queue:
        i = queue.popleft()
        for j in neighbours[starts[i]:starts[i + 1]]:
            if floor[j] or not allowed[j] or not weak[j]:
                continue
            if strong[j] or (float(roots[i] @ roots[j]) >= options.neighbour_similarity_min
                             and abs(log_value[j] - log_value[i]) <= step):
                floor[j] = True
                queue.append(j)
    return floor


@dataclass(frozen=True, eq=False)
class Superpixels:
    """One image's superpixels and what region growing needs of them."""

    labels: np.ndarray       # (h, w) int32
    count: int
    area: np.ndarray         # (L,) pixels
    bins: np.ndarray         # (h, w) colour bin of every pixel
    n_bins: int
    roots: np.ndarray        # (L, n_bins) square roots of the normalised colour histograms, smoothed
    sharp_roots: np.ndarray  # (L, n_bins) the same unsmoothed (to tell floor from what is surely not)
    value_image: np.ndarray  # (h, w) uint8 HSV value (brightness)
    value: np.ndarray        # (L,) mean brightness
    small: np.ndarray        # (h, w, 3) the working-resolution BGR image
    starts: np.ndarray       # (L + 1,) CSR adjacency of the superpixels (see adjacency)
    neighbours: np.ndarray
    prepare_ms: float = 0.0  # what computing all this took

    def share(self, mask: np.ndarray) -> np.ndarray:
        """Share of each superpixel's pixels inside mask (h, w) bool."""
        return np.bincount(self.labels.ravel()[mask.ravel()], minlength=self.count) / self.area


class FloorExpander:
    """Stage 2 for one rig: fisheye image + plane + depth floor mask -> expanded floor mask."""

    def __init__(self, rig: Rig, *, options: ExpansionOptions = ExpansionOptions()) -> None:
        self.rig = rig
        self.options = options
        self.model = fisheye_model(rig.fisheye)
        self.depth = depth_model(rig.depth)
        self.grid = working_grid(self.model, options.work_scale)
        h, w = self.grid.shape
        # SEEDS runs over the columns the image circle spans (nothing outside it is floor).
        cols = np.flatnonzero(self.grid.valid.any(axis=0))
        self._columns = (int(cols[0]), int(cols[-1]) + 1) if len(cols) else (0, w)
        self._engine = SuperpixelEngine(self._columns[1] - self._columns[0], h, options)
        self._full_valid = self.model.pixel_rays()[1]

    def image_problem(self, bgr: np.ndarray) -> str:
        """Why bgr cannot be this rig's fisheye image ('' when it can)."""
        full = (self.model.height, self.model.width)
        if bgr.shape[:2] != full or bgr.ndim != 3 or bgr.shape[2] != 3:
            return f'fisheye image is {bgr.shape}, the rig says {full[1]}x{full[0]} colour'
        return ''

    def prepare(self, bgr: np.ndarray) -> Superpixels:
        """The half of expand() that needs only the image: superpixels and their colour histograms.

        A node runs it as soon as the fisheye frame arrives, while the depth camera's floor of
        the same capture is still being computed in another process.
        """
        problem = self.image_problem(bgr)
        if problem:
            raise ValueError(problem)
        return self._superpixels(bgr)

    def expand(self, image: np.ndarray | Superpixels, plane: FloorPlane | None, depth_mask: np.ndarray | None,
               *, obstacle_points: np.ndarray | None = None) -> ExpansionResult:
        """image: the fisheye BGR image, or what prepare() made of it; plane and obstacle_points are in
        the depth frame; depth_mask is the depth floor mask."""
        if not isinstance(image, Superpixels):
            problem = self.image_problem(image)
            if problem:
                return self._no_floor(problem)
        evidence = self.depth_evidence(plane, depth_mask, obstacle_points=obstacle_points)
        if isinstance(evidence, str):
            return self._no_floor(evidence)
        sp = image if isinstance(image, Superpixels) else self._superpixels(image)
        return self.expand_from(sp, evidence)

    def _no_floor(self, reason: str) -> ExpansionResult:
        """An all-zero mask and why."""
        return ExpansionResult(mask=np.zeros((self.model.height, self.model.width), bool), reason=reason)

    def depth_evidence(self, plane: FloorPlane | None, depth_mask: np.ndarray | None, *,
                       obstacle_points: np.ndarray | None = None) -> DepthEvidence | str:
        """The half of expand() that needs only the depth outputs (plane, mask, obstacle points in the
        depth frame), or why they are no use. A node computes it while the superpixels are made."""
        if plane is None:
            return 'no floor plane for this capture'
        depth_shape = (self.depth.height, self.depth.width)
        if depth_mask is None or depth_mask.shape != depth_shape:
            got = None if depth_mask is None else depth_mask.shape
            return f'depth floor mask is {got}, the rig says {depth_shape}'
        t0 = time.perf_counter()
        a1 = pinhole_floor_area_m2(depth_mask, self.depth, plane, max_range_m=self.options.max_area_distance_m,
                                   stride_px=self.options.area_stride_px)
        seeds = seed_mask(depth_mask, self.depth, plane, self.rig, self.model, self.grid,
                          coarse_stride_px=self.options.seed_stride_px)
        seen, under = obstacle_masks(obstacle_points, plane, self.rig, self.model, self.grid,
                                     self.options.obstacle_dilate_px,
                                     min_height_m=self.options.obstacle_min_height_m)
        T_footprint_fisheye = invert_transform(self.rig.T_fisheye_depth @ footprint_transform(plane))
        body = wearer_body(self.grid, T_footprint_fisheye, radius_m=self.options.body_radius_m,
                           offset_m=self.options.body_offset_m)
        hidden = under | body
        seeds &= ~(seen | hidden)
        return DepthEvidence(plane=plane, seeds=seeds, seen=seen, hidden=hidden, a1_m2=a1,
                             seed_ms=(time.perf_counter() - t0) * 1e3)

    def expand_from(self, sp: Superpixels, evidence: DepthEvidence | str) -> ExpansionResult:
        """expand() from its two halves: prepare()'s superpixels and depth_evidence() (or why there is none)."""
        if isinstance(evidence, str):
            return self._no_floor(evidence)
        result = self.grow(sp, evidence.plane.transformed(self.rig.T_fisheye_depth), evidence.seeds,
                           obstacles=evidence.seen, hidden=evidence.hidden)
        return ExpansionResult(mask=result.mask, reason=result.reason, a1_m2=evidence.a1_m2,
                               a2_m2=result.a2_m2, seed_superpixels=result.seed_superpixels,
                               floor_superpixels=result.floor_superpixels, debug=result.debug,
                               timings_ms={'seed': evidence.seed_ms, **result.timings_ms})

    def grow(self, sp: Superpixels, plane_fisheye: FloorPlane, seeds: np.ndarray, *,
             obstacles: np.ndarray | None = None, hidden: np.ndarray | None = None) -> ExpansionResult:
        """Grow the floor from a working-resolution seed mask; sp from prepare(), plane_fisheye in the
        fisheye frame.

        obstacles: working pixels where obstacles are seen; hidden: pixels whose floor is not
        walkable or not visible (under obstacles, the wearer).
        """
        o = self.options
        t1 = time.perf_counter()
        cos_n = ray_plane_cosines(self.grid, plane_fisheye)
        horizon = below_horizon(cos_n, self.grid.valid, o.horizon_margin_deg)
        not_floor = np.zeros(horizon.shape, bool)
        for m in (obstacles, hidden):
            if m is not None:
                not_floor |= m
        below = horizon & ~not_floor   # obstacles, their feet and the wearer are no floor, nor a way to it
        allowed = sp.share(below) >= o.below_horizon_fraction
        is_seed = (sp.share(seeds) >= o.seed_min_fraction) & allowed
        if not np.any(is_seed):
            return ExpansionResult(mask=np.zeros((self.model.height, self.model.width), bool),
                                   reason='the depth floor covers no superpixel below the horizon',
                                   timings_ms={'superpixels': sp.prepare_ms})
        # References from the seed's own pixels only: a seed superpixel that straddles the foot
        # of an obstacle must not make the obstacle's colour a floor colour.
        picked = self._pick_references(is_seed, sp.area)
        at = np.flatnonzero(seeds)
        references = label_histograms(sp.bins.ravel()[at], sp.labels.ravel()[at], sp.count, sp.n_bins)[picked]
        cross = similarities(sp.roots, np.sqrt(smooth_histograms(references, o)))
        similarity = cross.max(axis=1)
        similarity_min = self._similarity_min(cross[picked])
        seed_value = sp.value_image.ravel()[at]
        lo, seed_median, hi = np.percentile(seed_value, [2, 50, 98])
        value_ok = (sp.value >= lo / o.value_ratio) & (sp.value <= hi * o.value_ratio)
        # What lies above the horizon is certainly not floor (walls, doors, ceiling): a
        # superpixel below it that looks more like those than like the seed is no floor.
        surely_not = ~horizon if obstacles is None else ~horizon | obstacles
        contrast = similarity - self._non_floor_similarity(sp, surely_not)
        if o.contrast_margin > -1:
            value_ok &= contrast >= o.contrast_margin
        starts, neighbours = sp.starts, sp.neighbours
        t2 = time.perf_counter()
        start = is_seed & (similarity >= similarity_min)
        floor = grow_region(starts, neighbours, start, allowed, similarity, sp.roots, sp.value, value_ok, o,
                            similarity_min=similarity_min,
                            reference_min=o.neighbour_reference_min + similarity_min - o.similarity_min)
        mask_small = floor[sp.labels] & below
        support = references.max(axis=0)
        colour_ok = _smooth(_per_bin(sp.bins, support >= o.pixel_support_min))
        # A stricter per-pixel colour test for pixels of refused superpixels (their floor part).
        colour_strict = _smooth(_per_bin(sp.bins, support >= o.border_support_min))
        if o.pixel_support_min > 0:
            # Inside floor superpixels, drop pixels of colours no reference has (their borders).
            mask_small &= colour_ok
        far_box, far_side = None, None
        if o.watershed:
            # Where colour cannot tell floor from wall (the superpixel resembles what lies above
            # the horizon nearly as much as the seed), the edge between them decides.
            unsure = contrast < o.watershed_contrast
            ambiguous = unsure[sp.labels]
            # Far ahead (border_min_m, border_cone_deg), computed over the box of that region only.
            far_ahead = None
            if o.border_completion or o.far_pockets or o.watershed_far_contrast > -1:
                far_box = self._far_ahead_box(cos_n, plane_fisheye)
            if far_box is not None:
                far_ahead = np.zeros(mask_small.shape, bool)
                far_ahead[far_box] = self._far_ahead(cos_n[far_box], plane_fisheye, far_box)
            if np.any(unsure & floor):
                flood = seeds
                if o.watershed_near_m > 0:
                    flood = seeds | (mask_small & within_m(cos_n, plane_fisheye.offset, o.watershed_near_m))
                basin = self._watershed(sp.small, flood, horizon, obstacles)
                if o.watershed_far_contrast > -1 and far_ahead is not None:
                    # Floor far ahead that the flood lost (beyond a lamp's bright band across the
                    # floor, whose two edges are stronger than a door's weak foot): flood again,
                    # from it too (markers in what was lost only, so no floor already won spreads).
                    far = self._far_markers(sp, floor, contrast, seed_median, mask_small, basin, cos_n,
                                            plane_fisheye, far_box, far_ahead)
                    if np.any(far):
                        basin = self._watershed(sp.small, flood | far, horizon, obstacles)
            else:
                # No floor superpixel is ambiguous: nothing for the edge to decide (the border
                # band below keeps to unambiguous colours anyway).
                basin = np.ones(ambiguous.shape, bool)
            mask_small &= ~ambiguous | basin
            if far_ahead is not None:
                if np.any(unsure & floor):
                    side = basin
                else:
                    # No watershed ran for the whole image: one over the box, from the grown floor.
                    side = np.zeros(mask_small.shape, bool)
                    side[far_box] = self._watershed(sp.small[far_box], mask_small[far_box], horizon[far_box],
                                                    None if obstacles is None else obstacles[far_box], box=far_box)
                far_side = side & far_ahead
            if o.border_completion and far_side is not None:
                # Superpixels straddling the floor's border were refused whole; the watershed
                # draws that border to the pixel: take their floor-coloured pixels on its side.
                # Far ahead only: there a superpixel spans floor and wall (the floor is a thin
                # sliver near the horizon); near and to the side, a whole refused superpixel is
                # mostly something else (a kerb, the floor behind the wearer).
                mask_small |= self._complete_border(sp, floor, starts, neighbours,
                                                    allowed & (similarity >= o.border_similarity_min),
                                                    colour_strict & below & far_side)
        mask_small &= ~not_floor
        if o.border_band_px > 0:
            band_ok = colour_strict & below & ~not_floor
            if o.watershed:
                # Only next to colours that tell floor from wall, and on the watershed's floor side.
                band_ok &= basin & ~ambiguous
            mask_small |= border_band(mask_small, band_ok, o.border_band_px)
        if o.shadow_near_m > 0:
            near = within_m(cos_n, plane_fisheye.offset, o.shadow_near_m)
            rows, cols = np.flatnonzero(near.any(axis=1)), np.flatnonzero(near.any(axis=0))
            if len(rows):
                box = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
                # Ahead of the wearer's back (the floor behind is the wearer's or hidden by them).
                ahead = self._floor_axes(plane_fisheye, box)[0] * np.float32(plane_fisheye.offset) \
                    > o.body_offset_m * cos_n[box]
                fillable = (below & ~not_floor & near)[box] & ahead
                mask_small[box] |= shadow_pockets(mask_small[box], fillable, None if hidden is None else hidden[box],
                                                  sp.small[box], o, max_px=o.shadow_max_fraction * cos_n.size)
        if o.far_pockets and far_side is not None:
            # A lamp's bright band across the floor far ahead: the floor's chromaticity, brighter,
            # between the near floor and the floor beyond it, on the watershed's floor side.
            box = far_box
            fillable = (below & ~not_floor)[box] & far_side[box]
            mask_small[box] |= shadow_pockets(mask_small[box], fillable, None if hidden is None else hidden[box],
                                              sp.small[box], o, max_px=o.shadow_max_fraction * cos_n.size,
                                              open_share=o.far_open_share)
        if o.fill_holes:
            mask_small |= enclosed_holes(mask_small, below & ~not_floor, max_fraction=o.max_hole_fraction)
        t3 = time.perf_counter()
        a2 = area_on_plane_m2(cos_n[mask_small], self.grid.omega[mask_small], plane_fisheye.offset,
                              max_range_m=o.max_area_distance_m)
        mask = self._upscale(mask_small)
        t4 = time.perf_counter()
        return ExpansionResult(
            mask=mask, a2_m2=a2, seed_superpixels=int(start.sum()), floor_superpixels=int(floor.sum()),
            debug={'labels': sp.labels, 'seeds': seeds, 'colour_strict': colour_strict, 'basin': basin if o.watershed else None, 'below': below, 'floor_small': mask_small,
                   'similarity': similarity, 'obstacles': not_floor, 'contrast': contrast,
                   'value_ok': value_ok, 'floor_superpixels': floor, 'similarity_min': similarity_min},
            timings_ms={'superpixels': sp.prepare_ms, 'histograms': (t2 - t1) * 1e3,
                        'grow': (t3 - t2) * 1e3, 'area_upscale': (t4 - t3) * 1e3})

    def _superpixels(self, bgr: np.ndarray) -> Superpixels:
        o = self.options
        t0 = time.perf_counter()
        h, w = self.grid.shape
        small = cv2.resize(bgr[:h * o.work_scale, :w * o.work_scale], (w, h), interpolation=cv2.INTER_AREA)
        hsv = cv2.cvtColor(small, cv2.COLOR_BGR2HSV)
        c0, c1 = self._columns
        labels, count = self._engine.labels(cv2.cvtColor(np.ascontiguousarray(small[:, c0:c1]), cv2.COLOR_BGR2Lab))
        if (c0, c1) != (0, w):
            labels = cv2.copyMakeBorder(labels, 0, 0, c0, w - c1, cv2.BORDER_REPLICATE)
        bins, n_bins = colour_bins(hsv, o)
        flat = labels.ravel()
        area = np.maximum(np.bincount(flat, minlength=count), 1).astype(np.float32)
        value_image = np.ascontiguousarray(hsv[..., 2])
        value = np.bincount(flat, weights=value_image.ravel(), minlength=count) / area
        hist = label_histograms(bins, labels, count, n_bins)
        roots = np.sqrt(smooth_histograms(hist, o))
        sharp = roots if o.bin_smoothing <= 0 or not o.sharp_contrast else np.sqrt(hist)
        # The adjacency depends on the labels only: made here, before the depth outputs come.
        starts, neighbours = adjacency(labels, count)
        return Superpixels(labels=labels, count=count, area=area, bins=bins, n_bins=n_bins, roots=roots,
                           starts=starts, neighbours=neighbours,
                           sharp_roots=sharp,
                           value_image=value_image, value=value, small=small,
                           prepare_ms=(time.perf_counter() - t0) * 1e3)

    def _watershed(self, small: np.ndarray, seeds: np.ndarray, horizon: np.ndarray,
                   obstacles: np.ndarray | None, *, box: tuple[slice, slice] | None = None) -> np.ndarray:
        """Pixels a marker-based watershed gives to the seed rather than to what is surely not floor.

        Where floor and walls have the same colour (grey tiles, white paint), colour cannot tell
        them apart, but the edge where they meet can: flooding the image's gradient from both
        sides puts the border on the strongest edge between the depth seed and what lies above
        the horizon or is a seen obstacle.
        """
        markers = np.zeros(seeds.shape, np.int32)
        kernel = np.ones((3, 3), np.uint8)
        valid = self.grid.valid if box is None else self.grid.valid[box]   # the arrays cover box only
        # Above the horizon inside the image circle (outside it there is nothing to flood from:
        # the circle's rim would otherwise eat the floor along it).
        sure_not = valid & ~horizon
        if obstacles is not None:
            sure_not |= obstacles
        markers[cv2.erode(sure_not.view(np.uint8), kernel).astype(bool)] = 2
        markers[~valid] = 3   # outside the circle: a basin of its own, which decides nothing
        markers[cv2.erode(seeds.view(np.uint8), kernel).astype(bool)] = 1
        # Only the unmarked pixels are flooded: cut the image to their box (with a margin for the
        # blur and the gradient), which gives the same basins for much less work.
        free = markers == 0
        rows, cols = np.flatnonzero(free.any(axis=1)), np.flatnonzero(free.any(axis=0))
        basin = markers != 2
        if len(rows) == 0:
            return basin
        margin = 2 * max(self.options.watershed_blur_px, 0) + 2
        h, w = free.shape
        r0, r1 = max(rows[0] - margin, 0), min(rows[-1] + margin + 1, h)
        c0, c1 = max(cols[0] - margin, 0), min(cols[-1] + margin + 1, w)
        crop = np.ascontiguousarray(self._blurred(small[r0:r1, c0:c1]))
        basin[r0:r1, c0:c1] = cv2.watershed(crop, markers[r0:r1, c0:c1].copy()) != 2
        return basin

    def _far_markers(self, sp: Superpixels, floor: np.ndarray, contrast: np.ndarray, seed_value: float,
                     mask_small: np.ndarray, basin: np.ndarray, cos_n: np.ndarray, plane_fisheye: FloorPlane,
                     box: tuple[slice, slice], far_ahead: np.ndarray) -> np.ndarray:
        """Markers of floor for a second flood: the grown floor (mask_small) of superpixels far ahead
        (far_ahead, over box) up to watershed_far_max_m, unlike what lies above the horizon
        (watershed_far_contrast), about as bright as the seed, that the first flood (basin) lost."""
        o = self.options
        out = np.zeros(mask_small.shape, bool)
        lo, hi = o.watershed_far_value_ratio
        sure = floor & (contrast >= o.watershed_far_contrast) & (sp.value >= lo * seed_value) \
            & (sp.value <= hi * seed_value)
        if not np.any(sure):
            return out
        labels, grown = sp.labels[box], mask_small[box]
        region = far_ahead[box] & within_m(cos_n[box], plane_fisheye.offset, o.watershed_far_max_m)
        # Whole superpixels only: one reaching past the region may hold the wall's foot.
        sure &= np.bincount(labels[region], minlength=sp.count) >= o.watershed_far_share * sp.area
        # ... and mostly lost: the rest of the floor keeps the first flood's borders.
        sure &= np.bincount(labels[grown & ~basin[box]], minlength=sp.count) >= o.watershed_far_lost_share * sp.area
        out[box] = sure[labels] & grown
        return out

    def _blurred(self, small: np.ndarray) -> np.ndarray:
        """The working image smoothed for edges: thin grout lines must not beat the wall's edge."""
        if self.options.watershed_blur_px <= 0:
            return small
        k = 2 * self.options.watershed_blur_px + 1
        return cv2.GaussianBlur(small, (k, k), 0)

    def _complete_border(self, sp: Superpixels, floor: np.ndarray, starts: np.ndarray, neighbours: np.ndarray,
                         candidate: np.ndarray, pixel_ok: np.ndarray) -> np.ndarray:
        """Pixels (pixel_ok) of candidate superpixels on the floor's border, ring after ring: a ring
        superpixel mostly taken (border_pass_share) lets the next ring be completed too."""
        o = self.options
        out = np.zeros(pixel_ok.shape, bool)
        reached = floor.copy()
        for _ in range(max(o.border_rings, 1)):
            ring = _touching(reached, starts, neighbours) & candidate & ~reached
            add = ring[sp.labels] & pixel_ok
            out |= add
            passed = ring & (sp.share(add) >= o.border_pass_share)
            if not np.any(passed):
                break
            reached |= passed
        return out

    def _floor_axes(self, plane_fisheye: FloorPlane, box: tuple[slice, slice] | None = None,
                    step: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """Each working ray's components (over box, every step-th pixel) along the camera's view
        direction laid on the floor and across it (to the side): a ray meeting the floor at
        t = height / -(n . v) lands t * along ahead."""
        n = plane_fisheye.normal.astype(np.float32)
        forward = np.array([0.0, 0.0, 1.0], np.float32) - n[2] * n
        forward /= max(float(np.linalg.norm(forward)), 1e-6)
        side = np.cross(n, forward)
        box = box or (slice(None), slice(None))
        x, y, z = (r[box][::step, ::step] for r in self.grid.rays)
        return (x * forward[0] + y * forward[1] + z * forward[2]), (x * side[0] + y * side[1] + z * side[2])

    def _far_ahead(self, cos_n: np.ndarray, plane_fisheye: FloorPlane, box: tuple[slice, slice] | None = None,
                   step: int = 1) -> np.ndarray:
        """Rays (cos_n over box, every step-th) meeting the floor at least border_min_m ahead, within
        border_cone_deg of the view direction."""
        o = self.options
        along, across = self._floor_axes(plane_fisheye, box, step)
        return (cos_n < 0) & (along * np.float32(plane_fisheye.offset) >= o.border_min_m * -cos_n) \
            & (np.abs(across) <= along * np.float32(math.tan(math.radians(o.border_cone_deg))))

    def _far_ahead_box(self, cos_n: np.ndarray, plane_fisheye: FloorPlane, step: int = 4) -> tuple[slice, slice] | None:
        """The box (working pixels) of the far-ahead region, found on every step-th pixel (None: empty)."""
        coarse = self._far_ahead(cos_n[::step, ::step], plane_fisheye, step=step)
        rows, cols = np.flatnonzero(coarse.any(axis=1)), np.flatnonzero(coarse.any(axis=0))
        if len(rows) == 0:
            return None
        h, w = cos_n.shape
        return (slice(max(rows[0] * step - step, 0), min(rows[-1] * step + 2 * step, h)),
                slice(max(cols[0] * step - step, 0), min(cols[-1] * step + 2 * step, w)))

    def _non_floor_similarity(self, sp: Superpixels, surely_not: np.ndarray) -> np.ndarray:
        """Each superpixel's best Bhattacharyya coefficient to superpixels that are surely not floor
        (wholly above the horizon or on seen obstacles, inside the image circle)."""
        negatives = np.flatnonzero((sp.share(surely_not & self.grid.valid) > 0.95))
        if len(negatives) == 0:
            return np.zeros(sp.count)
        keep = np.linspace(0, len(negatives) - 1, min(len(negatives), self.options.max_references))
        negatives = negatives[keep.astype(int)]
        return similarities(sp.sharp_roots, sp.sharp_roots[negatives]).max(axis=1)

    def _similarity_min(self, seed_cross: np.ndarray) -> float:
        """The similarity a superpixel needs, learnt from how alike the seed's superpixels are.

        seed_cross (R, R): each reference superpixel against every reference histogram. A
        uniform floor (its superpixels alike, as 0.95) asks as much of a candidate (less
        adaptive_slack); a varied one (planks, grass) falls back to similarity_min.
        """
        o = self.options
        if o.adaptive_slack <= 0 or len(seed_cross) < 3:
            return o.similarity_min
        others = seed_cross.copy()
        np.fill_diagonal(others, -1.0)   # leave each one out
        typical = float(np.percentile(others.max(axis=1), 10))
        return float(np.clip(typical - o.adaptive_slack, o.similarity_min, o.similarity_cap))

    def _pick_references(self, is_seed: np.ndarray, area: np.ndarray) -> np.ndarray:
        """Seed superpixels whose histograms serve as references (the largest, up to max_references)."""
        idx = np.flatnonzero(is_seed)
        if len(idx) > self.options.max_references:
            idx = idx[np.argsort(area[idx])[::-1][:self.options.max_references]]
        return idx

    def _upscale(self, mask_small: np.ndarray) -> np.ndarray:
        full_h, full_w = self.model.height, self.model.width
        up = cv2.resize(mask_small.view(np.uint8) * np.uint8(255), None, fx=self.options.work_scale,
                        fy=self.options.work_scale, interpolation=cv2.INTER_LINEAR)
        out = np.zeros((full_h, full_w), bool)
        out[:up.shape[0], :up.shape[1]] = up[:full_h, :full_w] >= 128
        return out & self._full_valid

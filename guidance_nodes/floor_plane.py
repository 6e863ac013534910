# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Stage 1: the floor plane from a depth image, its inlier mask, floor and obstacle points.

The floor is chosen by what a floor is, not by size alone: its normal lies near the up
direction expected from the mount (a prior: camera pitch and roll), the camera is above it at
a plausible height, and nothing solid lies below it. The last rule is what keeps a desk top
(the floor is under it) or a plane slicing a wall (half the wall is under it) from winning
over the real floor. Hypotheses come from a vectorised RANSAC over a strided subsample of the
depth image; the winner is refined by least squares on its inliers. FloorTracker smooths the
plane over frames and rejects implausible jumps. The options are in floor_plane_options.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import functools
import math
import time

from guidance_nodes.floor_plane_options import FloorOptions
from guidance_nodes.floor_plane_options import MountPrior
from guidance_nodes.floor_plane_options import PlaneOptions
from guidance_nodes.floor_plane_options import TrackerOptions
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.plane_area import points_floor_area_m2
from guidance_nodes.rig import Mount
import numpy as np


@dataclass(frozen=True)
class FloorResult:
    """One depth frame's floor: plane is None (and reason says why) when there is no floor."""

    plane: FloorPlane | None
    reason: str
    floor_mask: np.ndarray             # (H, W) bool, depth pixels on the plane
    floor_points: np.ndarray           # (N, 3) float32, depth frame
    obstacle_points: np.ndarray        # (M, 3) float32, depth frame
    status: str = 'none'               # fresh | smoothed | held | relocked | none
    timings_ms: dict[str, float] = field(default_factory=dict)


def _empty_points() -> np.ndarray:
    return np.zeros((0, 3), np.float32)


def _no_floor(shape: tuple[int, int], reason: str, timings_ms: dict[str, float]) -> FloorResult:
    return FloorResult(plane=None, reason=reason, floor_mask=np.zeros(shape, bool),
                       floor_points=_empty_points(), obstacle_points=_empty_points(),
                       timings_ms=timings_ms)


@functools.lru_cache(maxsize=16)
def _normalised_rays(model: PinholeModel, stride_px: int) -> tuple[np.ndarray, np.ndarray]:
    """x/z and y/z (H', W') float32 of the strided pixel grid."""
    u = (np.arange(0, model.width, stride_px, dtype=np.float32) - model.cx) / model.fx
    v = (np.arange(0, model.height, stride_px, dtype=np.float32) - model.cy) / model.fy
    return np.broadcast_to(u[None, :], (len(v),
                                        len(u))), np.broadcast_to(v[:, None], (len(v), len(u)))


def _valid_range(z: np.ndarray, options: PlaneOptions) -> np.ndarray:
    with np.errstate(invalid='ignore'):
        return np.isfinite(z) & (z >= options.min_range_m) & (z <= options.max_range_m)


def strided_points(depth_m: np.ndarray, model: PinholeModel, stride_px: int,
                   options: PlaneOptions) -> tuple[np.ndarray, np.ndarray]:
    """Points (H', W', 3) of the strided grid and their validity (range limits applied)."""
    z = depth_m[::stride_px, ::stride_px]
    xn, yn = _normalised_rays(model, stride_px)
    valid = _valid_range(z, options)
    zf = np.where(valid, z, np.nan).astype(np.float32)
    return np.stack([xn * zf, yn * zf, zf], axis=-1), valid


def valid_points(grid: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """
    Return the (N, 3) points of a (H', W', 3) grid where valid.

    np.compress: ~10x faster than grid[valid].
    """
    return np.compress(valid.ravel(), grid.reshape(-1, 3), axis=0)


def _hypotheses(grid: np.ndarray, valid: np.ndarray, options: PlaneOptions,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Plane hypotheses (normals (K, 3), offsets (K,)) from point triples drawn near each other."""
    rows, cols = np.nonzero(valid)
    k = options.hypotheses
    first = rng.integers(0, len(rows), k)
    radius = max(2, options.sample_radius_px // options.stride_px)
    r = np.clip(rows[first, None] + rng.integers(-radius, radius + 1, (k, 2)), 0, valid.shape[0]
                - 1)
    c = np.clip(cols[first, None] + rng.integers(-radius, radius + 1, (k, 2)), 0, valid.shape[1]
                - 1)
    ok = valid[r[:, 0], c[:, 0]] & valid[r[:, 1], c[:, 1]]
    p0 = grid[rows[first], cols[first]][ok].astype(np.float64)
    p1 = grid[r[ok, 0], c[ok, 0]].astype(np.float64)
    p2 = grid[r[ok, 1], c[ok, 1]].astype(np.float64)
    normals = np.cross(p1 - p0, p2 - p0)
    norm = np.linalg.norm(normals, axis=1)
    keep = norm > 1e-6
    normals = normals[keep] / norm[keep, None]
    offsets = -np.einsum('ij,ij->i', normals, p0[keep])
    flip = offsets < 0   # orient every normal towards the camera (the origin)
    normals[flip] *= -1
    offsets[flip] *= -1
    return normals, offsets


def _plausible(normals: np.ndarray, offsets: np.ndarray, prior: MountPrior) -> np.ndarray:
    cos_tol = math.cos(math.radians(prior.tolerance_deg))
    return (normals @ prior.up_vector() >= cos_tol) & (offsets >= prior.min_height_m) \
        & (offsets <= prior.max_height_m)


def _scores(points: np.ndarray, normals: np.ndarray, offsets: np.ndarray,
            options: PlaneOptions) -> np.ndarray:
    """Per hypothesis: inliers minus weighted points below the plane (a floor has none below)."""
    # Broadcast rather than a matrix product: OpenBLAS's threaded gemm is ~100x slower than
    # this on a small (K, 3) x (3, M) product when the cores are busy.
    n = normals.astype(np.float32)
    p = points.astype(np.float32, copy=False)
    heights = n[:, 0:1] * p[:, 0] + n[:, 1:2] * p[:, 1] + n[:, 2:3] * p[:, 2]   # (K, M)
    heights += offsets.astype(np.float32)[:, None]
    inliers = np.count_nonzero(np.abs(heights) <= options.inlier_threshold_m, axis=1)
    below = np.count_nonzero(heights < -options.below_margin_m, axis=1)
    return (inliers - options.below_weight * below) / len(points)


def _best_hypothesis(points: np.ndarray, normals: np.ndarray, offsets: np.ndarray,
                     options: PlaneOptions, rng: np.random.Generator) -> int:
    """Preemptive scoring: every hypothesis on a few points, the best few on many."""
    few = points[rng.choice(len(points), min(len(points), options.score_points // 5),
                            replace=False)]
    top = np.argsort(_scores(few, normals, offsets, options))[::-1][:options.finalists]
    many = points[rng.choice(len(points), min(len(points), options.score_points), replace=False)]
    return int(top[np.argmax(_scores(many, normals[top], offsets[top], options))])


def fit_plane_lsq(points: np.ndarray) -> FloorPlane | None:
    """Fit the least-squares plane through (N, 3) points (total: the covariance's least axis)."""
    if len(points) < 3:
        return None
    centre = points.mean(axis=0)
    centred = points - centre
    covariance = np.einsum('ni,nj->ij', centred, centred)   # no threaded gemm (see _scores)
    eigenvalues, eigenvectors = np.linalg.eigh(covariance)
    if eigenvalues[1] < 1e-12 * max(eigenvalues[2], 1e-300):   # collinear points define no plane
        return None
    n = eigenvectors[:, 0]
    return FloorPlane.from_coefficients(*n, -float(n @ centre))


_REFINE_POINTS = 6000   # points the refinement fits on at most (evenly strided)


def refine_plane(points: np.ndarray, plane: FloorPlane, *, threshold_m: float,
                 iterations: int) -> FloorPlane:
    """Re-fit the plane on its inliers a few times (each fit may gather more inliers)."""
    limit = threshold_m
    # A few thousand points fix a plane to well under a millimetre; more only cost time.
    sample = points[::max(1, len(points) // _REFINE_POINTS)]
    for _ in range(iterations):
        inliers = sample[np.abs(plane.signed_distance(sample)) <= limit]
        refit = fit_plane_lsq(inliers.astype(np.float64))
        if refit is None:
            break
        plane = refit
        # Tighten the band to the inliers' own spread (robust sigma from the MAD), so that
        # a wall's foot or a rug's edge within threshold_m cannot tilt the plane.
        spread = 1.4826 * np.median(np.abs(plane.signed_distance(inliers)))
        limit = float(np.clip(3.0 * spread, 0.25 * threshold_m, threshold_m))
    return plane


def _too_little_depth(valid: np.ndarray, options: PlaneOptions) -> str:
    """Why the sampled pixels cannot hold a floor ('' when they can)."""
    n_valid = int(np.count_nonzero(valid))
    if n_valid < options.min_inlier_points:
        return f'too little valid depth ({n_valid} of {valid.size} sampled pixels)'
    return ''


def find_floor(depth_m: np.ndarray, model: PinholeModel, *, prior: MountPrior = MountPrior(),
               options: PlaneOptions = PlaneOptions(),
               rng: np.random.Generator | None = None) -> tuple[FloorPlane | None, str]:
    """Find the floor plane of one depth frame, or None and the reason."""
    rng = rng if rng is not None else np.random.default_rng(0)
    grid, valid = strided_points(depth_m, model, options.stride_px, options)
    why = _too_little_depth(valid, options)
    if why:
        return None, why
    normals, offsets = _hypotheses(grid, valid, options, rng)
    keep = _plausible(normals, offsets, prior)
    if not np.any(keep):
        return (
            None,
            (
                f'no plane within {prior.tolerance_deg:g} deg of the expected up direction at '
                f'{prior.min_height_m:g}-{prior.max_height_m:g} m below the camera'),
        )
    points = valid_points(grid, valid)
    best = _best_hypothesis(points, normals[keep], offsets[keep], options, rng)
    plane = FloorPlane(normal=normals[keep][best], offset=float(offsets[keep][best]))
    plane = refine_plane(points, plane, threshold_m=options.inlier_threshold_m,
                         iterations=options.refine_iterations)
    return _check_floor(points, plane, model, prior, options)


_TRACK_BAND_FACTOR = 3.0   # track_floor's first inlier band, in inlier_threshold_m


def track_floor(depth_m: np.ndarray, model: PinholeModel, previous: FloorPlane, *,
                prior: MountPrior = MountPrior(),
                options: PlaneOptions = PlaneOptions()) -> tuple[FloorPlane | None, str]:
    """
    Find the floor near a previous plane (its inliers re-fitted), checked as find_floor checks.

    No search.

    Between two depth frames a walking wearer's floor moves by millimetres, so the previous plane's
    inliers are this frame's floor: one refinement costs a third of a RANSAC search.
    """
    grid, valid = strided_points(depth_m, model, options.stride_px, options)
    why = _too_little_depth(valid, options)
    if why:
        return None, why
    points = valid_points(grid, valid)
    # A wider first band catches a floor that moved by a few cm (a jolt); the refinement then
    # tightens the band to the inliers' own spread.
    plane = refine_plane(points, previous, threshold_m=_TRACK_BAND_FACTOR
                         * options.inlier_threshold_m,
                         iterations=options.refine_iterations + 1)
    return _check_floor(points, plane, model, prior, options)


def _check_floor(points: np.ndarray, plane: FloorPlane, model: PinholeModel, prior: MountPrior,
                 options: PlaneOptions) -> tuple[FloorPlane | None, str]:
    """Re-apply the floor rules to the refined plane; support is counted on the strided sample."""
    if not _plausible(plane.normal[None], np.array([plane.offset]), prior)[0]:
        tilt = math.degrees(math.acos(np.clip(plane.normal @ prior.up_vector(), -1, 1)))
        return (
            None,
            f'best plane is not a floor ({tilt:.0f} deg from up, {plane.offset:.2f} m below)',)
    heights = plane.signed_distance(points)
    inliers = np.abs(heights) <= options.inlier_threshold_m
    n_in = int(np.count_nonzero(inliers))
    below = int(np.count_nonzero(heights < -options.below_margin_m))
    if n_in - options.below_weight * below < options.min_inlier_points:
        return (
            None,
            (
                f'best floor candidate has too little support ({n_in} inliers, {below} points'
                ' below it)'),
        )
    area = points_floor_area_m2(points[inliers], model, plane, options.stride_px)
    if area < options.min_floor_area_m2:
        return None, f'floor candidate covers only {area:.2f} m^2'
    return plane, ''


def check_floor(depth_m: np.ndarray, model: PinholeModel, plane: FloorPlane, *,
                prior: MountPrior = MountPrior(), options: PlaneOptions = PlaneOptions()) -> str:
    """
    Tell whether plane is still a floor in this depth frame (by the rules of find_floor).

    '' when it is, else why not.
    """
    grid, valid = strided_points(depth_m, model, options.stride_px, options)
    return _check_floor(valid_points(grid, valid), plane, model, prior, options)[1]


def classify_depth(depth_m: np.ndarray, model: PinholeModel, plane: FloorPlane, *,
                   options: PlaneOptions = PlaneOptions()) -> tuple[np.ndarray, np.ndarray,
                                                                    np.ndarray]:
    """
    Classify a depth frame by a plane.

    Returns the full-resolution floor mask (H, W) and the floor and obstacle points (strided).
    """
    n = plane.normal.astype(np.float32)
    xn, yn = _normalised_rays(model, 1)
    z = depth_m
    valid = _valid_range(z, options)
    with np.errstate(invalid='ignore'):
        heights = z * (n[0] * xn + n[1] * yn + n[2]) + np.float32(plane.offset)
        limit = options.mask_threshold_m + options.mask_threshold_per_m2 * z * z
        floor_mask = valid & (np.abs(heights) <= limit)
        s = options.cloud_stride_px
        hs, ms = heights[::s, ::s], floor_mask[::s, ::s]
        obstacle = valid[::s, ::s] & ~ms & (hs >= options.obstacle_min_height_m) \
            & (hs <= options.obstacle_max_height_m)
    obstacle_points = _points_at(xn[::s, ::s], yn[::s, ::s], z[::s, ::s], obstacle)
    f = options.floor_cloud_stride_px
    floor_points = _points_at(xn[::f, ::f], yn[::f, ::f], z[::f, ::f], floor_mask[::f, ::f])
    return floor_mask, floor_points, obstacle_points


def _points_at(xn: np.ndarray, yn: np.ndarray, z: np.ndarray, mask: np.ndarray) -> np.ndarray:
    zm = z[mask].astype(np.float32)
    return np.stack([xn[mask] * zm, yn[mask] * zm, zm], axis=1)


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(float(np.clip(a @ b, -1.0, 1.0))))


class FloorTracker:
    """
    Smooth the floor over frames and rejects implausible jumps.

    Holds the last good plane briefly.

    A candidate within max_jump_deg and max_jump_m of the tracked plane is blended in with the
    weight 1 - exp(-dt / smoothing_time_s) of the new plane: consecutive frames of a 30 Hz sensor
    average out noise, while frames further apart (a slower stream, a dropped frame) are taken
    nearly as they are, so the plane never lags the wearer's sway. A jump is refused while the
    tracked plane is younger than hold_s, unless confirm_frames consecutive candidates agree on it
    (the wearer really moved); after hold_s, the tracker re-locks on whatever it sees.
    """

    def __init__(self, options: TrackerOptions = TrackerOptions(), **changes) -> None:
        """options, with any field given by name changed (FloorTracker(hold_s=1.0))."""
        self.options = replace(options, **changes)
        self.hold_ns = int(self.options.hold_s * 1e9)
        self._plane: FloorPlane | None = None
        self._stamp_ns = 0
        self._pending: list[FloorPlane] = []

    @property
    def plane(self) -> FloorPlane | None:
        return self._plane

    def reset(self) -> None:
        self._plane, self._stamp_ns, self._pending = None, 0, []

    def _close(self, a: FloorPlane, b: FloorPlane) -> bool:
        return _angle_deg(a.normal, b.normal) <= self.options.max_jump_deg \
            and abs(a.offset - b.offset) <= self.options.max_jump_m

    def _lock(self, plane: FloorPlane, stamp_ns: int, status: str) -> tuple[FloorPlane, str]:
        self._plane, self._stamp_ns, self._pending = plane, stamp_ns, []
        return plane, status

    def _new_weight(self, dt_ns: int) -> float:
        if self.options.smoothing_time_s <= 0:
            return 1.0
        return 1.0 - math.exp(-max(dt_ns, 0) / 1e9 / self.options.smoothing_time_s)

    def update(self, candidate: FloorPlane | None, stamp_ns: int) -> tuple[FloorPlane | None, str]:
        """(plane to use, status): fresh, smoothed, held, relocked or none."""
        if self._plane is not None and stamp_ns < self._stamp_ns:
            self.reset()   # time went backwards (a bag started again)
        age_ok = self._plane is not None and stamp_ns - self._stamp_ns <= self.hold_ns
        if candidate is None:
            return (self._plane, 'held') if age_ok else (None, 'none')
        if self._plane is None:
            return self._lock(candidate, stamp_ns, 'fresh')
        if self._close(candidate, self._plane):
            w = self._new_weight(stamp_ns - self._stamp_ns)
            n = w * candidate.normal + (1 - w) * self._plane.normal
            n /= np.linalg.norm(n)
            offset = w * candidate.offset + (1 - w) * self._plane.offset
            return self._lock(FloorPlane(normal=n, offset=float(offset)), stamp_ns, 'smoothed')
        if self._pending and not self._close(candidate, self._pending[-1]):
            self._pending = []
        self._pending.append(candidate)
        if not age_ok or len(self._pending) >= self.options.confirm_frames:
            return self._lock(candidate, stamp_ns, 'relocked')
        return self._plane, 'held'


_TRACK_GAP_NS = 200_000_000   # a re-fit follows only a plane of a frame this recent (else: search)


class FloorEstimator:
    """Stage 1 for a stream of depth frames: find, track and classify."""

    def __init__(self, model: PinholeModel, *, prior: MountPrior = MountPrior(),
                 options: PlaneOptions = PlaneOptions(), tracker: FloorTracker | None = None,
                 seed: int = 0) -> None:
        self.model = model
        self.prior = prior
        self.options = options
        self.tracker = tracker if tracker is not None else FloorTracker()
        self._rng = np.random.default_rng(seed)
        self._tracked_frames = 0      # frames since the last full search
        self._last_stamp_ns: int | None = None

    @classmethod
    def from_options(cls, model: PinholeModel, options: FloorOptions, *, mount: Mount
                     | None = None,
                     seed: int = 0) -> FloorEstimator:
        """
        Build an estimator tuned by all of stage 1's options.

        For a rig worn as mount says (the rig file's).
        """
        return cls(model, prior=options.mount.for_mount(mount), options=options.plane,
                   tracker=FloorTracker(options.tracker), seed=seed)

    def _candidate(self, depth_m: np.ndarray, stamp_ns: int) -> tuple[FloorPlane | None, str]:
        """
        Return this frame's floor.

        A re-fit of the tracked plane, or a full search every n-th frame, after a gap in the stream
        and whenever the re-fit fails.
        """
        previous, last = self.tracker.plane, self._last_stamp_ns
        self._last_stamp_ns = stamp_ns
        recent = last is not None and 0 <= stamp_ns - last <= _TRACK_GAP_NS
        if (
                previous is not None and recent
                and self._tracked_frames + 1 < self.options.search_every_n_frames):
            plane, reason = track_floor(depth_m, self.model, previous, prior=self.prior,
                                        options=self.options)
            if plane is not None:
                self._tracked_frames += 1
                return plane, reason
        self._tracked_frames = 0
        return find_floor(depth_m, self.model, prior=self.prior, options=self.options,
                          rng=self._rng)

    def process(self, depth_m: np.ndarray, stamp_ns: int) -> FloorResult:
        shape = (self.model.height, self.model.width)
        if depth_m.shape != shape:
            return _no_floor(depth_m.shape[:2],
                             f'depth image is {depth_m.shape[1]}x{depth_m.shape[0]}, '
                             f'the rig says {shape[1]}x{shape[0]}', {})
        t0 = time.perf_counter()
        candidate, reason = self._candidate(depth_m, stamp_ns)
        t1 = time.perf_counter()
        plane, status = self.tracker.update(candidate, stamp_ns)
        if plane is None:
            return _no_floor(shape, reason, {'ransac': (t1 - t0) * 1e3})
        if status == 'held':
            # A held plane must still be a floor here: a wall facing the user crosses the old
            # plane in a strip of "inliers", but half the wall lies below it.
            why_not = check_floor(depth_m, self.model, plane, prior=self.prior,
                                  options=self.options)
            if why_not:
                return _no_floor(shape,
                                 f'{reason or "the new plane jumped"}; the held plane does not '
                                 f'fit this frame ({why_not})', {'ransac': (t1 - t0) * 1e3})
            reason = f'held the last plane: {reason or "the new plane jumped"}'
        mask, floor_points, obstacle_points = classify_depth(depth_m, self.model, plane,
                                                             options=self.options)
        t2 = time.perf_counter()
        timings = {'ransac': (t1 - t0) * 1e3, 'classify': (t2 - t1) * 1e3}
        return FloorResult(plane=plane, reason=reason if status == 'held' else '', floor_mask=mask,
                           floor_points=floor_points, obstacle_points=obstacle_points,
                           status=status,
                           timings_ms=timings)

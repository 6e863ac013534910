"""Verification of a Two-line hypothesis on the wall's texture (the paper's cross-ratio and
distance-to-floor tests, and its uniform colour region).

The wall through the two jambs is resampled fronto-parallel from the vertical view: columns are
metres along the wall, rows metres above the floor. A door is a region between the jambs that
is one colour in every row (a panel, or dark for an open door), differs from the wall beside it
at every height from the floor up, and ends at a top edge at a door's height (1.9-2.25 m: with
the floor distance known, height follows from the elevation angle, which is what the paper's
cross-ratio computes), above which the wall's colour returns. A window (its lower part is wall),
a picture or a patch off the floor, a wall patch of door colour that continues past a jamb, or
a region without a top edge at a door's height fail.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from guidance_nodes.door_hypotheses import DoorHypothesis
from guidance_nodes.door_lines import VerticalView


@dataclass(frozen=True)
class VerifyOptions:
    texture_step_m: float = 0.02        # resolution of the fronto-parallel wall texture
    texture_top_m: float = 2.6
    margin_m: float = 0.3               # wall beside each jamb compared with the door
    margin_gap_m: float = 0.08          # left out next to the jamb (frames, shadows)
    inset_m: float = 0.08               # left out inside each jamb
    reveal_depth_m: float = 0.08        # depth of the reveal a panel sits back in the wall
    door_height_min_m: float = 1.9
    door_height_max_m: float = 2.25
    colour_tolerance: float = 16.0      # CIE76 distance from its row's colour still "door"
    min_row_share: float = 0.75         # each row from the floor to the top: share of door colour
    min_distinct_rows: float = 0.95     # share of those rows whose colour differs from the wall's
    body_bottom_m: float = 0.04         # rows checked from here (a window's sill is far higher) ...
    body_top_gap_m: float = 0.1         # ... up to this below the top edge (a frame's head trim)
    body_band_m: float = 0.06           # bands compared for jumps of colour inside the region
    max_body_step: float = 10.0         # CIE76: a larger jump between bands is not one region
    wall_foot_m: tuple[float, float] = (0.02, 0.08)   # the wall's foot beside the door ...
    min_junction_contrast: float = 5.0  # ... must differ from the floor just in front of it (CIE76)
    floor_strip_m: tuple[float, float] = (0.02, 0.12)   # floor sampled this far in front of the wall
    min_wall_contrast: float = 8.0      # CIE76 distance door <-> wall at least on one side
    above_contrast_share: float = 0.75  # ... and above its top edge this share of it (in bright
    #   light the wall above and the door's top wash out alike; the top edge itself must still be sharp)
    min_top_step: float = 7.0           # CIE76 step of the rows' colour at the top edge
    top_band_m: float = 0.12            # bands compared above and below a candidate top edge
    top_trim_m: float = 0.04            # ... the band below may start up to this lower (a frame's trim)
    min_top_edge_share: float = 0.7     # share of the door's columns with that step at the edge
    min_seen_share: float = 0.98        # of the door's pixels up to door_height_min_m in the fisheye
    min_above_seen_m: float = 0.08      # wall seen above the top edge (rows within the fisheye)
    dark_lightness_max: float = 25.0    # L* below which the region is 'dark' (an opening or a dark panel)


@dataclass(frozen=True)
class Verification:
    ok: bool
    reason: str
    height_m: float = float('nan')
    kind: str = ''
    score: float = 0.0
    at_top_edge: bool = False    # failed on the top edge: the same with the jambs' feet a little moved


@dataclass(frozen=True)
class WallTexture:
    """Fronto-parallel resampling of a wall: rows from texture_top_m down to 0, cols along it."""

    lab: np.ndarray       # (Z, S, 3) float32 CIE Lab
    seen: np.ndarray      # (Z, S) bool
    z_m: np.ndarray       # (Z,) height of each row
    s_m: np.ndarray       # (S,) position along the wall from the first foot
    floor_lab: np.ndarray  # (F, S, 3) the floor in front of the wall (floor_strip_m), same columns


def wall_texture(view: VerticalView, fisheye_bgr: np.ndarray, hypothesis: DoorHypothesis, *,
                 options: VerifyOptions = VerifyOptions()) -> WallTexture:
    """Resample the wall plane through the jambs, and the floor strip in front of it, from the
    fisheye image (full size or reduced) through the vertical view's tables (no camera model
    needed: the view's geometry is analytic; on the vertical wall a column is one bearing and one
    horizontal distance)."""
    step = options.texture_step_m
    s_m = np.arange(-options.margin_m, hypothesis.width_m + options.margin_m + 1e-9, step)
    z_m = np.arange(options.texture_top_m, -1e-9, -step)
    near, far = options.floor_strip_m
    depth = np.arange(near, far + 1e-9, step)
    rel = hypothesis.foot_a_xy - view.camera_xy + s_m[:, None] * hypothesis.along_xy     # (S, 2)
    towards = -hypothesis.normal_xy                             # from the wall towards the wearer
    floor = rel[None, :, :] + depth[:, None, None] * towards    # (F, S, 2)
    wall_cols = view.col_of_azimuth(np.arctan2(rel[:, 1], rel[:, 0]))
    wall_rows = view.row_of_elevation(np.arctan2((z_m - view.camera_height_m).astype(np.float32)[:, None],
                                                 np.hypot(rel[:, 0], rel[:, 1]).astype(np.float32)[None, :]))
    floor_cols = view.col_of_azimuth(np.arctan2(floor[..., 1], floor[..., 0]))
    floor_rows = view.row_of_elevation(np.arctan2(-view.camera_height_m, np.hypot(floor[..., 0], floor[..., 1])))
    map_u = np.concatenate([np.broadcast_to(wall_cols, wall_rows.shape), floor_cols]).astype(np.float32)
    map_v = np.concatenate([wall_rows, floor_rows]).astype(np.float32)
    bgr = view.sample_at(fisheye_bgr, map_u, map_v)
    lab = bgr_to_lab(bgr)
    seen = cv2.remap(view.valid_u8, map_u[:len(z_m)], map_v[:len(z_m)], cv2.INTER_NEAREST,
                     borderMode=cv2.BORDER_CONSTANT, borderValue=0) > 0     # the nearest view pixel is seen
    return WallTexture(lab=lab[:len(z_m)], seen=seen, z_m=z_m, s_m=s_m, floor_lab=lab[len(z_m):])


_SRGB_LINEAR = np.where(np.arange(256) <= 10.31475, np.arange(256) / 255.0 / 12.92,
                        ((np.arange(256) / 255.0 + 0.055) / 1.055) ** 2.4).astype(np.float32)
# sRGB (D65) -> XYZ over the white point, as (B, G, R) columns: cv2.transform gives X, Y, Z.
_BGR_TO_XYZ = (np.array([[0.412453, 0.357580, 0.180423], [0.212671, 0.715160, 0.072169],
                         [0.019334, 0.119193, 0.950227]]) / np.array([[0.950456], [1.0], [1.088754]]))[:, ::-1]
_BGR_TO_XYZ = _BGR_TO_XYZ.astype(np.float32)
_LAB_EPSILON = 216.0 / 24389.0


def bgr_to_lab(bgr: np.ndarray) -> np.ndarray:
    """float32 CIE Lab (L 0..100) of a uint8 BGR image, as cv2.cvtColor of bgr / 255 to Lab
    (within 0.35) but exact: the sRGB curve by a table of the 256 levels, the cube root by cv2.pow
    (several times cheaper than OpenCV's float conversion on the small textures here)."""
    xyz = cv2.transform(_SRGB_LINEAR[bgr], _BGR_TO_XYZ)
    f = cv2.pow(xyz, 1.0 / 3.0)
    low = xyz <= _LAB_EPSILON
    if low.any():   # the linear part near black
        f = np.where(low, xyz * np.float32(24389.0 / 27.0 / 116.0) + np.float32(16.0 / 116.0), f)
    fx, fy, fz = cv2.split(f)
    return cv2.merge([116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)])


def _rows(z_m: np.ndarray, low: float, high: float) -> np.ndarray:
    return (z_m >= low) & (z_m <= high)


def _median_colour(lab: np.ndarray, rows: np.ndarray) -> np.ndarray | None:
    """Median colour of the rows' pixels (every column), None when fewer than 10."""
    values = lab[rows].reshape(-1, 3)
    return _fast_median(values, axis=0) if len(values) >= 10 else None


def jamb_insets(view: VerticalView, hypothesis: DoorHypothesis, options: VerifyOptions) -> tuple[float, float]:
    """Insets (m) inside the first and second jamb: seen obliquely, the far jamb's reveal (the
    wall's thickness inside the opening) covers reveal_depth_m * tan(incidence) of the door."""
    centre = hypothesis.centre_xy - view.camera_xy
    cos_incidence = abs(float(hypothesis.normal_xy @ centre)) / max(float(np.linalg.norm(centre)), 1e-9)
    reveal = options.reveal_depth_m * math.tan(math.acos(min(1.0, cos_incidence)))
    far_a = np.linalg.norm(hypothesis.foot_a_xy - view.camera_xy) > np.linalg.norm(hypothesis.foot_b_xy - view.camera_xy)
    return (options.inset_m + reveal, options.inset_m) if far_a else (options.inset_m, options.inset_m + reveal)


def verify(texture: WallTexture, width_m: float, *, insets_m: tuple[float, float] | None = None,
           options: VerifyOptions = VerifyOptions()) -> Verification:
    """Is the wall texture a door between s = 0 and s = width_m? (Two-line verification.)

    Works on row profiles (each row's median colour between the jambs), so that a door lit
    from above, brighter at the top than at the bottom, is still one region: every row must be
    uniform around its own colour and differ from the wall beside it at that height, from the
    floor up to a top edge at a door's height, above which the wall's colour returns.
    """
    o = options
    z, s = texture.z_m, texture.s_m
    inset_a, inset_b = insets_m or (o.inset_m, o.inset_m)
    if width_m - inset_a - inset_b < 0.3:
        return Verification(False, 'too oblique to verify')
    inside = (s >= inset_a) & (s <= width_m - inset_b)
    if texture.seen[_block(_rows(z, 0.0, o.door_height_min_m), inside)].mean() < o.min_seen_share:
        return Verification(False, 'door not entirely inside the fisheye')
    colour = _block_colour(texture, _rows(z, 0.4, 1.7), inside)
    if colour is None:
        return Verification(False, 'door region not seen')
    profile = _fast_median(texture.lab[:, inside], axis=1)                  # (Z, 3) row colours
    row_seen = np.count_nonzero(texture.seen[:, inside], axis=1) / np.count_nonzero(inside)
    height = _top_edge(z, profile, row_seen >= 0.9, o)
    if not o.door_height_min_m <= height <= o.door_height_max_m:
        return Verification(False, f'top edge at {height:.2f} m', height_m=height, at_top_edge=True)
    sharp = _top_edge_share(texture, inside, height, o)
    if sharp < o.min_top_edge_share:
        return Verification(False, f'top edge is not a sharp line across the door ({sharp:.0%} of its '
                            'columns)', height_m=height, at_top_edge=True)
    above = _rows(z, height + 0.04, height + 0.25) & (row_seen >= 0.8)
    if above.sum() * o.texture_step_m < o.min_above_seen_m:
        return Verification(False, 'wall above the door not seen', height_m=height)
    top = _fast_median(profile[_rows(z, height - 0.25, height - 0.06)], axis=0)
    above_colour = _block_colour(texture, above, inside)
    above_contrast = float(np.linalg.norm(above_colour - top)) if above_colour is not None else 0.0
    if above_contrast < o.above_contrast_share * o.min_wall_contrast:
        return Verification(False, f'no colour change at the top edge (dE {above_contrast:.0f})', height_m=height,
                            at_top_edge=True)
    if not _wall_continues_beside(texture, width_m, height, o):
        return Verification(False, 'nothing beside it runs on past its top edge (a wall between two '
                            'doors, not a door)', height_m=height)
    sides = _side_profiles(texture, width_m, height, o)
    side_rows = _rows(z, 0.1, min(height, 1.8))
    contrasts = [float(np.linalg.norm(_fast_median(p[side_rows], axis=0) - colour)) for p in sides]
    if not contrasts:
        return Verification(False, 'no wall seen beside the jambs', height_m=height)
    if max(contrasts) < o.min_wall_contrast:
        return Verification(False, 'same colour as the wall beside it', height_m=height)
    if min(contrasts) < o.min_wall_contrast / 2:
        return Verification(False, 'door colour continues beside a jamb', height_m=height)
    body = _rows(z, o.body_bottom_m, height - o.body_top_gap_m)
    offset = texture.lab[_block(body, inside)] - profile[body, None, :]
    spread_sq = np.einsum('ijk,ijk->ij', offset, offset)                 # squared CIE76 distances
    uniform = float(np.count_nonzero(spread_sq <= o.colour_tolerance ** 2, axis=1).min() / spread_sq.shape[1])
    if uniform < o.min_row_share:
        return Verification(False, f'not one uniform region ({uniform:.0%} in its worst row)', height_m=height)
    distinct = np.max([np.linalg.norm(profile[body] - p[body], axis=1) for p in sides], axis=0)
    distinct_share = float((distinct >= o.min_wall_contrast / 2).mean())
    if distinct_share < o.min_distinct_rows:
        return Verification(False, f'region is wall-coloured in {1 - distinct_share:.0%} of its rows '
                            '(does not reach the floor)', height_m=height)
    junction = _junction_contrast(texture, width_m, o)
    if junction < o.min_junction_contrast:
        return Verification(False, f'no floor-wall junction at the wall line (dE {junction:.0f}): the '
                            'floor mask ends before or beyond the wall', height_m=height)
    kind = 'dark' if colour[0] <= o.dark_lightness_max else 'panel'
    jump = _largest_step(profile[body], max(2, int(round(o.body_band_m / o.texture_step_m))))
    if kind == 'panel' and jump > o.max_body_step:
        # A light gradient changes little from band to band; a sill or floor below is a jump.
        # (A dark opening may show the room beyond: not one colour, but no wall either.)
        return Verification(False, f'colour jumps by dE {jump:.0f} inside the region', height_m=height)

    contrast = min(above_contrast, max(contrasts))
    score = (uniform + distinct_share + min(1.0, contrast / (3 * o.min_wall_contrast))) / 3
    return Verification(True, '', height_m=height, kind=kind, score=float(score))


def _top_edge_share(texture: WallTexture, inside: np.ndarray, height_m: float, o: VerifyOptions) -> float:
    """Share of the door's columns with a sharp step at the top edge: across two rows (within
    +-2 rows of the edge found) at least half the step between the broad bands. A door's top is
    a sharp horizontal line across it; shading on a wall changes slowly."""
    z = texture.z_m
    edge = int(np.argmin(np.abs(z - height_m)))
    lab = texture.lab[:, inside]
    upper = _median_colour(lab, _rows(z, height_m + 0.02, height_m + o.top_band_m))
    lower = _median_colour(lab, _rows(z, height_m - o.top_band_m, height_m - 0.02))
    if upper is None or lower is None:
        return 0.0
    broad = float(np.linalg.norm(upper - lower))
    best = np.zeros(lab.shape[1])
    for r in range(max(edge - 3, 0), min(edge + 3, len(z) - 2)):   # rows r (above) and r + 2 (below)
        best = np.maximum(best, np.linalg.norm(lab[r] - lab[r + 2], axis=1))
    return float((best >= 0.5 * broad).mean())


def _wall_continues_beside(texture: WallTexture, width_m: float, height_m: float, o: VerifyOptions) -> bool:
    """Does the wall beside the door (on at least one side) run on past the top edge's height?

    A door's top edge is a lintel in a wall that continues beside it; a stretch of wall between
    two doors also shows a 'top edge' at a door's height (their tops, a ceiling line) but
    what lies beside it ends there too.
    """
    z, s = texture.z_m, texture.s_m
    below, above = _rows(z, height_m - 0.25, height_m - 0.08), _rows(z, height_m + 0.08, height_m + 0.25)
    for cols in (s <= -o.margin_gap_m, s >= width_m + o.margin_gap_m):
        lower, upper = _block_colour(texture, below, cols), _block_colour(texture, above, cols)
        if lower is None or upper is None:
            continue
        step = np.linalg.norm(lower - upper)
        if step < o.min_wall_contrast:
            return True
    return False


def _junction_contrast(texture: WallTexture, width_m: float, o: VerifyOptions) -> float:
    """Colour step between the wall's foot beside the door and the floor just in front of it,
    the weaker side (inf when no side is seen).

    At the true wall line the floor meets the wall there. A line placed in front of the wall
    (the floor mask stopped short) sees floor on both sides of it, a line behind the wall (the
    mask climbed the wall) sees wall on both: either moves the jambs' feet, so no door.
    """
    z, s = texture.z_m, texture.s_m
    foot = _rows(z, o.wall_foot_m[0], o.wall_foot_m[1])
    steps = []
    for cols in (s <= -o.margin_gap_m, s >= width_m + o.margin_gap_m):
        if cols.sum() < 3 or not texture.seen[_block(foot, cols)].all():
            continue
        wall = _fast_median(texture.lab[_block(foot, cols)].reshape(-1, 3), axis=0)
        floor = _fast_median(texture.floor_lab[:, cols].reshape(-1, 3), axis=0)
        steps.append(float(np.linalg.norm(wall - floor)))
    return min(steps) if steps else float('inf')


def _largest_step(profile: np.ndarray, band: int) -> float:
    """Largest colour distance between a band of rows and the band just below it."""
    if len(profile) < 2 * band:
        return 0.0
    bands = _fast_median(np.lib.stride_tricks.sliding_window_view(profile, band, axis=0), axis=2)
    return float(np.linalg.norm(bands[:-band] - bands[band:], axis=1).max())


def _side_profiles(texture: WallTexture, width_m: float, height_m: float, o: VerifyOptions) -> list[np.ndarray]:
    """Row colours (Z, 3) of the wall left and right of the jambs (those seen), smoothed over rows."""
    z, s = texture.z_m, texture.s_m
    rows = _rows(z, 0.1, min(height_m, 1.8))
    out = []
    for cols in (s <= -o.margin_gap_m, s >= width_m + o.margin_gap_m):
        if cols.sum() < 3 or texture.seen[_block(rows, cols)].mean() < 0.8:
            continue
        seen = texture.seen[:, cols]
        profile = _fast_median(texture.lab[:, cols], axis=1) if seen.all() \
            else _fill_rows(_seen_row_medians(texture.lab[:, cols], seen))
        band = max(1, int(round(o.top_band_m / o.texture_step_m)))
        out.append(cv2.blur(profile.astype(np.float32)[:, None, :], (1, band))[:, 0, :])
    return out


def _fast_median(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """np.median along an axis for NaN-free arrays, by np.partition (without np.median's overhead,
    which dominates on the small arrays here)."""
    a = np.asarray(values)
    n = a.shape[axis]
    if n == 0:
        return np.median(a, axis=axis)
    k = n // 2
    if n % 2:
        return np.take(np.partition(a, k, axis=axis), k, axis=axis)
    part = np.partition(a, (k - 1, k), axis=axis)
    return (np.take(part, k - 1, axis=axis) + np.take(part, k, axis=axis)) / 2


def _seen_row_medians(lab: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """(Z, 3) median colour of each row's seen pixels (NaN for a row without any), as
    np.nanmedian would give, by one sort: unseen pixels are NaN and sort last."""
    values = np.sort(np.where(seen[..., None], lab, np.nan), axis=1)
    count = seen.sum(axis=1)[:, None, None]                       # (Z, 1, 1)
    last = values.shape[1] - 1
    low = np.take_along_axis(values, np.clip((count - 1) // 2, 0, last), axis=1)[:, 0]
    high = np.take_along_axis(values, np.clip(count // 2, 0, last), axis=1)[:, 0]
    return np.where(count[:, 0] > 0, (low + high) / 2, np.nan)


def _fill_rows(profile: np.ndarray) -> np.ndarray:
    """Rows without a seen pixel take the nearest seen row's colour."""
    ok = np.isfinite(profile[:, 0])
    if ok.all() or not ok.any():
        return np.nan_to_num(profile)
    idx = np.arange(len(profile))
    nearest = np.interp(idx, idx[ok], idx[ok]).round().astype(int)
    return profile[nearest]


def _span(mask: np.ndarray) -> slice | None:
    """The slice of a boolean mask that is one run (the usual rows and columns), else None."""
    idx = np.flatnonzero(mask)
    if len(idx) == 0:
        return slice(0, 0)
    return slice(int(idx[0]), int(idx[-1]) + 1) if idx[-1] - idx[0] + 1 == len(idx) else None


def _block(rows: np.ndarray, cols: np.ndarray) -> tuple:
    """Index of the rows x cols block of a (Z, S, ...) texture array for boolean row and column
    masks: two slices (a view) when both are one run, as they usually are, else np.ix_."""
    r, c = _span(rows), _span(cols)
    return (r, c) if r is not None and c is not None else np.ix_(np.flatnonzero(rows), np.flatnonzero(cols))


def _block_colour(texture: WallTexture, rows: np.ndarray, cols: np.ndarray) -> np.ndarray | None:
    """Median colour of the seen pixels of a rows x cols block (None when it has fewer than 10
    pixels, or less than 80% of it is seen, or fewer than 10 seen)."""
    block = _block(rows, cols)
    seen = texture.seen[block]
    if seen.size < 10 or seen.sum() < 0.8 * seen.size:
        return None
    values = texture.lab[block][seen]
    return _fast_median(values, axis=0) if len(values) >= 10 else None


def _top_edge(z: np.ndarray, profile: np.ndarray, row_seen: np.ndarray, o: VerifyOptions) -> float:
    """Height of the strongest colour step of the row profile between 1.6 and 2.5 m.

    A step of bands (each top_band_m tall) rather than a threshold on single rows, so that light
    gradients, signs and vents on a real door do not end it early.
    """
    band = max(2, int(round(o.top_band_m / o.texture_step_m)))
    # bands[k] = median of rows k .. k + band - 1; for an edge between rows i and i + 1 the band
    # above ends at row i (index i - band + 1) and the band below starts at row i + 1.
    bands = _fast_median(np.lib.stride_tricks.sliding_window_view(profile, band, axis=0), axis=2)
    i = np.nonzero((z >= 1.6) & (z <= 2.5))[0]
    i = i[(i - band + 1 >= 0) & (i + 1 < len(bands))]
    seen_bands = np.lib.stride_tricks.sliding_window_view(row_seen, band).all(axis=1)
    i = i[seen_bands[i - band + 1] & seen_bands[i + 1]]   # never an edge against the image border
    if len(i) == 0:
        return float('nan')
    # The band below may start a little lower: a frame's head trim or its groove between.
    below = i[:, None] + 1 + np.arange(int(round(o.top_trim_m / o.texture_step_m)) + 1)[None, :]
    usable = below < len(bands)
    below = np.minimum(below, len(bands) - 1)
    usable &= seen_bands[below]
    usable[:, 0] = True
    steps = np.linalg.norm(bands[i - band + 1][:, None, :] - bands[below], axis=2)
    step = np.where(usable, steps, 0.0).max(axis=1)
    k = int(np.argmax(step))
    return float(z[i[k]] - o.texture_step_m / 2) if step[k] >= o.min_top_step else float('nan')

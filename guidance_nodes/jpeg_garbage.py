# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Find where a JPEG decoded from damaged scan data turns to garbage.

A flipped bit in baseline JPEG scan data either desynchronises the Huffman decoding (the blocks
after it are decoded from the wrong bits: wrong colours and texture, shifted by whole blocks) or
changes one DC difference (every later block of that component is offset by the same amount, the
DC being coded as differences to the previous block). Either way the damage starts at one block
and runs on to the end of the scan (no restart markers: OpenCV and the drivers write none), and
its edges sit on the 8x8 block grid: from the block where it starts to the right end of that
block row, and from the left end of the next row on. A picture's edges fall on any row; a long
run of steps exactly at a block-row edge, with smooth rows on both sides, is the decoder's.

`block_edge_steps(bgr, edge_valid)` measures, for every block-row edge y = 8k, the share of
columns whose step across it is sharp and isolated: in luma larger than twice the steps one row
above and below it and larger than them by `luma_step` levels; in chroma (upsampled from half
size by libjpeg, which spreads a step over three rows, the middle one carrying half of it) larger
than 1.5 times them and by `chroma_step` levels. Counted are the columns inside the lens circle
with light on either side (without a circle: on both sides, so that the lens rim is no edge). The
damage's step runs from column c of the block row starting at y to its right end, and from the
left end to c at y + 16 (one MCU row of 4:2:0 JPEG further down), so each edge's share counts
its stepped columns from c on and those of the edge 16 rows lower before c, at the c that counts
most (not all of both: a picture's steps on two edges would add up).

A partly damaged frame, garbage from row R down (an edge with more than `max_share` of its
columns stepped), is refused whole. The rows above R are a picture, but the damage runs to the
bottom of the image, where the floor nearest the walker is; a floor grown over the rows above
alone would end at an edge that is not there, and a second flip higher up may have changed too
little to be seen. So the frame expands nothing, and image_check says from which row.

Figures (benchmarks/bench_image_check.py: every fisheye frame of the 28 bundled bags, 1280x960):
0.8 ms median per frame. Good frames: the bags' 280 frames as recorded, re-encoded at JPEG
quality 50, 60, 70, 80, 90 and 95 and decoded at 1/2 and 1/4 size (2520), the 28 real frames the
same way (252): none above 0.19 at full size (indoor8_checker_tiles at q50: tile edges on the
grid; the real ds_outdoor_komatsu frame 0.18), 0.29 decoded at 1/2 (indoor7's ceiling line,
sharpened onto a grid row; ds_outdoor_komatsu 0.28). JPEGs with 10
flipped bits (3 seeds per frame) whose damage changes more than 1 % of the lens circle: 0.77 or
more in 95 %; with the other checks 817 of 824 refused (702 without this one). Not refused: a
colour cast over the whole circle (damage in the first block row, the picture intact) and
moderate shifts that the texture beside them hides.

`surround_drift(bgr, surround_sampler(circle))` finds a DC offset where no texture hides it: in
the dark sensor beyond the lens circle, which the offset lights alike on both sides from the
damaged row down (calibration_room frame 3: a green cast of 6-23 levels from row 480, 7.7 % of
the circle moved, at most 0.23 of a block-row edge stepped). `rim_shift(bgr, rim_sampler(circle))`
finds the picture moved sideways by whole blocks against the lens rim (clutter_office frame 5:
16 px from row 80 down; the surround stays dark on one side). With both, 823 of the 824 are
refused; left is the colour cast over the whole circle.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

BLOCK_PX = 8            # JPEG's DCT blocks (at full decode size)
MCU_ROWS = 2            # block rows per MCU row (4:2:0 chroma subsampling, OpenCV's default)
COLUMN_STEP = 2         # every 2nd column: a damaged run is blocks long, a block 4 samples
# of the sampled columns: fewer lit at an edge (the narrow top and bottom of the lens circle,
# a dark frame) and its share is not counted
MIN_LIT_SHARE = 0.25
# the dark surround of the lens circle (surround_drift)
SURROUND_MARGIN_PX = 16        # beyond the circle: two blocks, its rim's blur and glare kept out
SURROUND_COLUMN_STEP = 8       # a DC offset covers whole blocks: one sample per block
MIN_SURROUND_PX = 12           # sampled surround pixels a block row needs for its median
RIM_WINDOW_PX = 64             # rim_shift looks this far to either side of the lens rim
RIM_STEP_ROWS = 3              # sampled rows (one per block row) a shift must hold for


@dataclass(frozen=True)
class EdgeSteps:
    """The worst block-row edge of a frame."""

    share: float     # of the edge's lit columns, stepped (0 when no edge had enough columns)
    row: int         # the first row (below its edge) stepped more than max_share, else the worst
    # row, -1 when no edge had enough columns


def _edge_rows(height: int) -> np.ndarray:
    """Rows 8k-2 .. 8k+1 around every block-row edge y = 8k inside the image, (edges, 4)."""
    edges = np.arange(1, height // BLOCK_PX) * BLOCK_PX
    edges = edges[edges + 1 < height]
    return edges[:, None] + np.arange(-2, 2)[None]


def _sampled(image: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Return the rows' every COLUMN_STEP-th column (a nearest resize: 3x faster than slicing)."""
    picked = np.take(image, rows.reshape(-1), axis=0)
    width = -(-image.shape[1] // COLUMN_STEP)
    return cv2.resize(picked, (width, picked.shape[0]), interpolation=cv2.INTER_NEAREST)


def edge_valid(valid: np.ndarray) -> np.ndarray:
    """
    Return which sampled columns of each block-row edge lie in the lens circle, (edges, columns).

    valid: the circle at the frame's size. Computed once per rig (block_edge_steps' edge_valid).
    """
    rows = _edge_rows(valid.shape[0])
    sampled = _sampled(np.asarray(valid, np.uint8), rows) > 0
    return sampled.reshape(rows.shape[0], 4, -1).all(axis=1)


def block_edge_steps(bgr: np.ndarray, edge_valid: np.ndarray | None = None, *,
                     max_share: float = 0.35, luma_step: float = 10.0, chroma_step: float = 6.0,
                     dark_level: int = 6) -> EdgeSteps:
    """
    Return the largest share of sharp, isolated steps at a block-row edge, and where.

    edge_valid: edge_valid(the lens circle) at bgr's size (None or another shape: the whole frame).
    """
    rows = _edge_rows(bgr.shape[0])
    if rows.size == 0:
        return EdgeSteps(0.0, -1)
    sampled = _sampled(bgr, rows)
    columns = sampled.shape[1]
    ycc = cv2.cvtColor(sampled, cv2.COLOR_BGR2YCrCb).reshape(rows.shape[0], 4, columns * 3)
    # uint8 throughout (saturating cv2 arithmetic): the per-frame cost is in these few passes
    beside = cv2.max(cv2.absdiff(ycc[:, 0], ycc[:, 1]), cv2.absdiff(ycc[:, 2], ycc[:, 3]))
    excess = cv2.subtract(cv2.absdiff(ycc[:, 1], ycc[:, 2]), beside)
    # planes of (edges, columns): Y, Cr, Cb
    excess = cv2.split(excess.reshape(-1, columns, 3))
    beside = cv2.split(beside.reshape(-1, columns, 3))
    stepped = (excess[0] > beside[0]) & (excess[0] > luma_step)
    for e, b in zip(excess[1:], beside[1:]):
        stepped |= (e > (b >> 1)) & (e > chroma_step)     # 2 e > b
    circle = edge_valid is not None and edge_valid.shape == (rows.shape[0], columns)
    # light on either side inside the lens circle (damage may darken a part to black); without
    # the circle on both sides, so that the lens rim (dark beyond it) is no block edge
    light = (cv2.max if circle else cv2.min)(ycc[:, 1], ycc[:, 2]).reshape(-1, columns, 3)
    lit = cv2.extractChannel(light, 0) > dark_level
    if circle:
        lit &= edge_valid
    stepped &= lit
    # the damage's staircase: this edge's columns from some c on and the next MCU row's before c
    # (the best c for each edge: natural steps on both edges do not add up as a plain union would)
    lower = MCU_ROWS
    before = np.cumsum(stepped, axis=1, dtype=np.int32) - stepped    # stepped columns before c
    gain = np.zeros_like(before)
    gain[:-lower] = before[lower:]
    staircase = stepped.sum(axis=1) + (gain - before).max(axis=1)
    lit[:-lower] |= lit[lower:]
    counts = lit.sum(axis=1)
    enough = counts >= max(1, MIN_LIT_SHARE * lit.shape[1])
    shares = np.where(enough, staircase / np.maximum(counts, 1), 0.0)
    if not enough.any():
        return EdgeSteps(0.0, -1)
    over = np.flatnonzero(shares > max_share)
    if over.size:
        # an edge one MCU row above the damage shares its upper half: the best of the next ones
        first = int(over[0]) + int(np.argmax(shares[over[0]:over[0] + lower + 1]))
    else:
        first = int(np.argmax(shares))
    return EdgeSteps(float(shares.max()), int(rows[first, 2]))


@dataclass(frozen=True)
class SurroundSampler:
    """Where the dark surround of the lens circle is sampled: one row per block row, each side."""

    rows: np.ndarray            # the middle row of each block row sampled, (n,)
    sides: tuple[np.ndarray, np.ndarray]    # left and right half's columns beyond the circle
    counts: tuple[np.ndarray, np.ndarray]   # (n, columns) masks and their (n,) counts


@dataclass(frozen=True)
class SurroundDrift:
    """The largest step of the surround's level down the frame."""

    levels: float    # grey levels, beyond what the surround's own gradient explains (<= 0: none)
    row: int         # about where it steps (-1: not measured)


def surround_sampler(valid: np.ndarray) -> SurroundSampler:
    """
    Return where surround_drift samples the sensor beyond the lens circle `valid`.

    SURROUND_MARGIN_PX beyond the circle (its rim's blur and glare kept out), every
    SURROUND_COLUMN_STEP-th column, in the middle row of each block row that has at least
    MIN_SURROUND_PX such samples in each half of the frame. Computed once per rig.
    """
    valid = np.asarray(valid, np.uint8)
    size = 2 * SURROUND_MARGIN_PX + 1
    beyond = cv2.dilate(valid, np.ones((size, size), np.uint8)) == 0
    rows = np.arange(BLOCK_PX // 2, valid.shape[0], BLOCK_PX)
    mask = beyond[rows, ::SURROUND_COLUMN_STEP]
    left = np.arange(mask.shape[1]) * SURROUND_COLUMN_STEP < valid.shape[1] / 2
    sides = (mask & left, mask & ~left)
    keep = np.logical_and(*(m.sum(axis=1) >= MIN_SURROUND_PX for m in sides))
    sides = (sides[0][keep], sides[1][keep])
    return SurroundSampler(rows[keep], sides, tuple(m.sum(axis=1) for m in sides))


def _median_levels(picked: np.ndarray, mask: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Each row's median of each channel over its masked samples, (n, 3) float32."""
    # the masked samples first, the rest sorted after them: the median at counts // 2
    ordered = np.sort(np.where(mask[..., None], picked, np.uint8(255)), axis=1)
    return np.take_along_axis(ordered, (counts // 2)[:, None, None],
                              axis=1)[:, 0].astype(np.float32)


def surround_drift(bgr: np.ndarray, sampler: SurroundSampler, *,
                   dark_level: int = 16) -> SurroundDrift:
    """
    Return how far the surround's level steps down the frame, alike on both sides.

    A DC difference changed by a flipped bit offsets every later block of its component, and so
    the sensor beyond the lens circle, which sees no light, on both sides of the circle from the
    damaged block row down. A picture leaves it alone; vignetting and glare change it gradually
    and on one side (the real OCamCalib frames: at most 2.25 levels here, 5 on one side). Per
    sampled block row and side the median level of each channel (a burnt-in text overlay is
    outvoted); the step over three block rows (the damage starts anywhere in a 16-row MCU row)
    less three times the median step between neighbouring rows plus 1/4 level (the side's own
    gradient, and the integer medians); the smaller of the two sides' where both step the same
    way. A surround that is not dark in its first rows (a lens that lights it, or damage from the
    first row, whose colour cast covers the whole frame alike) is not measured.
    """
    rows = sampler.rows
    if rows.size < 8 or rows[-1] >= bgr.shape[0]:
        return SurroundDrift(0.0, -1)
    picked = np.take(bgr, rows, axis=0)[:, ::SURROUND_COLUMN_STEP]
    if picked.shape[1] != sampler.sides[0].shape[1]:
        return SurroundDrift(0.0, -1)
    steps = []
    for mask, counts in zip(sampler.sides, sampler.counts):
        levels = _median_levels(picked, mask, counts)
        if (np.median(levels[:4], axis=0) >= dark_level).any():
            return SurroundDrift(0.0, -1)
        gradient = np.median(np.abs(np.diff(levels, axis=0)), axis=0) + 0.25
        steps.append((levels[3:] - levels[:-3], 3 * gradient))
    (left, left_gradient), (right, right_gradient) = steps
    alike = np.where(np.sign(left) == np.sign(right),
                     np.minimum(np.abs(left) - left_gradient, np.abs(right) - right_gradient),
                     -1.0).max(axis=1)
    worst = int(np.argmax(alike))
    return SurroundDrift(float(alike[worst]), int(rows[worst + 1]))


@dataclass(frozen=True)
class RimSampler:
    """Where rim_shift looks for the picture's edge: the lens rim's columns on sampled rows."""

    rows: np.ndarray      # the middle row of each block row whose rims have room beside them
    left: np.ndarray      # the circle's first column on each, (n,)
    right: np.ndarray     # its last column, (n,)


@dataclass(frozen=True)
class RimShift:
    """The largest sideways step of the picture against the lens rim down the frame."""

    px: float    # pixels (0: none measured)
    row: int     # about where it steps (-1: not measured)


def rim_sampler(valid: np.ndarray) -> RimSampler:
    """Return the rims of the lens circle `valid` on the rows rim_shift samples (once per rig)."""
    valid = np.asarray(valid, bool)
    rows = np.arange(BLOCK_PX // 2, valid.shape[0], BLOCK_PX)
    inside = valid[rows]
    width = valid.shape[1]
    has = inside.any(axis=1)
    left = np.where(has, inside.argmax(axis=1), -1)
    right = np.where(has, width - 1 - inside[:, ::-1].argmax(axis=1), -1)
    keep = has & (left >= RIM_WINDOW_PX) & (right + RIM_WINDOW_PX < width) & (
        right - left > 4 * RIM_WINDOW_PX)
    return RimSampler(rows[keep], left[keep], right[keep])


def _first_lit(lit: np.ndarray) -> np.ndarray:
    """Index of each row's first True, NaN where there is none."""
    return np.where(lit.any(axis=1), lit.argmax(axis=1), np.nan)


def rim_shift(bgr: np.ndarray, sampler: RimSampler, *, lit_level: int = 24) -> RimShift:
    """
    Return how far the picture steps sideways against the lens rim down the frame.

    Blocks lost or gained where a flipped bit desynchronised the Huffman decoding shift the rest of
    the picture by whole blocks, and the lens circle with it; a picture cannot move its circle
    (clutter_office frame 5: 16 px from row 80 down, the sensor's dark surround untouched, so no
    other check saw it, and the floor grown from it claimed a sector 9.7 m longer). On each sampled
    row, the lit pixels (brightest channel over lit_level) within RIM_WINDOW_PX of each rim: how
    far beyond the left rim the picture starts and how far inside the right rim it ends. Both the
    same (within 4 px) is a shift of the circle; dark content at the rim moves only one of them,
    or both inward. The step: the shift against the first rows' (a miscalibrated centre is an
    offset on every row, no step), held over RIM_STEP_ROWS sampled rows.
    """
    if sampler.rows.size < 8 or sampler.rows[-1] >= bgr.shape[0]:
        return RimShift(0.0, -1)
    offsets = np.arange(-RIM_WINDOW_PX, RIM_WINDOW_PX)
    rows = sampler.rows[:, None]
    lit_left = bgr[rows, sampler.left[:, None] + offsets].max(axis=2) > lit_level
    lit_right = bgr[rows, sampler.right[:, None] - offsets].max(axis=2) > lit_level
    beyond_left = RIM_WINDOW_PX - _first_lit(lit_left)       # > 0: starts beyond the left rim
    inside_right = _first_lit(lit_right) - RIM_WINDOW_PX     # > 0: ends inside the right rim
    alike = np.flatnonzero(np.abs(beyond_left - inside_right) <= 4)     # NaN compares False
    shift = (beyond_left + inside_right)[alike] / 2
    if shift.size < 4 + RIM_STEP_ROWS:
        return RimShift(0.0, -1)
    # against the first rows' shift (a miscalibrated centre: the same on every row), held over
    # RIM_STEP_ROWS sampled rows in a row (the damage runs on to the end of the frame)
    off = np.abs(shift - np.median(shift[:4]))
    held = np.lib.stride_tricks.sliding_window_view(off, RIM_STEP_ROWS).min(axis=1)
    # where it starts: the first row shifted by a block or more, else the worst
    first = np.flatnonzero(held >= BLOCK_PX)
    at = int(first[0]) if first.size else int(np.argmax(held))
    return RimShift(float(held.max()), int(sampler.rows[alike[at]]))


__all__ = ['BLOCK_PX', 'EdgeSteps', 'RimShift', 'RimSampler', 'SurroundDrift', 'SurroundSampler',
           'block_edge_steps', 'edge_valid', 'rim_sampler', 'rim_shift', 'surround_drift',
           'surround_sampler']

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Whether a fisheye frame is a picture at all.

Cheap checks on the image itself, before any floor is grown.

A black, saturated or grey frame, i.i.d. noise or a JPEG decoded from damaged data has no colour
that tells floor from wall: region growing then covers whatever the seed touches, and the sectors
claim metres that rest on nothing (issue 16, point 1). `ImageCheck.check(bgr)` says why a frame
carries no usable picture (a Failure with Reason.UNUSABLE_IMAGE), None when it does. Figures, on
1280x960 in about 3-4 ms (benchmarks/bench_image_check.py):

- spread: grey levels between the 1st and 99th percentile of a 1/8 copy (area average) inside
  the image circle; a flat frame (black, white, grey, a lens cap with sensor noise) has ~0;
- dead share: black or saturated pixels (every 4th pixel) in the circle;
- neighbour correlation of the 1/8 copy (the lower of across and down): a natural picture's
  neighbouring cells are alike (0.89-0.98 on every bag and real frame, dimmed ones too, as the
  averaging removes sensor noise); i.i.d. noise's are not (~0);
- flat share: pixels equal to their right and lower neighbours (mid-grey, not black or
  saturated): a JPEG whose data breaks off decodes the rest as one flat fill;
- outside lit: the sensor beyond the lens's circle (3 % inside its edge kept out) gets no light;
  decode garbage (a DC drift after a flipped bit) lights it. Some lenses see further than the
  rig's fov_deg and light it always (the real Komatsu corridor frame), so this check applies
  only once `outside_dark_frames` frames of the stream showed it dark (the check's one state);
- block ratio: level steps across 8-pixel block edges relative to steps inside blocks, ~1-2
  for a picture at q90, up to 4.0 at q50 (door9_corners' smooth walls), 4-11 for colour bands
  of a damaged JPEG;
- block-row edge steps (jpeg_garbage): the share of a block-row edge's columns with a sharp step
  that the rows beside it do not have, at the worst edge: at most 0.18 for a picture at full size
  (bags and real frames, JPEG q50-95), 0.29 decoded at 1/2 or 1/4, 0.77 or more for 95 % of the
  JPEGs with 10 flipped bits. It finds garbage from one row down that covers too little of the
  frame for the other figures; such a frame is refused whole (why: jpeg_garbage);
- surround drift (jpeg_garbage): the step of the dark sensor beyond the lens circle down the
  frame, alike on both sides, beyond its own gradient: a flipped DC difference offsets every later
  block, the surround's too; a picture leaves it dark (0 in the bags, at most 2.25 levels in the
  real OCamCalib frames at q50-95 and 1/2, 1/4 size, against 5-47 for the damage it finds);
- rim shift (jpeg_garbage): the picture moving sideways against the lens rim from a row down
  (blocks lost or gained in a desynchronised decoding shift the rest by whole blocks, 16-32 px
  in the bags' damaged JPEGs; good frames 0-0.5 px).
Of 824 10-flip JPEGs changing more than 1 % of the circle 823 are refused (817 with neither of
the last two, 702 with none of the last three); the one left is a colour cast over the whole
circle, whose floor claims no sector more than 1.2 m beyond both the clean frame's and the truth's
(benchmarks/eval_damaged_jpeg_floor.py; before these two checks a damaged frame let through
claimed 9.7 m more).
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.jpeg_garbage import block_edge_steps
from guidance_nodes.jpeg_garbage import edge_valid
from guidance_nodes.jpeg_garbage import rim_sampler
from guidance_nodes.jpeg_garbage import rim_shift
from guidance_nodes.jpeg_garbage import surround_drift
from guidance_nodes.jpeg_garbage import surround_sampler
from guidance_nodes.options import option
import numpy as np

# the 1/8 copy: averaging 64 pixels removes sensor noise, never a picture's structure
REDUCTION = 8
SAMPLE_STEP = 4        # every 4th pixel for the per-pixel shares
LINE_STEP = 8          # every 8th row and column for the block edges
BLOCK_PX = 8           # JPEG's DCT blocks
# of the image's shorter side: flare and a slightly-off calibration near the circle
OUTSIDE_MARGIN = 0.03
# of the image: less than this beyond the circle and the outside check is off
MIN_OUTSIDE_SHARE = 0.02


@dataclass(frozen=True)
class ImageCheckOptions:
    """
    Refuse fisheye frames that carry no usable picture.

    Flat, saturated, noise, decode garbage.
    """

    enabled: bool = option(True,
                           'refuse fisheye frames that carry no picture (expand nothing, say why)')
    min_spread: float = option(
        8.0, 'grey levels between the 1st and 99th percentile of the 1/8 image, at least', low=0.0,
        high=255.0)
    dark_level: int = option(10, 'a pixel whose brightest channel is at most this is black', low=0,
                             high=255)
    saturated_level: int = option(250,
                                  'a pixel whose darkest channel is at least this is saturated',
                                  low=0, high=255)
    max_dead_share: float = option(0.95, 'share of the image circle black or saturated, at most',
                                   low=0.0, high=1.0)
    min_correlation: float = option(
        0.5, "correlation of the 1/8 image's neighbouring cells, at least (noise ~0)", low=-1.0,
        high=1.0)
    max_flat_share: float = option(
        0.3, 'share of the circle in one flat fill (one grey level, flat), at most', low=0.0,
        high=1.0)
    outside_lit_level: int = option(
        24, 'outside the lens circle a pixel whose brightest channel exceeds this is lit', low=0,
        high=255)
    max_outside_lit_share: float = option(
        0.05, 'share of the sensor outside the lens circle lit, at most', low=0.0, high=1.0
    )
    outside_dark_frames: int = option(
        3, 'frames with the outside of the lens circle dark before that is checked '
        '(a lens that sees further lights it always)', low=0, high=1000)
    max_block_ratio: float = option(6.0,
                                    'steps across 8-px block edges / steps inside blocks, at most',
                                    low=1.0, high=100.0)
    max_block_edge_share: float = option(
        0.35, "share of a block-row edge's columns with a sharp step the rows beside it lack, "
        'at most (decode garbage from that row down)', low=0.0, high=1.0)
    max_surround_drift_levels: float = option(
        4.0, 'step of the dark surround of the lens circle down the frame, beyond its own '
        'gradient, at most (grey levels; decode garbage from that row down)', low=0.0,
        high=255.0)
    max_rim_shift_px: float = option(
        6.0, 'sideways step of the picture against the lens rim down the frame, at most (px; '
        'decode garbage shifts it by whole 8-px blocks)', low=0.0, high=10000.0)


@dataclass(frozen=True)
class ImageFigures:
    """What the checks measured on one frame."""

    spread: float
    dead_share: float
    correlation: float
    flat_share: float
    outside_lit_share: float | None     # None: (almost) no sensor outside the circle
    block_ratio: float
    block_edge_share: float     # the worst block-row edge's (jpeg_garbage)
    block_edge_row: int         # where the garbage starts (-1: no edge measured)
    surround_drift: float       # the surround's step, grey levels (jpeg_garbage)
    surround_drift_row: int     # about where it steps (-1: not measured)
    rim_shift_px: float         # the picture's sideways step against the lens rim (jpeg_garbage)
    rim_shift_row: int          # about where it steps (-1: not measured)


class UnusableImage(ValueError):
    """
    The frame is refused by prepare().

    `failure` says why (its code is BAD_IMAGE or UNUSABLE_IMAGE).
    """

    def __init__(self, failure: Failure) -> None:
        super().__init__(failure.message)
        self.failure = failure


def _masks(valid: np.ndarray) -> dict[str, np.ndarray]:
    """Return the circle's masks at each scale the checks use."""
    h, w = valid.shape
    small = (w // REDUCTION, h // REDUCTION)
    reduced = cv2.resize(valid.view(np.uint8), small, interpolation=cv2.INTER_AREA) == 1
    margin = max(1, int(round(OUTSIDE_MARGIN * min(h, w))))
    outside = cv2.erode((~valid).view(np.uint8), np.ones((2 * margin + 1, 2 * margin + 1),
                                                         np.uint8),
                        borderType=cv2.BORDER_REPLICATE).astype(bool)
    s = SAMPLE_STEP
    # (almost) nothing beyond the circle: no outside check
    outside = (
        outside[::s, ::s] if outside.mean() >= MIN_OUTSIDE_SHARE
        else np.zeros_like(valid[::s, ::s]))
    return {'reduced': reduced, 'sampled': valid[::s, ::s], 'flat': valid[:-1:s, :-1:s],
            'lines': (_line_pairs(valid[:, ::LINE_STEP]), _line_pairs(valid[::LINE_STEP].T)),
            'outside': outside, 'edges': edge_valid(valid), 'surround': surround_sampler(valid),
            'rim': rim_sampler(valid)}


class ImageCheck:
    """
    The checks for frames of one size.

    `valid` is the lens's image circle (None: the whole frame).
    """

    def __init__(self, valid: np.ndarray | None = None,
                 options: ImageCheckOptions = ImageCheckOptions()) -> None:
        self.options = options
        self._valid = None if valid is None else np.asarray(valid, bool)
        self._cache: dict[tuple[int, int], dict[str, np.ndarray]] = {}
        self.dark_outside_frames = 0   # frames seen with the outside of the lens circle dark

    def _masks_for(self, shape: tuple[int, int]) -> dict[str, np.ndarray]:
        if shape not in self._cache:
            valid = (
                self._valid if self._valid is not None and self._valid.shape == shape
                else np.ones(shape, bool))
            self._cache[shape] = _masks(valid)
        return self._cache[shape]

    def figures(self, bgr: np.ndarray) -> ImageFigures:
        """Every figure of the checks (uint8 (H, W, 3) BGR, at least 16 x 16 pixels)."""
        masks = self._masks_for(bgr.shape[:2])
        grey = cv2.cvtColor(np.ascontiguousarray(bgr), cv2.COLOR_BGR2GRAY)
        reduced = cv2.resize(grey, masks['reduced'].shape[::-1],
                             interpolation=cv2.INTER_AREA).astype(np.float32)
        o = self.options
        brightest, dead = _brightest_and_dead(bgr, o.dark_level, o.saturated_level)
        outside = masks['outside']
        outside_lit = _share(brightest > o.outside_lit_level, outside) if outside.any() else None
        edges = block_edge_steps(bgr, masks['edges'], max_share=o.max_block_edge_share)
        drift = surround_drift(bgr, masks['surround'])
        shift = rim_shift(bgr, masks['rim'])
        return ImageFigures(spread=_spread(reduced[masks['reduced']]),
                            dead_share=_share(dead, masks['sampled']),
                            correlation=_neighbour_correlation(reduced, masks['reduced']),
                            flat_share=_flat_share(grey, dead, masks['flat']),
                            outside_lit_share=outside_lit,
                            block_ratio=_block_ratio(grey, masks['lines']),
                            block_edge_share=edges.share, block_edge_row=edges.row,
                            surround_drift=drift.levels, surround_drift_row=drift.row,
                            rim_shift_px=shift.px, rim_shift_row=shift.row)

    def check(self, bgr: np.ndarray) -> Failure | None:
        """
        Why bgr carries no usable picture.

        None when it does (or the check is off). A refused frame leaves the check as it was.
        """
        if not self.options.enabled:
            return None
        f, o = self.figures(bgr), self.options
        outside_checked = self.dark_outside_frames >= o.outside_dark_frames
        why = ''
        if f.spread < o.min_spread:
            why = (
                f'flat (grey levels spread over {f.spread:.0f}, a picture has at least'
                f' {o.min_spread:.0f})')
        elif f.dead_share > o.max_dead_share:
            why = f'{100 * f.dead_share:.0f} % of the image circle is black or saturated'
        elif f.correlation < o.min_correlation:
            why = (f'noise (neighbouring cells correlate {f.correlation:.2f}, a picture at least '
                   f'{o.min_correlation:.2f})')
        elif f.flat_share > o.max_flat_share:
            why = (
                f'decode garbage: {100 * f.flat_share:.0f} % of the image circle is one flat fill'
            )
        elif (
                outside_checked and f.outside_lit_share is not None
                and f.outside_lit_share > o.max_outside_lit_share):
            why = (
                f'decode garbage: {100 * f.outside_lit_share:.0f} % of the sensor outside the lens'
                " circle is lit (or the rig's fisheye calibration does not fit this lens)")
        elif f.block_ratio > o.max_block_ratio:
            why = (
                f'decode garbage: steps at 8-pixel block edges {f.block_ratio:.1f} x those inside'
                ' blocks')
        elif f.block_edge_share > o.max_block_edge_share:
            why = (f'decode garbage from row {f.block_edge_row} down:'
                   f' {100 * f.block_edge_share:.0f} % of a block-row edge steps sharply'
                   f' (a picture at most {100 * o.max_block_edge_share:.0f} %)')
        elif f.surround_drift > o.max_surround_drift_levels:
            why = (f'decode garbage from about row {f.surround_drift_row} down: the dark sensor'
                   f' beyond the lens circle steps by {f.surround_drift:.0f} grey levels there'
                   f' (a picture at most {o.max_surround_drift_levels:.0f})')
        elif f.rim_shift_px > o.max_rim_shift_px:
            why = (f'decode garbage from about row {f.rim_shift_row} down: the picture moves'
                   f' {f.rim_shift_px:.0f} px sideways against the lens rim there (blocks lost'
                   ' or gained in decoding; a lens circle cannot move)')
        if why:
            return Failure(Reason.UNUSABLE_IMAGE, f'fisheye image carries no picture: {why}')
        if f.outside_lit_share is not None and f.outside_lit_share <= o.max_outside_lit_share:
            # a picture with the outside dark: this lens keeps it dark
            self.dark_outside_frames += 1
        return None


def _brightest_and_dead(bgr: np.ndarray, dark_level: int,
                        saturated_level: int) -> tuple[np.ndarray, np.ndarray]:
    """
    Every SAMPLE_STEP-th pixel.

    Its brightest channel, and whether it is black (brightest channel dark) or saturated (darkest
    channel saturated).
    """
    # numpy's max over 3 channels: 30x slower
    b, g, r = cv2.split(np.ascontiguousarray(bgr[::SAMPLE_STEP, ::SAMPLE_STEP]))
    brightest = cv2.max(cv2.max(b, g), r)
    return brightest, (brightest <= dark_level) | (cv2.min(cv2.min(b, g), r) >= saturated_level)


def _share(flags: np.ndarray, mask: np.ndarray) -> float:
    """Share of mask's pixels that are flagged (0 for an empty mask)."""
    total = np.count_nonzero(mask)
    return np.count_nonzero(flags & mask) / total if total else 0.0


def _spread(values: np.ndarray) -> float:
    if values.size == 0:
        return 0.0
    low, high = np.percentile(values, (1.0, 99.0))
    return float(high - low)


def _neighbour_correlation(image: np.ndarray, mask: np.ndarray) -> float:
    """Return the lower correlation (Pearson) of horizontally and vertically adjacent cells."""
    pairs = ((image[:, :-1], image[:, 1:], mask[:, :-1] & mask[:, 1:]),
             (image[:-1], image[1:], mask[:-1] & mask[1:]))
    values = []
    for a, b, m in pairs:
        x, y = a[m].astype(np.float64), b[m].astype(np.float64)
        if x.size < 16:
            return 0.0
        x -= x.mean()
        y -= y.mean()
        denominator = np.sqrt((x * x).sum() * (y * y).sum())
        values.append(float((x * y).sum() / denominator) if denominator > 1e-9 else 0.0)
    return min(values)


def _flat_share(grey: np.ndarray, dead: np.ndarray, mask: np.ndarray) -> float:
    """
    Share of the circle's sampled pixels in the largest flat fill.

    Equal to their right and lower neighbours, neither black nor saturated, and of the one grey
    level most such pixels have (a smooth picture JPEG-compressed hard has flat blocks too, but of
    many levels).
    """
    s = SAMPLE_STEP
    centre = grey[:-1:s, :-1:s]
    right = grey[:-1:s, 1::s][:, :centre.shape[1]]
    down = grey[1::s, :-1:s][:centre.shape[0]]
    flat = (centre == right) & (centre == down) & ~dead[:centre.shape[0], :centre.shape[1]] & mask
    total = np.count_nonzero(mask)
    if not total or not flat.any():
        return 0.0
    return int(np.bincount(centre[flat], minlength=256).max()) / total


def _line_pairs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    For sampled lines along axis 0.

    Which neighbour pairs lie in the circle (uint8), whether each step crosses a block edge, and
    how many pairs each step position has.
    """
    inside = (mask[1:] & mask[:-1]).astype(np.uint8)
    edge = (np.arange(inside.shape[0]) % BLOCK_PX) == BLOCK_PX - 1
    return inside, edge, inside.sum(axis=1)


def _block_ratio(grey: np.ndarray, line_pairs: tuple) -> float:
    """
    Return the mean level step across 8-pixel block edges over the mean step inside blocks.

    Sampled lines.
    """
    ratios = []
    for lines, (inside, edge, counts) in zip((grey[:, ::LINE_STEP], grey[::LINE_STEP].T),
                                             line_pairs):
        steps = cv2.absdiff(lines[1:], lines[:-1])
        # per step position, inside the circle
        sums = (steps * inside).sum(axis=1, dtype=np.int64)
        n_edge, n_within = counts[edge].sum(), counts[~edge].sum()
        if n_edge == 0 or n_within == 0:
            continue
        ratios.append((sums[edge].sum() / n_edge) / max(sums[~edge].sum() / n_within, 0.5))
    return float(max(ratios, default=1.0))


__all__ = ['ImageCheck', 'ImageCheckOptions', 'ImageFigures', 'UnusableImage']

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


__all__ = ['BLOCK_PX', 'EdgeSteps', 'block_edge_steps', 'edge_valid']

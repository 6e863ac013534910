# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Vertical lines of the scene: view columns with edge support over the span of a door post.

A door post standing on the floor boundary of a column covers the view rows between its foot's
heights span_low_m and span_high_m (known from the foot's distance); a line is a column whose
horizontal colour gradient is strong over most of that span.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import cv2
from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.floor_boundary import nearest_foot_distance
from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.options import LineOptions
from guidance_nodes.doors.vertical_view import VerticalView
import numpy as np

EDGE_SLACK_COLS = 1        # the edge map is widened by this many columns each side (a slight tilt)
# a line's own columns each side of its peak (the widened edge): not its feet
LINE_HALF_WIDTH_COLS = 1
# a line's sub-column position weighs the plateau and this many columns beside
PEAK_WINDOW_COLS = 2
PEAK_WEIGHT_SHARE = 0.5    # ... by their score above this share of the peak's
SCORE_TIE = 1e-9           # scores this close are equal (plateaus of the peak search)


@dataclass(frozen=True)
class VerticalLine:
    """
    A world-vertical line: its view column, bearing, feet on the floor and edge support.

    The floor boundary just left and just right of the line (in the view) may differ: a jamb
    of a recessed door has the recess wall on one side and the door's bottom on the other, a
    jamb of an open door the wall on one side and floor seen through the opening on the other.
    """

    col: int
    azimuth_rad: float
    distance_m: float       # nearest floor boundary close to the line (the span it was scored on)
    # median boundary distance just left of the line in the view (NaN: none)
    distance_left_m: float
    distance_right_m: float
    score: float            # share of the span's rows with a strong horizontal gradient

    def foot_xy(self, camera_xy: np.ndarray, distance_m: float) -> np.ndarray:
        """Return the line's foot at a given horizontal distance from the camera."""
        return np.asarray(camera_xy) + distance_m * np.array([math.cos(self.azimuth_rad),
                                                              math.sin(self.azimuth_rad)])


def edge_map(view_bgr: np.ndarray, *, gradient_min: float) -> np.ndarray:
    """uint8 (H, W): 1 where the horizontal colour gradient is strong (a vertical edge)."""
    # saturates at 255
    magnitude = cv2.convertScaleAbs(cv2.Sobel(view_bgr, cv2.CV_16S, 1, 0, ksize=3))
    if magnitude.ndim == 3:
        b, g, r = cv2.split(magnitude)
        magnitude = cv2.max(cv2.max(b, g), r)
    _, edges = cv2.threshold(magnitude, float(gradient_min) - 0.5, 1, cv2.THRESH_BINARY)
    return cv2.dilate(edges, np.ones((1, 2 * EDGE_SLACK_COLS + 1), np.uint8))


def column_sums(integral: np.ndarray, row0: np.ndarray, row1: np.ndarray) -> np.ndarray:
    """Sum, per column c, rows row0[c] .. row1[c] - 1 of the image whose cv2.integral is given."""
    cols = np.arange(integral.shape[1] - 1)

    def at(r: np.ndarray) -> np.ndarray:
        return integral[r, cols + 1] - integral[r, cols]   # column c's running sum

    return at(row1) - at(row0)


def vertical_lines(view: VerticalView, view_bgr: np.ndarray, boundary: FloorBoundary, *,
                   options: LineOptions = LineOptions(), spans: tuple | None = None,
                   wall_spans: tuple | None = None) -> tuple[list[VerticalLine], np.ndarray]:
    """
    Find the columns with edge support over the span of a door post.

    The post stands on the floor boundary (or, with wall_spans, on the wall fitted behind it,
    whichever gives the column more support).

    Edges are computed only over the rows some column's span covers.
    """
    w = view_bgr.shape[1]
    candidates = [spans if spans is not None else line_spans(view, boundary, options)]
    if wall_spans is not None:
        candidates.append(wall_spans)
    if not any(c[3].any() for c in candidates):
        return [], np.zeros(w)
    top = min(int(c[1][c[3]].min()) for c in candidates if c[3].any())
    bottom = max(int(c[2][c[3]].max()) for c in candidates if c[3].any())
    integral = _edge_integral(view, view_bgr, top, bottom, options.gradient_min)
    score, distance = np.zeros(w), np.full(w, np.nan)
    for d, r0, r1, ok in candidates:
        support = column_sums(integral, np.clip(r0 - top, 0, bottom - top),
                              np.clip(r1 - top, 0, bottom - top))
        this = np.where(ok, support / np.maximum(r1 - r0, 1), 0.0)
        better = this > score
        score, distance = np.where(better, this, score), np.where(better, d, distance)
    lines = []
    window, half = options.foot_window_px, LINE_HALF_WIDTH_COLS
    for c in _peaks(score, options.min_score, options.min_separation_px):
        left = boundary.distance_m[max(0, c - half - window):max(0, c - half)]
        right = boundary.distance_m[c + half + 1:c + half + 1 + window]
        lines.append(VerticalLine(col=int(c),
                                  azimuth_rad=float(view.azimuth_of_col(_peak_centre(score, c))),
                                  distance_m=float(distance[c]),
                                  distance_left_m=_side_distance(left),
                                  distance_right_m=_side_distance(right), score=float(score[c])))
    return lines, score


def line_spans(view: VerticalView, boundary: FloorBoundary, options: LineOptions = LineOptions(),
               *,
               distance_m: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                              np.ndarray]:
    """
    Per column.

    The foot distance (the nearest boundary foot close by, or distance_m when given), the view rows
    r0 .. r1 - 1 a door post standing there covers, and whether the column can be scored (span long
    enough and seen).
    """
    h = view.spec.height_px
    distance = nearest_foot_distance(boundary,
                                     options.foot_window_px) if distance_m is None else distance_m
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


def edge_rows(view: VerticalView, *spans: tuple) -> tuple[int, int]:
    """
    Return the (first, stop) view rows the line stage reads for these line_spans.

    They include a row more each side for the Sobel.
    """
    ok = [s for s in spans if s[3].any()]
    if not ok:
        return 0, 0
    return (max(min(int(s[1][s[3]].min()) for s in ok) - 1, 0),
            min(max(int(s[2][s[3]].max()) for s in ok) + 1, view.spec.height_px))


def _edge_integral(view: VerticalView, view_bgr: np.ndarray, top: int, bottom: int,
                   gradient_min: float) -> np.ndarray:
    """
    Return cv2.integral of the seen edge map over view rows top .. bottom - 1.

    Exactly as over the whole view: the crop keeps one row more on each side for the 3x3 Sobel.
    """
    h = view_bgr.shape[0]
    lo, hi = max(top - 1, 0), min(bottom + 1, h)
    edges = edge_map(view_bgr[lo:hi], gradient_min=gradient_min)[top - lo:top - lo + bottom - top]
    return cv2.integral(cv2.bitwise_and(edges, view.valid_u8[top:bottom]))


def _peak_centre(score: np.ndarray, col: int) -> float:
    """
    Sub-column position of the line whose score peaks at col (the first column of a plateau).

    The middle of the plateau (the edge map is widened by EDGE_SLACK_COLS each side).
    """
    end = col
    while end + 1 < len(score) and score[end + 1] >= score[col] - SCORE_TIE:
        end += 1
    lo, hi = max(col - PEAK_WINDOW_COLS, 0), min(end + PEAK_WINDOW_COLS + 1, len(score))
    weights = np.maximum(score[lo:hi] - PEAK_WEIGHT_SHARE * score[col], 0.0)
    return float(np.arange(lo, hi) @ weights / weights.sum())


def _side_distance(values: np.ndarray) -> float:
    """
    Return the median of the finite boundary distances beside a line.

    NaN unless the finite ones are the majority.
    """
    finite = values[np.isfinite(values)]
    return float(fast_median(finite)) if len(finite) * 2 > len(values) else float('nan')


def _peaks(score: np.ndarray, min_score: float, separation: int) -> np.ndarray:
    """Columns that are the maximum of their +-separation neighbourhood and above min_score."""
    kernel = np.ones(2 * separation + 1, np.float32)[None, :]
    # compared in the dilation's precision (a float64 peak rounds up)
    score32 = score.astype(np.float32)
    local_max = cv2.dilate(score32[None, :], kernel)[0]
    peak = (score >= min_score) & (score32 >= local_max - SCORE_TIE)
    cols = np.nonzero(peak)[0]
    # Plateaus: keep the first column of each run of equal maxima.
    keep = np.ones(len(cols), bool)
    keep[1:] = np.diff(cols) > separation
    return cols[keep]

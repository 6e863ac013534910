# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The vertical view of a door detection with what it found drawn on it, for people."""
from __future__ import annotations

import math

import cv2
from guidance_nodes.doors.detector import DoorResult
from guidance_nodes.doors.detector import one_line_width
from guidance_nodes.doors.options import OneLineOptions
import numpy as np

BOUNDARY_BGR = (0, 0, 255)      # the floor boundary
LINE_BGR = (255, 0, 255)        # vertical lines
DOOR_BGR = (0, 255, 0)          # verified hypotheses
REFUSED_BGR = (0, 200, 255)     # hypotheses verification refused
ONE_LINE_BGR = (255, 200, 0)    # verified One-line hypotheses
ONE_LINE_OPTIONS = OneLineOptions()
UNKNOWN_HEIGHT_M = 2.0          # drawn height of a hypothesis without a top edge


def draw_view(result: DoorResult) -> np.ndarray:
    """Draw the vertical view with floor boundary (red), lines (magenta), hypotheses and doors."""
    if result.view_bgr is None:
        return np.zeros((10, 10, 3), np.uint8)
    view, out = result.view, result.view_bgr.copy()
    b = result.boundary
    cols = np.nonzero(np.isfinite(b.row))[0]
    out[b.row[cols].astype(int), cols] = BOUNDARY_BGR
    for line in result.lines:
        cv2.line(out, (line.col, 0), (line.col, out.shape[0] - 1), LINE_BGR, 1)
    for h, v in zip(result.checked, result.verifications):
        _quad(out, view, h.foot_a_xy, h.foot_b_xy, v.height_m, DOOR_BGR if v.ok else REFUSED_BGR,
              v.ok)
    for h, v in zip(result.one_line_checked, result.one_line_verifications):
        if v.ok:   # One-line doors: from the jamb as far as their width
            width = one_line_width(h, v, ONE_LINE_OPTIONS)
            _quad(out, view, h.foot_xy, h.foot_xy + width * h.along_xy, v.height_m, ONE_LINE_BGR,
                  True)
    return out


def _quad(out: np.ndarray, view, a: np.ndarray, b: np.ndarray, height_m: float, colour,
          bold: bool) -> None:
    """Return a door's outline on the wall between floor points a and b, height_m tall."""
    height = height_m if math.isfinite(height_m) else UNKNOWN_HEIGHT_M
    corners = [np.append(a, 0.0), np.append(b, 0.0), np.append(b, height), np.append(a, height)]
    pix = view.pixel_of_points(np.array(corners))
    cv2.polylines(out, [np.round(pix).astype(np.int32)], True, colour, 2 if bold else 1)

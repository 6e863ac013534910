"""The vertical view of a door detection with what it found drawn on it, for people."""
from __future__ import annotations

import math

import cv2
import numpy as np

from guidance_nodes.doors.detector import DoorResult

BOUNDARY_BGR = (0, 0, 255)      # the floor boundary
LINE_BGR = (255, 0, 255)        # vertical lines
DOOR_BGR = (0, 255, 0)          # verified hypotheses
REFUSED_BGR = (0, 200, 255)     # hypotheses verification refused
UNKNOWN_HEIGHT_M = 2.0          # drawn height of a hypothesis without a top edge


def draw_view(result: DoorResult) -> np.ndarray:
    """The vertical view with floor boundary (red), lines (magenta), hypotheses and doors."""
    if result.view_bgr is None:
        return np.zeros((10, 10, 3), np.uint8)
    view, out = result.view, result.view_bgr.copy()
    b = result.boundary
    cols = np.nonzero(np.isfinite(b.row))[0]
    out[b.row[cols].astype(int), cols] = BOUNDARY_BGR
    for line in result.lines:
        cv2.line(out, (line.col, 0), (line.col, out.shape[0] - 1), LINE_BGR, 1)
    for h, v in zip(result.checked, result.verifications):
        colour = DOOR_BGR if v.ok else REFUSED_BGR
        height = v.height_m if math.isfinite(v.height_m) else UNKNOWN_HEIGHT_M
        corners = [np.append(h.foot_a_xy, 0.0), np.append(h.foot_b_xy, 0.0),
                   np.append(h.foot_b_xy, height), np.append(h.foot_a_xy, height)]
        pix = view.pixel_of_points(np.array(corners))
        cv2.polylines(out, [np.round(pix).astype(np.int32)], True, colour, 2 if v.ok else 1)
    return out

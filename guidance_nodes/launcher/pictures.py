# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Pictures for a person from a recorded replay.

Overlay frames, a contact sheet, the free-space grid.
"""
from __future__ import annotations

from collections.abc import Sequence
import math

import cv2
import numpy as np

FREE_BGR = (245, 245, 245)
OCCUPIED_BGR = (40, 40, 40)
UNKNOWN_BGR = (150, 150, 150)
SECTOR_BGR = (40, 160, 40)
SECTOR_BOUNDS_DEG = ((-90, -54), (-54, -18), (-18, 18), (18, 54), (54, 90))   # Right .. Left


def pick_evenly(items: Sequence, count: int) -> list:
    """Pick count items spread evenly over the sequence (first and last included)."""
    if len(items) <= count:
        return list(items)
    idx = np.linspace(0, len(items) - 1, count).round().astype(int)
    return [items[i] for i in idx]


def labelled(bgr: np.ndarray, text: str) -> np.ndarray:
    """Return a copy with a readable caption in the top-left corner."""
    out = bgr.copy()
    scale = max(0.5, out.shape[1] / 900)
    thick = max(1, int(round(scale * 2)))
    (w, h), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, thick)
    cv2.rectangle(out, (0, 0), (w + 12, h + base + 12), (0, 0, 0), -1)
    cv2.putText(out, text, (6, h + 6), cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), thick,
                cv2.LINE_AA)
    return out


def contact_sheet(rows: list[tuple[str, list[np.ndarray]]], *, thumb_width: int = 320,
                  columns: int = 4) -> np.ndarray:
    """One row per case: its label, then up to `columns` thumbnails (all BGR, any size)."""
    label_width = 260
    thumb_height = int(round(thumb_width * 3 / 4))
    sheet_rows = []
    for label, images in rows:
        row = np.full((thumb_height, label_width + columns * thumb_width, 3), 255, np.uint8)
        y = 30
        for line in _wrap(label, 18):
            cv2.putText(row, line, (8, y), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (0, 0, 0), 2,
                        cv2.LINE_AA)
            y += 30
        for i, img in enumerate(images[:columns]):
            scale = min(thumb_width / img.shape[1], thumb_height / img.shape[0])
            thumb = cv2.resize(img, (int(img.shape[1] * scale), int(img.shape[0] * scale)),
                               interpolation=cv2.INTER_AREA)
            x0 = label_width + i * thumb_width
            row[:thumb.shape[0], x0:x0 + thumb.shape[1]] = thumb
        sheet_rows.append(row)
    if not sheet_rows:
        return labelled(np.full((120, 640, 3), 255, np.uint8), 'no frames')
    return np.vstack([np.vstack([r, np.full((6, r.shape[1], 3), 200,
                                            np.uint8)]) for r in sheet_rows])


def _wrap(text: str, width: int) -> list[str]:
    """
    Wrap text into lines of at most ~width characters.

    Lines break at spaces and after underscores (case names).
    """
    words, lines, line = text.replace('_', '_ ').split(), [], ''
    for word in words:
        joint = '' if line.endswith('_') else ' '
        if line and len(line) + len(joint) + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f'{line}{joint}{word}' if line else word
    return lines + ([line] if line else [])


def grid_picture(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float], *,
                 sectors_m: Sequence[float] | None = None, pixels_per_m: float = 40.0,
                 ahead_m: float = 16.0, side_m: float = 10.0) -> np.ndarray:
    """
    Draw the occupancy grid from above: forward up, the user's left on the left, 1 m ticks.

    cells (H, W) int8: rows along +y, columns along +x of user_footprint (0 free, 100 occupied,
    -1 unknown). sectors_m (Right..Left) draws each sector's free distance as an arc.
    """
    width_px, height_px = int(2 * side_m * pixels_per_m), int((ahead_m + 1) * pixels_per_m)
    # for each picture pixel, the footprint point under it: x forward (up), y left (left)
    rows, cols = np.mgrid[0:height_px, 0:width_px]
    x = ahead_m - (rows + 0.5) / pixels_per_m
    y = side_m - (cols + 0.5) / pixels_per_m
    c = np.floor((x - origin_xy[0]) / resolution_m).astype(np.int64)
    r = np.floor((y - origin_xy[1]) / resolution_m).astype(np.int64)
    inside = (r >= 0) & (r < cells.shape[0]) & (c >= 0) & (c < cells.shape[1])
    values = np.where(inside, cells[np.clip(r, 0, cells.shape[0] - 1),
                                    np.clip(c, 0, cells.shape[1] - 1)], -1)
    picture = np.empty((height_px, width_px, 3), np.uint8)
    picture[:] = UNKNOWN_BGR
    picture[values == 0] = FREE_BGR
    picture[values >= 50] = OCCUPIED_BGR

    def to_px(px_m: float, py_m: float) -> tuple[int, int]:
        return int(round((side_m - py_m) * pixels_per_m)), int(round((ahead_m - px_m)
                                                                     * pixels_per_m))

    for metre in range(1, int(ahead_m) + 1):   # range rings every metre, labelled every 5
        centre = to_px(0, 0)
        cv2.ellipse(picture, centre, (int(metre * pixels_per_m),) * 2, 0, 180, 360,
                    (200, 170, 120), 1, cv2.LINE_AA)
        if metre % 5 == 0:
            cv2.putText(picture, f'{metre} m', to_px(metre + 0.1, -0.2), cv2.FONT_HERSHEY_SIMPLEX,
                        0.5,
                        (160, 110, 40), 1, cv2.LINE_AA)
    if sectors_m is not None:
        for (lo, hi), dist in zip(SECTOR_BOUNDS_DEG, sectors_m):
            d = min(float(dist), ahead_m) if math.isfinite(dist) else 0.0
            arc = [to_px(d * math.cos(math.radians(a)), d
                         * math.sin(math.radians(a))) for a in np.linspace(lo, hi, 20)]
            pts = np.array([to_px(0, 0), *arc, to_px(0, 0)], np.int32)
            cv2.polylines(picture, [pts], False, SECTOR_BGR, 2, cv2.LINE_AA)
    cv2.circle(picture, to_px(0, 0), 6, (0, 0, 230), -1)
    return picture

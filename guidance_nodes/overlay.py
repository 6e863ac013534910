# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The picture for a person: the fisheye image with floor, horizon, doors, sectors and command.

The picture may be the fisheye at any uniform scale (a JPEG decoded reduced, say at half size):
everything is drawn at the picture's own size, projected with the full-size camera model and
scaled, so a smaller picture costs proportionally less to draw and to publish.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from typing import Sequence

import cv2
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.options import option
from guidance_nodes.sectors import BIN_WORDS
from guidance_nodes.sectors import distance_bin
from guidance_nodes.sectors import NEAR_EXCLUSION_M
from guidance_nodes.sectors import SECTOR_BOUNDS_DEG
from guidance_nodes.sectors import SECTOR_NAMES
from msg_adapters import colour_image_to_bgr
from msg_adapters.compressed import DECODE_FLAGS
import numpy as np

FLOOR_BGR = (60, 200, 60)
HORIZON_BGR = (255, 255, 0)
DOOR_BGR = (255, 0, 255)
# by bin 1..max
BIN_BGR = ((0, 0, 255), (0, 140, 255), (0, 220, 255), (80, 255, 160), (0, 200, 0))


@dataclass(frozen=True)
class OverlayOptions:
    """How the picture is drawn."""

    floor_alpha: float = option(0.35, 'opacity of the floor tint', low=0.0, high=1.0)
    sector_alpha: float = option(0.25, 'opacity of the sector wedges', low=0.0, high=1.0)
    door_width_m: float = option(
        0.9, 'width of the opening drawn for a door whose width is unknown (m)', low=0.1,
        high=5.0)
    door_height_m: float = option(
        2.0, 'height of the opening drawn for a door whose height is unknown (m)', low=0.1,
        high=5.0)
    label_range_m: tuple[float, float] = option((0.8, 4.0),
                                                "where along its wedge a sector's label sits "
                                                '(from, to; m)', low=0.0, high=20.0)


@functools.lru_cache(maxsize=4)
def _solid(shape: tuple[int, ...], bgr: tuple[int, int, int]) -> np.ndarray:
    """Return a read-only image of one colour (cached: built once per size, not per frame)."""
    image = np.empty(shape, np.uint8)
    image[:] = bgr
    image.setflags(write=False)
    return image


def horizon_mask(model: CameraModel, normal_fisheye: np.ndarray) -> np.ndarray:
    """Pixels where the ray crosses ray . n = 0 (parallel to the floor), one pixel thick."""
    rays, valid = model.pixel_rays()
    above = (rays @ np.asarray(normal_fisheye, np.float32)) > 0
    edge = np.zeros(above.shape, dtype=bool)
    # Only between two pixels in view: the rim of the image circle is no horizon.
    edge[:, 1:] |= (above[:, 1:] != above[:, :-1]) & valid[:, 1:] & valid[:, :-1]
    edge[1:, :] |= (above[1:, :] != above[:-1, :]) & valid[1:, :] & valid[:-1, :]
    return edge


def horizon_points(model: CameraModel, normal_fisheye: np.ndarray, *, step_deg: float = 0.5
                   ) -> tuple[np.ndarray, np.ndarray]:
    """
    Pixels (N, 2) and validity of the horizon.

    The rays perpendicular to the floor normal, a great circle, in order around it (what
    horizon_mask marks, as a curve to draw).
    """
    n = np.asarray(normal_fisheye, float)
    n = n / np.linalg.norm(n)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(n, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    phi = np.radians(np.arange(0.0, 360.0 + step_deg / 2, step_deg))
    return model.project(np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)


def project_footprint(points_fp: np.ndarray, T_fisheye_footprint: np.ndarray,
                      model: CameraModel, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """
    Project user_footprint points to pixels (N, 2), and their validity.

    Pixels of a picture `scale` times the fisheye's size.
    """
    uv, valid = model.project(transform_points(T_fisheye_footprint, points_fp))
    return _scaled(uv, scale), valid


def _scaled(uv: np.ndarray, scale: float) -> np.ndarray:
    """Full-size pixel coordinates in a picture scaled by `scale` (pixel centres at integers)."""
    return uv if scale == 1.0 else (uv + 0.5) * scale - 0.5


def _polyline(image: np.ndarray, uv: np.ndarray, valid: np.ndarray, colour, thickness: int,
              line_type: int = cv2.LINE_AA) -> None:
    """Draw the valid runs of a projected polyline (a run breaks where a point leaves the view)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], np.asarray(valid, np.int8), [0]])))
    curves = [np.round(uv[a:b]).astype(np.int32) for a, b in zip(edges[::2], edges[1::2]) if b
              - a >= 2]
    if curves:
        cv2.polylines(image, curves, False, colour, thickness, line_type)


def _wedge_outline(lo_deg: float, hi_deg: float, r_near_m: float, r_far_m: float) -> np.ndarray:
    """Floor points (N, 3) around a wedge: near arc, one edge, far arc back, the other edge."""
    b = np.radians(np.arange(lo_deg, hi_deg + 0.5, 1.0))
    radial = np.linspace(r_near_m, r_far_m, 40)
    near = np.stack([r_near_m * np.cos(b), r_near_m * np.sin(b)], axis=1)
    far = np.stack([r_far_m * np.cos(b), r_far_m * np.sin(b)], axis=1)[::-1]
    edge_hi = np.outer(radial, [np.cos(b[-1]), np.sin(b[-1])])
    edge_lo = np.outer(radial[::-1], [np.cos(b[0]), np.sin(b[0])])
    xy = np.concatenate([near, edge_hi, far, edge_lo])
    return np.column_stack([xy, np.zeros(len(xy))])


def draw_sectors(image: np.ndarray, distances_m: Sequence[float], T_fisheye_footprint: np.ndarray,
                 model: CameraModel, options: OverlayOptions, scale: float = 1.0) -> None:
    """Each sector as a wedge on the floor out to its free distance, coloured by bin, labelled."""
    outlines, labels = [], []
    for (lo, hi), d in zip(SECTOR_BOUNDS_DEG, distances_m):
        outlines.append(_wedge_outline(lo, hi, NEAR_EXCLUSION_M, max(float(d), NEAR_EXCLUSION_M
                                                                     + 0.05)))
        r, b = float(np.clip(d * 0.5, *options.label_range_m)), np.radians((lo + hi) / 2)
        labels.append([r * np.cos(b), r * np.sin(b), 0.0])
    # One projection for every outline and label point (each call has a fixed cost).
    uv_all, valid_all = project_footprint(np.concatenate(outlines + [np.array(labels)]),
                                          T_fisheye_footprint,
                                          model, scale)
    ends = np.cumsum([len(o) for o in outlines])
    polygons = []
    for (uv, valid), d in zip(zip(np.split(uv_all, ends)[:-1], np.split(valid_all, ends)[:-1]),
                              distances_m):
        if valid.sum() >= 3:
            polygons.append((np.round(uv[valid]).astype(np.int32), uv, valid,
                             BIN_BGR[distance_bin(d)]))
    box = _bounding_box([p for p, *_ in polygons], image.shape)
    # blend only where the wedges are (the rest of the picture stays as it is)
    if box is not None:
        x0, y0, x1, y1 = box
        fill = image[y0:y1, x0:x1].copy()
        for points, _uv, _valid, colour in polygons:
            cv2.fillPoly(fill, [points - (x0, y0)], colour, cv2.LINE_AA)
        for _points, uv, valid, colour in polygons:
            _polyline(image, uv, valid, colour, _px(2, scale))
        part = image[y0:y1, x0:x1]
        cv2.addWeighted(fill, options.sector_alpha, part, 1 - options.sector_alpha, 0, dst=part)
    label_uv, label_valid = uv_all[ends[-1]:], valid_all[ends[-1]:]
    for name, d, uv, valid in zip(SECTOR_NAMES, distances_m, label_uv, label_valid):
        if valid:
            _label(image, f'{name} {BIN_WORDS[distance_bin(d)]} ({d:.1f} m)', uv,
                   BIN_BGR[distance_bin(d)],
                   _font(0.6, scale))


def _bounding_box(polygons: list[np.ndarray],
                  shape: tuple[int, ...]) -> tuple[int, int, int, int] | None:
    """
    Return (x0, y0, x1, y1) of the polygons inside the picture (a pixel of slack).

    None when outside.
    """
    if not polygons:
        return None
    points = np.concatenate(polygons)
    x0, y0 = np.maximum(points.min(axis=0) - 1, 0)
    x1, y1 = np.minimum(points.max(axis=0) + 2, (shape[1], shape[0]))
    return (int(x0), int(y0), int(x1), int(y1)) if x1 > x0 and y1 > y0 else None


def _px(width_px: int, scale: float) -> int:
    """Return a line width for a picture scaled by `scale` (never below one pixel)."""
    return max(1, int(round(width_px * scale)))


def _font(font_scale: float, scale: float) -> float:
    """Text size for a scaled picture: smaller, but never below what stays legible."""
    return max(0.4, font_scale * scale)


def _label(image: np.ndarray, text: str, uv: np.ndarray, colour, scale: float) -> None:
    """Text centred on uv over a dark box, readable on any background."""
    thickness = 2 if scale >= 0.5 else 1
    (w, h), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, thickness)
    x, y = int(uv[0] - w / 2), int(uv[1] + h / 2)
    cv2.rectangle(image, (x - 3, y - h - 3), (x + w + 3, y + base + 1), (0, 0, 0), -1)
    cv2.putText(image, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, scale, colour, thickness,
                cv2.LINE_AA)


# A door to draw: its pose in user_footprint (4x4, at floor level, x through the opening), its
# width and height (m; None, NaN or not above 0 when unknown: the options' fixed size is drawn).
DoorBox = tuple[np.ndarray, float | None, float | None]


def _size_m(value: float | None, fallback_m: float) -> float:
    """Return a door's measured size when usable (finite, above 0), else the fallback."""
    return float(value) if value is not None and math.isfinite(value) and value > 0 \
        else fallback_m


def door_outline(width_m: float, height_m: float) -> np.ndarray:
    """Points (N, 3) around an opening standing on the floor at the origin, across y."""
    half = width_m / 2
    corners = np.array([[0, -half, 0], [0, -half, height_m], [0, half, height_m], [0, half, 0],
                        [0, -half, 0]])
    s = np.linspace(0, 1, 25)[:, None]
    return np.concatenate([a + s * (b - a) for a, b in zip(corners[:-1], corners[1:])])


def draw_doors(image: np.ndarray, doors: Sequence[DoorBox], T_fisheye_footprint: np.ndarray,
               model: CameraModel, options: OverlayOptions, scale: float = 1.0) -> None:
    """Each door's opening (its width x height, standing on the floor at its pose), curved."""
    for pose, width_m, height_m in doors:
        outline = door_outline(_size_m(width_m, options.door_width_m),
                               _size_m(height_m, options.door_height_m))
        uv, valid = project_footprint(transform_points(pose, outline), T_fisheye_footprint, model,
                                      scale)
        _polyline(image, uv, valid, DOOR_BGR, _px(3, scale))
        if valid.any():
            _label(image, 'door', uv[valid].mean(axis=0), DOOR_BGR, _font(0.6, scale))


def render_overlay(image_bgr: np.ndarray, model: CameraModel, T_fisheye_depth: np.ndarray, *,
                   floor_mask: np.ndarray | None = None, plane: FloorPlane | None = None,
                   sector_distances_m: Sequence[float] | None = None,
                   doors: Sequence[DoorBox] = (), command: str = '',
                   options: OverlayOptions = OverlayOptions()) -> np.ndarray:
    """
    Draw a new bgr8 image the size of image_bgr.

    Floor tinted, horizon, sectors and doors drawn (when the plane is known), command. image_bgr is
    the fisheye at full size or uniformly scaled; the floor mask may be full size (it is resized to
    the picture).
    """
    image = np.array(image_bgr, dtype=np.uint8, copy=True)
    if image.ndim == 2:
        image = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    h, w = image.shape[:2]
    scale = w / model.width
    if (
            floor_mask is not None and floor_mask.shape != (h, w)
            and _same_aspect(floor_mask.shape, (h, w))):
        floor_mask = cv2.resize(floor_mask, (w, h), interpolation=cv2.INTER_NEAREST)
    if floor_mask is not None and floor_mask.shape == (h, w):
        tinted = cv2.addWeighted(image, 1 - options.floor_alpha,
                                 _solid(image.shape, FLOOR_BGR), options.floor_alpha, 0)
        # cv2.copyTo with a mask: several times faster than boolean indexing on 1280x960.
        cv2.copyTo(tinted, (floor_mask >= 128).view(np.uint8), image)
    if plane is not None and _same_aspect((model.height, model.width), (h, w)):
        T_fisheye_depth = np.asarray(T_fisheye_depth, float)
        T_fisheye_footprint = T_fisheye_depth @ footprint_transform(plane)
        uv, valid = horizon_points(model, T_fisheye_depth[:3, :3] @ plane.normal)
        _polyline(image, _scaled(uv, scale), valid, HORIZON_BGR, _px(3, scale), cv2.LINE_8)
        if sector_distances_m is not None:
            draw_sectors(image, sector_distances_m, T_fisheye_footprint, model, options, scale)
        draw_doors(image, doors, T_fisheye_footprint, model, options, scale)
    elif plane is None:
        _label(image, 'no floor plane', np.array([w / 2, h - 30 * max(scale, 0.5)]), (0, 0, 255),
               _font(0.8, scale))
    if command:
        _label(image, command, np.array([w / 2, 40 * max(scale, 0.5)]), (255, 255, 255),
               _font(1.2, scale))
    return image


def _same_aspect(shape_a: tuple[int, ...], shape_b: tuple[int, ...]) -> bool:
    """Tell whether two (H, W) sizes are the same picture at two scales (within a pixel)."""
    (ha, wa), (hb, wb) = shape_a[:2], shape_b[:2]
    return abs(ha * wb / wa - hb) <= 1.0


def picture_size(width: int, height: int, scale: float) -> tuple[int, int]:
    """(width, height) of the picture for a fisheye of this size at this scale."""
    return max(1, int(round(width * scale))), max(1, int(round(height * scale)))


def decode_reduction(width: int, height: int, size: tuple[int, int]) -> int:
    """
    Return the largest decode reduction (1, 2, 4, 8) that keeps the picture's size.

    The factor a compressed fisheye of width x height can be decoded reduced by without going
    below the picture's size.
    """
    return max(r for r in DECODE_FLAGS if width // r >= size[0] and height // r >= size[1])


def picture_bgr(msg, size: tuple[int, int], reduction: int = 1, *,
                full_size: tuple[int, int] | None = None) -> np.ndarray:
    """
    Return the fisheye image at the picture's (width, height).

    A JPEG or PNG decoded reduced by `reduction`, then resized (area) where it is still another
    size. With full_size (the rig's width, height), an image of another size is refused
    (MessageError) before it is decoded.
    """
    bgr = colour_image_to_bgr(msg, reduction=reduction, expected_size=full_size)
    if (bgr.shape[1], bgr.shape[0]) != size:
        bgr = cv2.resize(bgr, size, interpolation=cv2.INTER_AREA)
    return bgr

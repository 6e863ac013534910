"""The picture for a person: the fisheye image with floor, horizon, doors, sectors and command."""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Sequence

import cv2
import numpy as np

from guidance_nodes.camera_models import CameraModel
from guidance_nodes.floor_frame import FloorPlane, footprint_transform, transform_points
from guidance_nodes.sectors import BIN_WORDS, NEAR_EXCLUSION_M, SECTOR_BOUNDS_DEG, SECTOR_NAMES, distance_bin

FLOOR_BGR = (60, 200, 60)
HORIZON_BGR = (255, 255, 0)
DOOR_BGR = (255, 0, 255)
BIN_BGR = ((0, 0, 255), (0, 140, 255), (0, 220, 255), (80, 255, 160), (0, 200, 0))   # by bin 1..max


@dataclass(frozen=True)
class OverlayOptions:
    floor_alpha: float = 0.35
    sector_alpha: float = 0.25
    door_width_m: float = 0.9      # drawn opening when the pose alone is known
    door_height_m: float = 2.0
    label_range_m: tuple[float, float] = (0.8, 4.0)   # where along the wedge its label sits


@functools.lru_cache(maxsize=4)
def _solid(shape: tuple[int, ...], bgr: tuple[int, int, int]) -> np.ndarray:
    """A read-only image of one colour (cached: built once per size, not per frame)."""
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


def project_footprint(points_fp: np.ndarray, T_fisheye_footprint: np.ndarray,
                      model: CameraModel) -> tuple[np.ndarray, np.ndarray]:
    """Pixels (N, 2) and validity of user_footprint points."""
    return model.project(transform_points(T_fisheye_footprint, points_fp))


def _polyline(image: np.ndarray, uv: np.ndarray, valid: np.ndarray, colour, thickness: int) -> None:
    """Draw the valid runs of a projected polyline (a run breaks where a point leaves the view)."""
    breaks = np.flatnonzero(~valid)
    for run in np.split(np.arange(len(uv)), breaks):
        run = run[valid[run]]
        if len(run) >= 2:
            cv2.polylines(image, [np.round(uv[run]).astype(np.int32)], False, colour, thickness, cv2.LINE_AA)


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
                 model: CameraModel, options: OverlayOptions) -> None:
    """Each sector as a wedge on the floor out to its free distance, coloured by bin, labelled."""
    fill = image.copy()
    for (lo, hi), d in zip(SECTOR_BOUNDS_DEG, distances_m):
        colour = BIN_BGR[distance_bin(d)]
        far = max(float(d), NEAR_EXCLUSION_M + 0.05)
        uv, valid = project_footprint(_wedge_outline(lo, hi, NEAR_EXCLUSION_M, far), T_fisheye_footprint, model)
        if valid.sum() >= 3:
            cv2.fillPoly(fill, [np.round(uv[valid]).astype(np.int32)], colour, cv2.LINE_AA)
            _polyline(image, uv, valid, colour, 2)
    cv2.addWeighted(fill, options.sector_alpha, image, 1 - options.sector_alpha, 0, dst=image)
    for (lo, hi), name, d in zip(SECTOR_BOUNDS_DEG, SECTOR_NAMES, distances_m):
        r = float(np.clip(d * 0.5, *options.label_range_m))
        b = np.radians((lo + hi) / 2)
        uv, valid = project_footprint(np.array([[r * np.cos(b), r * np.sin(b), 0.0]]), T_fisheye_footprint, model)
        if valid[0]:
            _label(image, f'{name} {BIN_WORDS[distance_bin(d)]} ({d:.1f} m)', uv[0], BIN_BGR[distance_bin(d)], 0.6)


def _label(image: np.ndarray, text: str, uv: np.ndarray, colour, scale: float) -> None:
    """Text centred on uv over a dark box, readable on any background."""
    (w, h), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, 2)
    x, y = int(uv[0] - w / 2), int(uv[1] + h / 2)
    cv2.rectangle(image, (x - 3, y - h - 3), (x + w + 3, y + base + 1), (0, 0, 0), -1)
    cv2.putText(image, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, scale, colour, 2, cv2.LINE_AA)


def draw_doors(image: np.ndarray, door_poses_fp: Sequence[np.ndarray], T_fisheye_footprint: np.ndarray,
               model: CameraModel, options: OverlayOptions) -> None:
    """Each door's opening (width x height, standing on the floor at its pose) as a curved box."""
    half, height = options.door_width_m / 2, options.door_height_m
    corners = np.array([[0, -half, 0], [0, -half, height], [0, half, height], [0, half, 0], [0, -half, 0]])
    s = np.linspace(0, 1, 25)[:, None]
    outline = np.concatenate([a + s * (b - a) for a, b in zip(corners[:-1], corners[1:])])
    for pose in door_poses_fp:
        uv, valid = project_footprint(transform_points(pose, outline), T_fisheye_footprint, model)
        _polyline(image, uv, valid, DOOR_BGR, 3)
        if valid.any():
            _label(image, 'door', uv[valid].mean(axis=0), DOOR_BGR, 0.6)


def render_overlay(image_bgr: np.ndarray, model: CameraModel, T_fisheye_depth: np.ndarray, *,
                   floor_mask: np.ndarray | None = None, plane: FloorPlane | None = None,
                   sector_distances_m: Sequence[float] | None = None,
                   door_poses_fp: Sequence[np.ndarray] = (), command: str = '',
                   options: OverlayOptions = OverlayOptions()) -> np.ndarray:
    """A new bgr8 image: floor tinted, horizon, sectors and doors drawn (when the plane is known), command."""
    image = np.array(image_bgr, dtype=np.uint8, copy=True)
    if image.ndim == 2:
        image = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    if floor_mask is not None and floor_mask.shape == image.shape[:2]:
        tinted = cv2.addWeighted(image, 1 - options.floor_alpha,
                                 _solid(image.shape, FLOOR_BGR), options.floor_alpha, 0)
        # cv2.copyTo with a mask: several times faster than boolean indexing on 1280x960.
        cv2.copyTo(tinted, (floor_mask >= 128).view(np.uint8), image)
    if plane is not None and image.shape[:2] == (model.height, model.width):
        T_fisheye_depth = np.asarray(T_fisheye_depth, float)
        T_fisheye_footprint = T_fisheye_depth @ footprint_transform(plane)
        horizon = cv2.dilate(horizon_mask(model, T_fisheye_depth[:3, :3] @ plane.normal).view(np.uint8),
                             np.ones((3, 3), np.uint8))
        cv2.copyTo(_solid(image.shape, HORIZON_BGR), horizon, image)
        if sector_distances_m is not None:
            draw_sectors(image, sector_distances_m, T_fisheye_footprint, model, options)
        draw_doors(image, door_poses_fp, T_fisheye_footprint, model, options)
    elif plane is None:
        _label(image, 'no floor plane', np.array([image.shape[1] / 2, image.shape[0] - 30]), (0, 0, 255), 0.8)
    if command:
        _label(image, command, np.array([image.shape[1] / 2, 40]), (255, 255, 255), 1.2)
    return image

"""Door detection: vertical lines -> Two-line hypotheses -> verification -> doors in user_footprint.

Stages (the paper's "Door detection", made fast):
1. door_lines: the fisheye is resampled into a vertical-preserving view built from the floor
   plane; the expanded floor mask's boundary gives each column's foot on the floor; a vertical
   line is a column with edge support over the span a door post standing there would cover.
2. door_hypotheses: pairs of lines 0.6-1.4 m apart whose feet lie on one straight wall (a
   wardrobe stands out of the wall, a cabinet's edge hides it: rejected there).
3. door_verification: the wall between and beside the jambs, resampled fronto-parallel, must
   hold a region of one colour from the floor to a top edge at a door's height.
One-line hypotheses (one jamb and a region to one side) are not made: they could not be kept
free of false doors. Everything is restrictive on purpose: a false door sends a blind user
into a wall.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import cv2
import numpy as np

from guidance_nodes.geometry.camera_models import CameraModel, fisheye_model
from guidance_nodes.door_hypotheses import DoorHypothesis, HypothesisOptions, two_line_hypotheses
from guidance_nodes.door_lines import (FloorBoundary, LineOptions, VerticalLine, VerticalView,
                                       ViewCache, ViewSpec, edge_rows, floor_boundary, line_spans,
                                       vertical_lines, view_transform)
from guidance_nodes.door_verification import VerifyOptions, Verification, jamb_insets, verify, wall_texture
from guidance_nodes.geometry.floor_frame import FloorPlane, invert_transform
from guidance_nodes.rig import Rig


REDUCTIONS = (1, 2, 4)   # the fisheye image may come reduced by these (JPEG decoded at 1/2 or 1/4)


@dataclass(frozen=True)
class Door:
    """A verified door in user_footprint: centre of the opening at floor level, x through it."""

    centre_xyz: tuple[float, float, float]
    yaw_rad: float
    width_m: float
    height_m: float
    thickness_m: float
    score: float
    kind: str = 'panel'      # 'panel' (a region of one colour) or 'dark' (an open door or a dark panel)

    def pose_matrix(self) -> np.ndarray:
        """4x4 pose in user_footprint (x axis through the door, z up)."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        T = np.eye(4)
        T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        T[:3, 3] = self.centre_xyz
        return T


@dataclass(frozen=True)
class DoorOptions:
    view: ViewSpec = ViewSpec()
    lines: LineOptions = LineOptions()
    hypotheses: HypothesisOptions = HypothesisOptions()
    verify: VerifyOptions = VerifyOptions()
    door_thickness_m: float = 0.12         # reported thickness; the centre sits mid-wall
    nms_distance_m: float = 0.4          # verified doors closer than this: keep the best
    max_hypotheses: int = 60             # verification budget per frame (best line pairs first)


@dataclass
class DoorResult:
    """Doors found in one frame, with what led to them (for scoring, pictures and diagnostics)."""

    doors: list[Door]
    reason: str = ''                                  # why there can be no doors ('' when ran)
    bad_input: bool = False                           # reason is an input that does not fit the rig
    lines: list[VerticalLine] = field(default_factory=list)
    hypotheses: list[DoorHypothesis] = field(default_factory=list)
    checked: list[DoorHypothesis] = field(default_factory=list)        # on-wall, in verification order
    verifications: list[Verification] = field(default_factory=list)   # one per checked hypothesis
    candidates: list[Door] = field(default_factory=list)  # on-wall hypotheses as doors (for Hd)
    view: VerticalView | None = None
    view_bgr: np.ndarray | None = None               # the view's colour, over the rows the lines read
    boundary: FloorBoundary | None = None
    timings_ms: dict = field(default_factory=dict)


def _hypothesis_door(h: DoorHypothesis, T_out_view: np.ndarray, *, height_m: float, thickness_m: float,
                     score: float, kind: str) -> Door:
    """The hypothesis as a Door in the output footprint (centre moved into the wall's middle)."""
    centre = h.centre_xy + h.normal_xy * thickness_m / 2
    p = T_out_view[:3, :3] @ np.array([centre[0], centre[1], 0.0]) + T_out_view[:3, 3]
    n = T_out_view[:3, :3] @ np.array([h.normal_xy[0], h.normal_xy[1], 0.0])
    return Door(centre_xyz=(float(p[0]), float(p[1]), 0.0), yaw_rad=math.atan2(n[1], n[0]),
                width_m=h.width_m, height_m=height_m, thickness_m=thickness_m, score=score, kind=kind)


def suppress_duplicates(doors: list[Door], distance_m: float) -> list[Door]:
    """Keep the best-scoring door of each group whose centres are within distance_m."""
    kept: list[Door] = []
    for door in sorted(doors, key=lambda d: -d.score):
        if all(math.dist(door.centre_xyz, k.centre_xyz) > distance_m for k in kept):
            kept.append(door)
    return kept


class DoorDetector:
    """Door detection for one rig; keeps the vertical view between frames (rebuilt on plane change)."""

    def __init__(self, *, options: DoorOptions = DoorOptions()) -> None:
        self.options = options
        self.cache = ViewCache(spec=options.view)

    def detect(self, bgr: np.ndarray, floor_mask: np.ndarray, plane: FloorPlane | None,
               rig: Rig) -> DoorResult:
        """Doors in user_footprint of `plane` from the fisheye image (full size or reduced by one of
        REDUCTIONS) and the expanded floor mask (full size)."""
        timings: dict[str, float] = {}
        t0 = time.perf_counter()
        model = fisheye_model(rig.fisheye)
        problem = _input_problem(bgr, floor_mask, plane, model)
        if problem:
            return DoorResult(doors=[], reason=problem, bad_input=problem != 'no floor in the expanded mask')
        if bgr.ndim == 2:
            bgr = cv2.cvtColor(bgr, cv2.COLOR_GRAY2BGR)
        T_now = view_transform(plane, rig.T_fisheye_depth)
        if T_now[2, 3] <= 0.05:
            return DoorResult(doors=[], reason=f'camera {T_now[2, 3]:.2f} m above the floor plane')
        view = self.cache.get(model, T_now)
        T_out_view = T_now @ invert_transform(view.T_footprint_fisheye)
        # The floor lies below the horizon: rows above it are never a usable floor boundary.
        horizon_row = max(int(math.floor(float(view.row_of_elevation(0.0)))) - 1, 0)
        floor_view = view.sample(floor_mask, nearest=True, rows=(horizon_row, view.spec.height_px))
        boundary = floor_boundary(view, floor_view, first_row=horizon_row)
        result = DoorResult(doors=[], view=view, boundary=boundary, timings_ms=timings)
        if not np.isfinite(boundary.distance_m).any():
            result.reason = 'no floor boundary in view'
            return result
        spans = line_spans(view, boundary, self.options.lines)
        result.view_bgr = view_bgr = view.sample(bgr, rows=edge_rows(view, spans))
        timings['view'] = _ms(t0)
        t = time.perf_counter()
        result.lines, _score = vertical_lines(view, view_bgr, boundary, options=self.options.lines, spans=spans)
        timings['lines'] = _ms(t)
        t = time.perf_counter()
        result.hypotheses = two_line_hypotheses(view, boundary, result.lines, options=self.options.hypotheses)
        timings['hypotheses'] = _ms(t)
        t = time.perf_counter()
        self._verify_all(result, view, bgr, T_out_view)
        timings['verify'] = _ms(t)
        timings['total'] = _ms(t0)
        return result

    def _verify_all(self, result: DoorResult, view: VerticalView, bgr: np.ndarray,
                    T_out_view: np.ndarray) -> None:
        """Verify the on-wall hypotheses, best line pairs first. One that would stand where a door is
        verified already, or whose line pair failed on the top edge with the other feet (the wall
        above the same columns, a few centimetres nearer or further), is only a candidate."""
        o = self.options
        on_wall = [h for h in result.hypotheses if h.on_wall]
        on_wall.sort(key=lambda h: -(h.first.score + h.second.score))
        verified: list[Door] = []
        failed_at_top: set[tuple[int, int]] = set()
        for h in on_wall[:o.max_hypotheses]:
            door = _hypothesis_door(h, T_out_view, height_m=o.verify.door_height_min_m,
                                    thickness_m=o.door_thickness_m, score=0.0, kind='hypothesis')
            pair = (h.first.col, h.second.col)
            if pair in failed_at_top or any(math.dist(door.centre_xyz, k.centre_xyz) <= o.nms_distance_m
                                            for k in verified):
                result.candidates.append(door)
                continue
            texture = wall_texture(view, bgr, h, options=o.verify)
            v = verify(texture, h.width_m, insets_m=jamb_insets(view, h, o.verify), options=o.verify)
            result.checked.append(h)
            result.verifications.append(v)
            door = replace(door, height_m=v.height_m, score=v.score, kind=v.kind or 'hypothesis')
            result.candidates.append(door)
            if v.ok:
                verified.append(door)
            elif v.at_top_edge:
                failed_at_top.add(pair)
        result.doors = suppress_duplicates(verified, o.nms_distance_m)


def _input_problem(bgr: np.ndarray, floor_mask: np.ndarray, plane: FloorPlane | None,
                   model: CameraModel) -> str:
    """'' when the inputs fit the rig, else what is wrong with them."""
    size = (model.height, model.width)
    if plane is None:
        return 'no floor plane'
    if not np.all(np.isfinite(plane.normal)) or not math.isfinite(plane.offset):
        return 'floor plane is not finite'
    sizes = [(size[0] // r, size[1] // r) for r in REDUCTIONS if size[0] % r == 0 and size[1] % r == 0]
    if bgr is None or bgr.shape[:2] not in sizes or bgr.ndim not in (2, 3) or (bgr.ndim == 3 and bgr.shape[2] != 3):
        shape = None if bgr is None else bgr.shape
        return f'fisheye image has shape {shape}, the rig says {model.width}x{model.height} colour ' \
               f'(or reduced by {", ".join(map(str, REDUCTIONS[1:]))})'
    if floor_mask is None or floor_mask.shape != size:
        shape = None if floor_mask is None else floor_mask.shape
        return f'floor mask has shape {shape}, the rig says {model.width}x{model.height}'
    if bgr.dtype != np.uint8 or floor_mask.dtype != np.uint8:
        return 'fisheye image and floor mask must be 8-bit'
    if not floor_mask.any():
        return 'no floor in the expanded mask'
    return ''


def _ms(t0: float) -> float:
    return (time.perf_counter() - t0) * 1000.0


def detect_doors(bgr: np.ndarray, floor_mask: np.ndarray, plane: FloorPlane | None, rig: Rig, *,
                 options: DoorOptions = DoorOptions()) -> DoorResult:
    """One-shot detection (builds the view each call; use DoorDetector for a stream)."""
    return DoorDetector(options=options).detect(bgr, floor_mask, plane, rig)


def door_options(*, width_min_m: float, width_max_m: float, max_distance_m: float,
                 door_height_min_m: float, door_height_max_m: float, min_wall_contrast: float,
                 line_min_score: float, gradient_min: float, door_thickness_m: float) -> DoorOptions:
    """DoorOptions from the flat parameter names a node exposes (the rest stay at defaults)."""
    d = DoorOptions()
    return replace(
        d, door_thickness_m=door_thickness_m,
        lines=replace(d.lines, min_score=line_min_score, gradient_min=gradient_min),
        hypotheses=replace(d.hypotheses, width_min_m=width_min_m, width_max_m=width_max_m,
                           max_distance_m=max_distance_m),
        verify=replace(d.verify, door_height_min_m=door_height_min_m, door_height_max_m=door_height_max_m,
                       min_wall_contrast=min_wall_contrast))


def draw_view(result: DoorResult) -> np.ndarray:
    """The vertical view with floor boundary (red), lines (magenta), hypotheses and doors, for people."""
    if result.view_bgr is None:
        return np.zeros((10, 10, 3), np.uint8)
    view, out = result.view, result.view_bgr.copy()
    b = result.boundary
    cols = np.nonzero(np.isfinite(b.row))[0]
    out[b.row[cols].astype(int), cols] = (0, 0, 255)
    for line in result.lines:
        cv2.line(out, (line.col, 0), (line.col, out.shape[0] - 1), (255, 0, 255), 1)
    for h, v in zip(result.checked, result.verifications):
        colour = (0, 255, 0) if v.ok else (0, 200, 255)
        height = v.height_m if math.isfinite(v.height_m) else 2.0
        corners = [np.append(h.foot_a_xy, 0.0), np.append(h.foot_b_xy, 0.0),
                   np.append(h.foot_b_xy, height), np.append(h.foot_a_xy, height)]
        pix = view.pixel_of_points(np.array(corners))
        cv2.polylines(out, [np.round(pix).astype(np.int32)], True, colour, 2 if v.ok else 1)
    return out

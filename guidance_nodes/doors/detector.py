"""Door detection for one frame: vertical lines -> Two-line hypotheses -> verification -> doors.

Stages (the paper's "Door detection", made fast), each a module of this package:
1. vertical_view, floor_boundary, lines: the fisheye is resampled into a vertical-preserving view
   built from the floor plane; the expanded floor mask's boundary gives each column's foot on
   the floor; a vertical line is a column with edge support over the span a door post standing
   there would cover.
2. hypotheses, wall_check: pairs of lines 0.6-1.4 m apart whose feet lie on one straight wall (a
   wardrobe stands out of the wall, a cabinet's edge hides it: refused there).
3. texture, verification: the wall between and beside the jambs, resampled fronto-parallel, must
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

from guidance_nodes.doors.floor_boundary import FloorBoundary, floor_boundary
from guidance_nodes.doors.hypotheses import DoorHypothesis, two_line_hypotheses
from guidance_nodes.doors.lines import VerticalLine, edge_rows, line_spans, vertical_lines
from guidance_nodes.doors.options import DoorOptions
from guidance_nodes.doors.texture import wall_texture
from guidance_nodes.doors.verification import Verification, jamb_insets, verify
from guidance_nodes.doors.vertical_view import VerticalView, ViewCache, view_transform
from guidance_nodes.failure import Failure, Reason
from guidance_nodes.geometry.camera_models import CameraModel, fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane, invert_transform
from guidance_nodes.rig import Rig

REDUCTIONS = (1, 2, 4)     # the fisheye image may come reduced by these (JPEG decoded at 1/2 or 1/4)
HORIZON_MARGIN_ROWS = 1    # the floor boundary is looked for from this many rows above the horizon
# Failures that are inputs which do not fit the rig (the node reports them as rejected input).
INPUT_FAILURES = frozenset({Reason.NO_PLANE, Reason.BAD_PLANE, Reason.BAD_IMAGE, Reason.BAD_FLOOR_MASK})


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
    hypothesis: str = 'two-line'   # the hypothesis kind it came from (Table III): 'two-line' or 'one-line'

    def pose_matrix(self) -> np.ndarray:
        """4x4 pose in user_footprint (x axis through the door, z up)."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        T = np.eye(4)
        T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        T[:3, 3] = self.centre_xyz
        return T


@dataclass
class DoorResult:
    """Doors found in one frame, with what led to them (for scoring, pictures and diagnostics)."""

    doors: list[Door]
    failure: Failure | None = None                    # why there can be no doors (None when it ran)
    lines: list[VerticalLine] = field(default_factory=list)
    hypotheses: list[DoorHypothesis] = field(default_factory=list)
    checked: list[DoorHypothesis] = field(default_factory=list)        # on-wall, in verification order
    verifications: list[Verification] = field(default_factory=list)   # one per checked hypothesis
    candidates: list[Door] = field(default_factory=list)  # on-wall hypotheses as doors (for Hd)
    view: VerticalView | None = None
    view_bgr: np.ndarray | None = None               # the view's colour, over the rows the lines read
    boundary: FloorBoundary | None = None
    timings_ms: dict = field(default_factory=dict)

    @property
    def reason(self) -> str:
        """The failure's message ('' when it ran)."""
        return self.failure.message if self.failure else ''

    @property
    def bad_input(self) -> bool:
        """The failure is an input that does not fit the rig."""
        return self.failure is not None and self.failure.code in INPUT_FAILURES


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
        o = self.options
        timings: dict[str, float] = {}
        t0 = time.perf_counter()
        model = fisheye_model(rig.fisheye)
        failure = input_failure(bgr, floor_mask, plane, model)
        if failure is not None:
            return DoorResult(doors=[], failure=failure)
        if bgr.ndim == 2:
            bgr = cv2.cvtColor(bgr, cv2.COLOR_GRAY2BGR)
        T_now = view_transform(plane, rig.T_fisheye_depth)
        if T_now[2, 3] <= o.min_camera_height_m:
            return DoorResult(doors=[], failure=Failure(Reason.CAMERA_HEIGHT,
                                                        f'camera {T_now[2, 3]:.2f} m above the floor plane'))
        view = self.cache.get(model, T_now)
        T_out_view = T_now @ invert_transform(view.T_footprint_fisheye)
        # The floor lies below the horizon: rows above it are never a usable floor boundary.
        horizon_row = max(int(math.floor(float(view.row_of_elevation(0.0)))) - HORIZON_MARGIN_ROWS, 0)
        floor_view = view.sample(floor_mask, nearest=True, rows=(horizon_row, view.spec.height_px))
        boundary = floor_boundary(view, floor_view, options=o.boundary, first_row=horizon_row)
        result = DoorResult(doors=[], view=view, boundary=boundary, timings_ms=timings)
        if not np.isfinite(boundary.distance_m).any():
            result.failure = Failure(Reason.NO_FLOOR_BOUNDARY, 'no floor boundary in view')
            return result
        spans = line_spans(view, boundary, o.lines)
        result.view_bgr = view_bgr = view.sample(bgr, rows=edge_rows(view, spans))
        timings['view'] = _ms(t0)
        t = time.perf_counter()
        result.lines, _score = vertical_lines(view, view_bgr, boundary, options=o.lines, spans=spans)
        timings['lines'] = _ms(t)
        t = time.perf_counter()
        result.hypotheses = two_line_hypotheses(view, boundary, result.lines, options=o.hypotheses)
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


def input_failure(bgr: np.ndarray, floor_mask: np.ndarray, plane: FloorPlane | None,
                  model: CameraModel) -> Failure | None:
    """None when the inputs fit the rig, else what is wrong with them."""
    size = (model.height, model.width)
    if plane is None:
        return Failure(Reason.NO_PLANE, 'no floor plane')
    if not np.all(np.isfinite(plane.normal)) or not math.isfinite(plane.offset):
        return Failure(Reason.BAD_PLANE, 'floor plane is not finite')
    sizes = [(size[0] // r, size[1] // r) for r in REDUCTIONS if size[0] % r == 0 and size[1] % r == 0]
    if bgr is None or bgr.shape[:2] not in sizes or bgr.ndim not in (2, 3) or (bgr.ndim == 3 and bgr.shape[2] != 3):
        shape = None if bgr is None else bgr.shape
        return Failure(Reason.BAD_IMAGE, f'fisheye image has shape {shape}, the rig says {model.width}x'
                       f'{model.height} colour (or reduced by {", ".join(map(str, REDUCTIONS[1:]))})')
    if floor_mask is None or floor_mask.shape != size:
        shape = None if floor_mask is None else floor_mask.shape
        return Failure(Reason.BAD_FLOOR_MASK, f'floor mask has shape {shape}, the rig says {model.width}x{model.height}')
    if bgr.dtype != np.uint8 or floor_mask.dtype != np.uint8:
        return Failure(Reason.BAD_IMAGE, 'fisheye image and floor mask must be 8-bit')
    if not floor_mask.any():
        return Failure(Reason.NO_FLOOR, 'no floor in the expanded mask')
    return None


def _ms(t0: float) -> float:
    return (time.perf_counter() - t0) * 1000.0

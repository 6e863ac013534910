# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door detection for one frame: vertical lines -> Two-line hypotheses -> verification -> doors.

Stages (the paper's "Door detection", made fast), each a module of this package:
1. vertical_view, floor_boundary, lines: the fisheye is resampled into a vertical-preserving view
   built from the floor plane; the expanded floor mask's boundary gives each column's foot on
   the floor; a vertical line is a column with edge support over the span a door post standing
   there would cover.
2. hypotheses, wall_check: pairs of lines 0.6-1.4 m apart whose feet lie on one straight wall (a
   wardrobe stands out of the wall, a cabinet's edge hides it: refused there).
3. texture, verification: the wall between and beside the jambs, resampled fronto-parallel, must
   hold a region of one colour from the floor to a top edge at a door's height.
4. one_line, one_line_verify: every line not explained by a verified door gives One-line
   hypotheses (the door on either side of it along its wall), verified by the region's extent,
   the Two-line checks over what is seen, its cross-ratio height, floor contact and aspect ratio.
Everything is restrictive on purpose: a false door sends a blind user into a wall.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import math
import time

import cv2
from guidance_nodes.doors.floor_boundary import floor_boundary
from guidance_nodes.doors.floor_boundary import FloorBoundary
from guidance_nodes.doors.hypotheses import DoorHypothesis
from guidance_nodes.doors.hypotheses import two_line_hypotheses
from guidance_nodes.doors.lines import edge_rows
from guidance_nodes.doors.lines import line_spans
from guidance_nodes.doors.lines import vertical_lines
from guidance_nodes.doors.lines import VerticalLine
from guidance_nodes.doors.one_line import one_line_hypotheses
from guidance_nodes.doors.one_line import OneLineHypothesis
from guidance_nodes.doors.one_line_verify import OneLineVerification
from guidance_nodes.doors.one_line_verify import verify_one_line
from guidance_nodes.doors.options import DoorOptions
from guidance_nodes.doors.options import OneLineOptions
from guidance_nodes.doors.texture import wall_texture
from guidance_nodes.doors.verification import jamb_insets
from guidance_nodes.doors.verification import Verification
from guidance_nodes.doors.verification import verify
from guidance_nodes.doors.vertical_view import VerticalView
from guidance_nodes.doors.vertical_view import view_transform
from guidance_nodes.doors.vertical_view import ViewCache
from guidance_nodes.doors.wall_foot import colour_rows
from guidance_nodes.doors.wall_foot import wall_foot
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.rig import Rig
import numpy as np

# the kinds of hypothesis (Door.hypothesis, the paper's Table III)
TWO_LINE, ONE_LINE = 'two-line', 'one-line'
# the fisheye image may come reduced by these (JPEG decoded at 1/2 or 1/4)
REDUCTIONS = (1, 2, 4)
JAMB_MATCH_PX = 2          # a line this close to a verified door's jamb column is that jamb
# One-line hypotheses screened (coarse texture) per one verified in full, at most
SCREENED_PER_VERIFIED = 3
# a pair failed on the top edge fails again on wall lines within this depth
TOP_EDGE_DEPTH_M = 0.25
HORIZON_MARGIN_ROWS = 1    # the floor boundary is looked for from this many rows above the horizon
# Failures that are inputs which do not fit the rig (the node reports them as rejected input).
INPUT_FAILURES = frozenset({Reason.NO_PLANE, Reason.BAD_PLANE, Reason.BAD_IMAGE,
                            Reason.BAD_FLOOR_MASK})


@dataclass(frozen=True)
class Door:
    """A verified door in user_footprint: centre of the opening at floor level, x through it."""

    centre_xyz: tuple[float, float, float]
    yaw_rad: float
    width_m: float
    height_m: float
    thickness_m: float
    score: float
    # 'panel' (a region of one colour) or 'dark' (an open door or a dark panel)
    kind: str = 'panel'
    # the hypothesis kind it came from (Table III): TWO_LINE or ONE_LINE
    hypothesis: str = 'two-line'
    # the vertical view's columns it spans (one opening each)
    columns: tuple[float, float] = (0.0, 0.0)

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
    # why there can be no doors (None when it ran)
    failure: Failure | None = None
    lines: list[VerticalLine] = field(default_factory=list)
    hypotheses: list[DoorHypothesis] = field(default_factory=list)
    # on-wall, in verification order
    checked: list[DoorHypothesis] = field(default_factory=list)
    verifications: list[Verification] = field(default_factory=list)   # one per checked hypothesis
    # on-wall hypotheses as doors (for Hd), both kinds
    candidates: list[Door] = field(default_factory=list)
    one_line: list[OneLineHypothesis] = field(default_factory=list)
    one_line_checked: list[OneLineHypothesis] = field(default_factory=list)
    one_line_verifications: list[OneLineVerification] = field(default_factory=list)
    view: VerticalView | None = None
    # the view's colour, over the rows the lines read
    view_bgr: np.ndarray | None = None
    # the wall's foot (wall_foot: refined from the image)
    boundary: FloorBoundary | None = None
    mask_boundary: FloorBoundary | None = None       # where the expanded floor mask ends
    # wall_foot.WallLine: straight walls along the boundary
    walls: tuple = ()
    timings_ms: dict = field(default_factory=dict)

    @property
    def reason(self) -> str:
        """Return the failure's message ('' when it ran)."""
        return self.failure.message if self.failure else ''

    @property
    def bad_input(self) -> bool:
        """Tell whether the failure is an input that does not fit the rig."""
        return self.failure is not None and self.failure.code in INPUT_FAILURES


def _door_at(centre_xy: np.ndarray, normal_xy: np.ndarray, T_out_view: np.ndarray, *,
             width_m: float,
             height_m: float, thickness_m: float, score: float, kind: str, hypothesis: str,
             columns: tuple[float, float]) -> Door:
    """
    Return the door whose opening is centred at centre_xy as a Door in the output footprint.

    centre_xy is the opening's centre at the wall face (view footprint); the Door's centre is moved
    into the wall's middle.
    """
    centre = centre_xy + normal_xy * thickness_m / 2
    p = T_out_view[:3, :3] @ np.array([centre[0], centre[1], 0.0]) + T_out_view[:3, 3]
    n = T_out_view[:3, :3] @ np.array([normal_xy[0], normal_xy[1], 0.0])
    return Door(centre_xyz=(float(p[0]), float(p[1]), 0.0), yaw_rad=math.atan2(n[1], n[0]),
                width_m=width_m,
                height_m=height_m, thickness_m=thickness_m, score=score, kind=kind,
                hypothesis=hypothesis,
                columns=columns)


def _hypothesis_door(h: DoorHypothesis, T_out_view: np.ndarray, *, height_m: float,
                     thickness_m: float,
                     score: float, kind: str) -> Door:
    """Return the Two-line hypothesis as a Door in the output footprint."""
    return _door_at(h.centre_xy, h.normal_xy, T_out_view, width_m=h.width_m, height_m=height_m,
                    thickness_m=thickness_m, score=score, kind=kind, hypothesis=TWO_LINE,
                    columns=(float(h.first.col), float(h.second.col)))


def one_line_width(h: OneLineHypothesis, v: OneLineVerification | None,
                   options: OneLineOptions) -> float:
    """
    Return the door's width, measured or assumed.

    Measured when its far end was seen, else assumed (at least as seen).
    """
    if v is not None and v.measured:
        return v.width_m
    seen = v.width_m if v is not None and math.isfinite(v.width_m) else 0.0
    return max(seen, options.assumed_width_m)


def _one_line_door(h: OneLineHypothesis, v: OneLineVerification | None, T_out_view: np.ndarray,
                   options: DoorOptions, view: VerticalView) -> Door:
    """
    Return the One-line hypothesis as a Door.

    Its centre is half its width along the wall from the jamb.
    """
    width = one_line_width(h, v, options.one_line)
    height = (
        v.height_m if v is not None and math.isfinite(v.height_m)
        else options.verify.door_height_min_m)
    far = view.pixel_of_points(np.append(h.foot_xy + h.along_xy * width, 0.0))[0]
    return _door_at(h.foot_xy + h.along_xy * width / 2, h.normal_xy, T_out_view, width_m=width,
                    height_m=height,
                    thickness_m=options.door_thickness_m, score=v.score if v is not None else 0.0,
                    kind=(v.kind or 'hypothesis') if v is not None else 'hypothesis',
                    hypothesis=ONE_LINE,
                    columns=(float(h.line.col), float(far)))


def column_overlap(a: Door, b: Door) -> float:
    """Share of the narrower door's view columns that the other door spans too."""
    (a0, a1), (b0, b1) = sorted(a.columns), sorted(b.columns)
    shared = min(a1, b1) - max(a0, b0)
    return max(shared, 0.0) / max(min(a1 - a0, b1 - b0), 1.0)


def suppress_duplicates(doors: list[Door], distance_m: float,
                        max_overlap: float = 1.0) -> list[Door]:
    """
    Keep the best-scoring door of each group of doors that are one.

    A group's doors have centres within distance_m or view columns that overlap by more than
    max_overlap (one opening seen on two walls is one door).
    """
    kept: list[Door] = []
    for door in sorted(doors, key=lambda d: -d.score):
        if all(math.dist(door.centre_xyz, k.centre_xyz) > distance_m
               and column_overlap(door, k) <= max_overlap
               for k in kept):
            kept.append(door)
    return kept


class DoorDetector:
    """
    Door detection for one rig.

    Keeps the vertical view between frames (rebuilt on plane change).
    """

    def __init__(self, *, options: DoorOptions = DoorOptions()) -> None:
        self.options = options
        self.cache = ViewCache(spec=options.view)

    def detect(self, bgr: np.ndarray, floor_mask: np.ndarray, plane: FloorPlane | None,
               rig: Rig) -> DoorResult:
        """
        Detect the doors in user_footprint of `plane` from the fisheye image and the floor mask.

        The fisheye image is full size or reduced by one of REDUCTIONS, the expanded floor mask
        full size.
        """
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
            return DoorResult(
                doors=[],
                failure=Failure(
                    Reason.CAMERA_HEIGHT, f'camera {T_now[2, 3]:.2f} m above the floor plane'
                ),
            )
        view = self.cache.get(model, T_now)
        T_out_view = T_now @ invert_transform(view.T_footprint_fisheye)
        # The floor lies below the horizon: rows above it are never a usable floor boundary.
        horizon_row = max(int(math.floor(float(view.row_of_elevation(0.0)))) - HORIZON_MARGIN_ROWS,
                          0)
        floor_view = view.sample(floor_mask, nearest=True, rows=(horizon_row, view.spec.height_px))
        boundary = floor_boundary(view, floor_view, options=o.boundary, first_row=horizon_row)
        result = DoorResult(doors=[], view=view, boundary=boundary, timings_ms=timings)
        if not np.isfinite(boundary.distance_m).any():
            result.failure = Failure(Reason.NO_FLOOR_BOUNDARY, 'no floor boundary in view')
            return result
        # The mask's boundary spans every row the refined one can (its feet are nearer or the
        # same).
        rows = _union(edge_rows(view, line_spans(view, boundary, o.lines)),
                      colour_rows(view, boundary, o.wall_foot))
        view_bgr = view.sample(bgr, rows=rows)
        timings['view'] = _ms(t0)
        t = time.perf_counter()
        foot = wall_foot(view, view_bgr, boundary, options=o.wall_foot,
                         boundary_options=o.boundary)
        result.mask_boundary, result.boundary, result.walls = boundary, foot.boundary, foot.walls
        boundary = foot.boundary
        timings['wall_foot'] = _ms(t)
        t = time.perf_counter()
        spans = line_spans(view, boundary, o.lines)
        wall_spans = line_spans(view, boundary, o.lines,
                                distance_m=foot.wall_distance_m) if foot.walls else None
        view_bgr = _with_rows(view, bgr, view_bgr, rows, edge_rows(view, spans,
                                                                   *([wall_spans] if foot.walls
                                                                     else [])))
        result.view_bgr = view_bgr
        result.lines, _score = vertical_lines(view, view_bgr, boundary, options=o.lines,
                                              spans=spans,
                                              wall_spans=wall_spans)
        timings['lines'] = _ms(t)
        t = time.perf_counter()
        result.hypotheses = two_line_hypotheses(view, boundary, result.lines, options=o.hypotheses,
                                                walls=result.walls)
        timings['hypotheses'] = _ms(t)
        t = time.perf_counter()
        verified = self._verify_all(result, view, bgr, T_out_view)
        timings['verify'] = _ms(t)
        if o.one_line.enabled:
            t = time.perf_counter()
            result.one_line = one_line_hypotheses(view, boundary, result.lines, walls=result.walls,
                                                  options=o.hypotheses, one_line=o.one_line)
            verified += self._verify_one_line(result, view, bgr, T_out_view, verified)
            timings['one_line'] = _ms(t)
        result.doors = suppress_duplicates(verified, o.nms_distance_m, o.max_column_overlap)
        timings['total'] = _ms(t0)
        return result

    def _verify_one_line(self, result: DoorResult, view: VerticalView, bgr: np.ndarray,
                         T_out_view: np.ndarray,
                         verified: list[Door]) -> list[Door]:
        """
        Verify the on-wall One-line hypotheses, best lines first.

        The jambs of verified doors give none, and one that would stand where a door is verified
        already is only a candidate. Returns the doors verified.
        """
        o = self.options
        on_wall = sorted((h for h in result.one_line if h.on_wall), key=lambda h: -h.line.score)
        found: list[Door] = []
        jambs = [c for k in verified for c in k.columns]
        on_wall = [h for h in on_wall if min((abs(h.line.col - c) for c in jambs),
                                             default=np.inf) > JAMB_MATCH_PX]
        full = 0
        for h in on_wall[:SCREENED_PER_VERIFIED * o.one_line.max_hypotheses]:
            if full >= o.one_line.max_hypotheses:
                break
            guess = _one_line_door(h, None, T_out_view, o, view)
            if any(math.dist(guess.centre_xyz, k.centre_xyz) <= o.nms_distance_m
                   or column_overlap(guess, k) > o.max_column_overlap for k in verified + found):
                result.candidates.append(guess)
                continue
            v = verify_one_line(view, bgr, result.boundary, h, verify_options=o.verify,
                                one_line=o.one_line,
                                hypothesis_options=o.hypotheses)
            result.one_line_checked.append(h)
            result.one_line_verifications.append(v)
            full += not v.screened
            door = _one_line_door(h, v, T_out_view, o, view)
            result.candidates.append(door)
            if v.ok:
                found.append(door)
        return found

    def _verify_all(self, result: DoorResult, view: VerticalView, bgr: np.ndarray,
                    T_out_view: np.ndarray) -> list[Door]:
        """
        Verify the on-wall hypotheses, best line pairs first.

        One that would stand where a door is verified already, or whose line pair failed on the top
        edge with the other feet (the wall above the same columns, a few centimetres nearer or
        further), is only a candidate.
        """
        o = self.options
        on_wall = [h for h in result.hypotheses if h.on_wall]
        on_wall.sort(key=lambda h: -(h.first.score + h.second.score))
        verified: list[Door] = []
        failed_at_top: set[tuple[int, int, int]] = set()
        for h in on_wall[:o.max_hypotheses]:
            door = _hypothesis_door(h, T_out_view, height_m=o.verify.door_height_min_m,
                                    thickness_m=o.door_thickness_m, score=0.0, kind='hypothesis')
            # the same columns on a wall line a few centimetres nearer or further: the same top
            # edge
            depth = int(round(float(np.hypot(*(h.centre_xy - view.camera_xy))) / TOP_EDGE_DEPTH_M))
            pair = (h.first.col, h.second.col, depth)
            if pair in failed_at_top or any(math.dist(door.centre_xyz,
                                                      k.centre_xyz) <= o.nms_distance_m
                                            for k in verified):
                result.candidates.append(door)
                continue
            texture = wall_texture(view, bgr, h, options=o.verify)
            v = verify(texture, h.width_m, insets_m=jamb_insets(view, h, o.verify),
                       options=o.verify)
            result.checked.append(h)
            result.verifications.append(v)
            door = replace(door, height_m=v.height_m, score=v.score, kind=v.kind or 'hypothesis')
            result.candidates.append(door)
            if v.ok:
                verified.append(door)
            elif v.at_top_edge:
                failed_at_top.add(pair)
        return verified


def _union(a: tuple[int, int], b: tuple[int, int]) -> tuple[int, int]:
    """
    Return the smallest (first, stop) row range holding both.

    An empty one counts for nothing.
    """
    ranges = [r for r in (a, b) if r[1] > r[0]]
    return (min(r[0] for r in ranges), max(r[1] for r in ranges)) if ranges else (0, 0)


def _with_rows(view: VerticalView, bgr: np.ndarray, view_bgr: np.ndarray, have: tuple[int, int],
               need: tuple[int, int]) -> np.ndarray:
    """view_bgr (sampled over rows `have`) with the rows of `need` it lacks sampled too."""
    first, stop = _union(have, need)
    if (first, stop) == tuple(have) or need[1] <= need[0]:
        return view_bgr
    out = view.sample(bgr, rows=(first, stop))
    return out


def input_failure(bgr: np.ndarray, floor_mask: np.ndarray, plane: FloorPlane | None,
                  model: CameraModel) -> Failure | None:
    """None when the inputs fit the rig, else what is wrong with them."""
    size = (model.height, model.width)
    if plane is None:
        return Failure(Reason.NO_PLANE, 'no floor plane')
    if not np.all(np.isfinite(plane.normal)) or not math.isfinite(plane.offset):
        return Failure(Reason.BAD_PLANE, 'floor plane is not finite')
    sizes = [(size[0] // r, size[1] // r) for r in REDUCTIONS if size[0] % r == 0
             and size[1] % r == 0]
    if (
        bgr is None or bgr.shape[:2] not in sizes or bgr.ndim not in (2, 3)
        or (bgr.ndim == 3 and bgr.shape[2] != 3)
    ):
        shape = None if bgr is None else bgr.shape
        return Failure(
            Reason.BAD_IMAGE, f'fisheye image has shape {shape}, the rig says {model.width}x'
            f'{model.height} colour (or reduced by {", ".join(map(str, REDUCTIONS[1:]))})')
    if floor_mask is None or floor_mask.shape != size:
        shape = None if floor_mask is None else floor_mask.shape
        return Failure(Reason.BAD_FLOOR_MASK,
                       f'floor mask has shape {shape}, the rig says {model.width}x{model.height}')
    if bgr.dtype != np.uint8 or floor_mask.dtype != np.uint8:
        return Failure(Reason.BAD_IMAGE, 'fisheye image and floor mask must be 8-bit')
    if not floor_mask.any():
        return Failure(Reason.NO_FLOOR, 'no floor in the expanded mask')
    return None


def _ms(t0: float) -> float:
    return (time.perf_counter() - t0) * 1000.0

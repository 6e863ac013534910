# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door scores against ground truth (INTERFACE.md "Measures", the paper's Table III).

A detection is true when its centre is within 0.3 m of a true door's centre and its yaw within
20 deg; otherwise it is a false door. Yaw is compared as the axis through the door (modulo
180 deg): both senses of the x axis point through the same opening.
Hd = doors in hypotheses / doors in view, Dd = verified doors / doors in hypotheses, and false
doors per frame. Poses are 4x4 matrices in user_footprint (x through the door).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import Any, Iterable, Sequence

from guidance_nodes.bag_reading import messages
from guidance_nodes.topics import TRUTH_DOORS
from msg_adapters import pose_to_matrix
from msg_adapters import stamp_to_ns
import numpy as np

MAX_CENTRE_DISTANCE_M = 0.3
MAX_YAW_DIFFERENCE_DEG = 20.0
_CUBE = 1          # visualization_msgs/Marker.CUBE
_DELETE_ALL = 3    # visualization_msgs/Marker.DELETEALL


def _yaw(T: np.ndarray) -> float:
    return math.atan2(T[1, 0], T[0, 0])


def axis_difference_deg(yaw_a_rad: float, yaw_b_rad: float) -> float:
    """Angle between two door axes, in [0, 90] deg (the sense of the axis does not matter)."""
    d = math.degrees(yaw_a_rad - yaw_b_rad) % 180.0
    return min(d, 180.0 - d)


def is_match(detection: np.ndarray, truth: np.ndarray, *,
             max_distance_m: float = MAX_CENTRE_DISTANCE_M,
             max_yaw_deg: float = MAX_YAW_DIFFERENCE_DEG) -> bool:
    """Tell whether a detected door pose (4x4) counts as the true door pose (4x4)."""
    distance = math.hypot(detection[0, 3] - truth[0, 3], detection[1, 3] - truth[1, 3])
    return distance <= max_distance_m and axis_difference_deg(_yaw(detection),
                                                              _yaw(truth)) <= max_yaw_deg


def match_table(detections: Sequence[np.ndarray], truths: Sequence[np.ndarray],
                **limits: float) -> np.ndarray:
    """(len(detections), len(truths)) bool: which detection counts as which true door."""
    table = np.zeros((len(detections), len(truths)), bool)
    for i, d in enumerate(detections):
        for j, t in enumerate(truths):
            table[i, j] = is_match(np.asarray(d), np.asarray(t), **limits)
    return table


@dataclass(frozen=True)
class FrameDoorScore:
    """Counts of one frame."""

    in_view: int           # true doors in view (the frame's ground truth)
    in_hypotheses: int     # true doors matched by at least one hypothesis
    verified: int          # true doors in hypotheses also matched by a verified detection
    detections: int
    false_doors: int       # detections matching no true door


def score_frame(truths: Sequence[np.ndarray], hypotheses: Sequence[np.ndarray],
                detections: Sequence[np.ndarray], **limits: float) -> FrameDoorScore:
    """Score one frame's hypotheses and verified detections against its true doors (4x4 poses)."""
    hyp = match_table(hypotheses, truths, **limits)
    det = match_table(detections, truths, **limits)
    in_hyp = hyp.any(axis=0) if len(hypotheses) else np.zeros(len(truths), bool)
    found = det.any(axis=0) if len(detections) else np.zeros(len(truths), bool)
    false_doors = int((~det.any(axis=1)).sum()) if len(truths) else len(detections)
    return FrameDoorScore(in_view=len(truths), in_hypotheses=int(in_hyp.sum()),
                          verified=int((in_hyp & found).sum()), detections=len(detections),
                          false_doors=false_doors)


@dataclass(frozen=True)
class DoorScore:
    """Totals over frames, with the paper's ratios (NaN where the denominator is 0)."""

    frames: int
    in_view: int
    in_hypotheses: int
    verified: int
    detections: int
    false_doors: int

    @property
    def hd(self) -> float:
        return self.in_hypotheses / self.in_view if self.in_view else float('nan')

    @property
    def dd(self) -> float:
        return self.verified / self.in_hypotheses if self.in_hypotheses else float('nan')

    @property
    def false_per_frame(self) -> float:
        return self.false_doors / self.frames if self.frames else float('nan')


def total(scores: Iterable[FrameDoorScore]) -> DoorScore:
    scores = list(scores)
    return DoorScore(frames=len(scores), in_view=sum(s.in_view for s in scores),
                     in_hypotheses=sum(s.in_hypotheses for s in scores),
                     verified=sum(s.verified for s in scores),
                     detections=sum(s.detections for s in scores),
                     false_doors=sum(s.false_doors for s in scores))


def pool(scores: Iterable[DoorScore]) -> DoorScore:
    """Totals of several cases' totals."""
    scores = list(scores)
    return DoorScore(frames=sum(s.frames for s in scores), in_view=sum(s.in_view for s in scores),
                     in_hypotheses=sum(s.in_hypotheses for s in scores),
                     verified=sum(s.verified for s in scores),
                     detections=sum(s.detections for s in scores),
                     false_doors=sum(s.false_doors for s in scores))


def marker_poses(msg: Any) -> list[np.ndarray]:
    """4x4 poses of the CUBE markers of a MarkerArray (rclpy or rosbags), after any DELETEALL."""
    poses: list[np.ndarray] = []
    for marker in msg.markers:
        if marker.action == _DELETE_ALL:
            poses = []
        elif marker.type == _CUBE and marker.action == 0:
            poses.append(pose_to_matrix(marker.pose))
    return poses


def marker_stamp_ns(msg: Any) -> int | None:
    """Find the one stamp of a MarkerArray's markers; None when it has none (empty) or several."""
    stamps = {stamp_to_ns(m.header.stamp) for m in msg.markers}
    return stamps.pop() if len(stamps) == 1 else None


def read_truth_doors(bag: str | Path) -> dict[int, list[np.ndarray]]:
    """stamp_ns -> true door poses (4x4, user_footprint) of every /ground_truth/doors message."""
    doors: dict[int, list[np.ndarray]] = {}
    for message in messages(bag, (TRUTH_DOORS,)):
        stamp = marker_stamp_ns(message.msg)
        # empty: the bag's time
        doors[message.stamp_ns if stamp is None else stamp] = marker_poses(message.msg)
    return doors


# ---------------------------------------------------------------- confirmation delay

# a true door moves at most this between two captures it is in view in
TRUTH_STEP_M = 1.2
# ... and is the same door when out of view for fewer captures than this
TRUTH_GAP_CAPTURES = 3


@dataclass(frozen=True)
class DoorDelay:
    """
    One true door over a case.

    When it was first in view and first found (a detection matched it).
    """

    first_in_view: int               # capture index (of the case's captures, in stamp order)
    first_found: int | None          # None: never found
    in_view: int                     # captures it was in view in
    first_in_view_ns: int
    first_found_ns: int | None

    @property
    def captures(self) -> int | None:
        """
        Count the captures from first in view to first found.

        0: found in the first capture it was in view.
        """
        return None if self.first_found is None else self.first_found - self.first_in_view

    @property
    def seconds(self) -> float | None:
        return None if self.first_found_ns is None else (self.first_found_ns
                                                         - self.first_in_view_ns) / 1e9


def true_door_tracks(truth: Sequence[Sequence[np.ndarray]]) -> list[list[tuple[int, int]]]:
    """
    Follow the true doors of consecutive captures as the wearer walks.

    Per door, its (capture index, index in that capture's truth) in order. The truth has no
    identities; a door continues the nearest door of a recent capture within TRUTH_STEP_M (and 20
    deg of axis).
    """
    tracks: list[list[tuple[int, int]]] = []
    for k, poses in enumerate(truth):
        open_tracks = [t for t in tracks if k - t[-1][0] < TRUTH_GAP_CAPTURES]
        pairs = sorted(
            (math.hypot(*(p[:2, 3] - truth[t[-1][0]][t[-1][1]][:2, 3])), id(t), j, t)
            for t in open_tracks for j, p in enumerate(poses)
            if axis_difference_deg(_yaw(p), _yaw(truth[t[-1][0]][t[-1][1]]))
            <= MAX_YAW_DIFFERENCE_DEG)
        used_tracks, used_doors = set(), set()
        for distance, key, j, track in pairs:
            if distance <= TRUTH_STEP_M and key not in used_tracks and j not in used_doors:
                used_tracks.add(key)
                used_doors.add(j)
                track.append((k, j))
        tracks += [[(k, j)] for j in range(len(poses)) if j not in used_doors]
    return tracks


def confirmation_delays(stamps: Sequence[int], truth: Sequence[Sequence[np.ndarray]],
                        detections: Sequence[Sequence[np.ndarray]]) -> list[DoorDelay]:
    """
    Count, per true door of a case, the captures from its first in view to its first found.

    The case's captures are in stamp order: their stamps, true and detected poses.
    """
    delays = []
    for track in true_door_tracks(truth):
        found = [k for k, j in track if any(is_match(d, truth[k][j]) for d in detections[k])]
        first = track[0][0]
        delays.append(DoorDelay(first, found[0] if found else None, len(track), int(stamps[first]),
                                int(stamps[found[0]]) if found else None))
    return delays

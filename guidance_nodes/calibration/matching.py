# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Which fisheye line is which depth line: predicted through the current extrinsics, gated.

A depth line (p, v) seen from the fisheye through (R, t) lies in the plane of normal
(R p + t) x (R v); its seen part spans the arc between the rays to its two ends. A great circle of
the fisheye image is a candidate for it when the two planes are within a gate angle and the arcs
overlap along the circle. The gate starts wide (the rig may be several degrees off) and every
candidate that passes goes to the solver, grouped by depth line: RANSAC keeps at most one per line.
With the solver's answer the lines are matched again, with a narrow gate.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.calibration.correspondences import expected_residual_sigmas
from guidance_nodes.calibration.correspondences import LineCorrespondences
from guidance_nodes.calibration.depth_lines import DepthLine
from guidance_nodes.calibration.fisheye_lines import GreatCircle
from guidance_nodes.options import option
import numpy as np


@dataclass(frozen=True)
class MatchOptions:
    """The gate between a depth line's predicted plane and a fisheye great circle."""

    gate_deg: float = option(10.0, 'angle between the predicted and the seen plane, at most',
                             low=0.1, high=45.0)
    min_overlap: float = option(
        0.3, 'share of the shorter arc the two arcs have in common (the predicted '
        'one widened by the gate), at least', low=0.0, high=1.0)


@dataclass(frozen=True)
class CaptureLines:
    """The lines of one capture: depth lines (depth frame) and great circles (fisheye)."""

    stamp_ns: int
    depth: list[DepthLine]
    circles: list[GreatCircle]


@dataclass(frozen=True)
class Matches:
    """Candidate correspondences and where each came from."""

    correspondences: LineCorrespondences
    capture: np.ndarray       # (N,) index of the capture
    depth_index: np.ndarray   # (N,) index of the depth line in its capture
    circle_index: np.ndarray  # (N,) index of the great circle in its capture


def predicted_planes(lines: list[DepthLine], R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(D, 3) unit normals of the planes through the fisheye centre and each depth line."""
    p = np.array([ln.point for ln in lines]) @ R.T + t
    v = np.array([ln.direction for ln in lines]) @ R.T
    n = np.cross(p, v)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def _arc(normal: np.ndarray, e1: np.ndarray, rays: np.ndarray) -> np.ndarray:
    """Angles of rays (projected into the plane of `normal`) from e1, in the plane's own sense."""
    e2 = np.cross(normal, e1)
    return np.arctan2(rays @ e2, rays @ e1)


def _overlap(circle: GreatCircle, ends: np.ndarray, margin_rad: float) -> float:
    """
    Return the share of the shorter of the two arcs that they have in common.

    The predicted arc is widened for it.
    """
    n = circle.normal
    a, b = circle.ends
    e1 = a - (a @ n) * n
    e1 /= np.linalg.norm(e1)
    seen = sorted(_arc(n, e1, np.stack([a, b])))
    pred = sorted(_arc(n, e1, ends))
    if pred[1] - pred[0] > math.pi:   # the predicted arc wraps round the seam at -pi
        return 0.0
    lo, hi = max(seen[0], pred[0] - margin_rad), min(seen[1], pred[1] + margin_rad)
    shorter = max(min(seen[1] - seen[0], pred[1] - pred[0]), 1e-9)
    return max(0.0, hi - lo) / shorter


def match_capture(lines: CaptureLines, R: np.ndarray, t: np.ndarray,
                  options: MatchOptions) -> list[tuple[int, int]]:
    """(depth line, circle) index pairs of one capture that pass the gate."""
    if not lines.depth or not lines.circles:
        return []
    planes = predicted_planes(lines.depth, R, t)
    normals = np.array([c.normal for c in lines.circles])
    close = np.abs(planes @ normals.T) >= math.cos(math.radians(options.gate_deg))
    margin = math.radians(options.gate_deg)
    pairs = []
    for i, j in zip(*np.nonzero(close)):
        ends = lines.depth[i].ends @ R.T + t
        ends /= np.linalg.norm(ends, axis=1, keepdims=True)
        if _overlap(lines.circles[j], ends, margin) >= options.min_overlap:
            pairs.append((int(i), int(j)))
    return pairs


def match_lines(captures: list[CaptureLines], R: np.ndarray, t: np.ndarray,
                options: MatchOptions = MatchOptions()) -> Matches:
    """Every gated candidate of every capture; a group per depth line (capture, line)."""
    rows: list[tuple[int, int, int]] = []
    for k, capture in enumerate(captures):
        rows.extend((k, i, j) for i, j in match_capture(capture, R, t, options))
    if not rows:
        empty = np.zeros((0, 3))
        return Matches(LineCorrespondences(empty, empty, empty, np.zeros(0, np.int64)),
                       *(np.zeros(0, np.int64) for _ in range(3)))
    cap, di, ci = (np.array(col, np.int64) for col in zip(*rows))
    points = np.array([captures[k].depth[i].point for k, i in zip(cap, di)])
    directions = np.array([captures[k].depth[i].direction for k, i in zip(cap, di)])
    normals = np.array([captures[k].circles[j].normal for k, j in zip(cap, ci)])
    offsets = np.cumsum([0] + [len(c.depth) for c in captures])
    groups = offsets[cap] + di
    s_rot, s_t = residual_sigmas([captures[k].depth[i] for k, i in zip(cap, di)],
                                 [captures[k].circles[j] for k, j in zip(cap, ci)], R, t)
    return Matches(LineCorrespondences.of(points, directions, normals, groups, s_rot, s_t), cap,
                   di, ci)


def residual_sigmas(lines: list[DepthLine], circles: list[GreatCircle], R: np.ndarray,
                    t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the expected spread (rad) of each pair's eq. (1) and eq. (2) residuals.

    It comes from both lines' uncertainty.
    """
    return expected_residual_sigmas(np.array([ln.point for ln in lines]),
                                    np.array([ln.direction for ln in lines]),
                                    np.array([c.covariance for c in circles]),
                                    np.array([ln.position_sigma_m for ln in lines]),
                                    np.array([ln.direction_sigma_rad for ln in lines]), R, t)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Matching depth lines to fisheye great circles through the current extrinsics."""
from __future__ import annotations

from calibration_fixtures import default_rig
from calibration_fixtures import TRUE_R
from calibration_fixtures import TRUE_T
from guidance_nodes.calibration.depth_lines import DepthLine
from guidance_nodes.calibration.fisheye_lines import arc_angles
from guidance_nodes.calibration.fisheye_lines import GreatCircle
from guidance_nodes.calibration.matching import CaptureLines
from guidance_nodes.calibration.matching import match_lines
from guidance_nodes.calibration.matching import MatchOptions
from guidance_nodes.calibration.matching import predicted_planes
from guidance_nodes.calibration.synthetic import seen_normals
from guidance_nodes.calibration.synthetic import start_off
from guidance_nodes.geometry.camera_models import fisheye_model
import numpy as np


def _line(point, direction, length_m: float = 0.6) -> DepthLine:
    d = np.asarray(direction, float)
    return DepthLine(np.asarray(point, float), d / np.linalg.norm(d), length_m, 'planes', 0.001,
                     0.001)


def _circle_of(line: DepthLine, R: np.ndarray, t: np.ndarray, model, rng) -> GreatCircle:
    normals, covariances = seen_normals(line.point[None], line.direction[None], R, t, model, rng,
                                        noise_px=0.3, length_m=line.length_m)
    ends = line.ends @ R.T + t
    s = np.linspace(0, 1, 40)[:, None]
    rays = (ends[0] * (1 - s) + ends[1] * s)
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    return GreatCircle(normals[0], np.zeros((40, 2)), rays, 0.3,
                       float(np.degrees(np.ptp(arc_angles(normals[0], rays)))),
                       covariances[0])


def _capture(rng):
    model = fisheye_model(default_rig().fisheye)
    # two parallel, 15 cm apart
    lines = [_line([0.0, 0.3, 1.5], [1, 0, 0]), _line([0.0, 0.45, 1.5], [1, 0, 0]),
             _line([-0.5, 0.0, 2.0], [0, 1, 0.2]), _line([0.6, -0.2, 1.8], [0.3, 0.3, 1.0])]
    circles = [_circle_of(ln, TRUE_R, TRUE_T, model, rng) for ln in lines]
    # seen, no depth line
    far_away = _circle_of(_line([0.0, -2.0, 1.0], [0, 0, 1]), TRUE_R, TRUE_T, model, rng)
    return CaptureLines(0, lines, circles + [far_away])


def test_a_line_matches_its_circle_through_the_true_extrinsics_only_that_one():
    capture = _capture(np.random.default_rng(0))
    matches = match_lines([capture], TRUE_R, TRUE_T, MatchOptions(gate_deg=1.0))
    pairs = sorted(zip(matches.depth_index.tolist(), matches.circle_index.tolist()))
    assert pairs == [(0, 0), (1, 1), (2, 2), (3, 3)]
    c = matches.correspondences
    assert (c.rotation_sigma > 0).all() and (c.translation_sigma > 0).all()
    assert len(np.unique(c.groups)) == 4


def test_a_wide_gate_keeps_the_true_match_among_the_candidates_from_5_deg_off():
    rng = np.random.default_rng(1)
    capture = _capture(rng)
    R0, t0 = start_off(TRUE_R, TRUE_T, rng)
    matches = match_lines([capture], R0, t0, MatchOptions(gate_deg=10.0))
    pairs = set(zip(matches.depth_index.tolist(), matches.circle_index.tolist()))
    assert {(0, 0), (1, 1), (2, 2), (3, 3)} <= pairs
    # the circle without a depth line is far off
    assert (0, 4) not in pairs and (2, 4) not in pairs
    # the two parallel lines are each other's candidates: the solver's RANSAC picks
    assert (0, 1) in pairs or (1, 0) in pairs
    groups = matches.correspondences.groups
    assert all(groups[matches.depth_index == i].min() == groups[matches.depth_index == i].max()
               for i in range(4))


def test_predicted_planes_contain_the_lines():
    line = _line([0.2, -0.1, 1.7], [0.3, 1.0, 0.1])
    n = predicted_planes([line], TRUE_R, TRUE_T)[0]
    ends = line.ends @ TRUE_R.T + TRUE_T
    assert np.abs(ends @ n).max() < 1e-12


def test_no_lines_no_candidates():
    matches = match_lines([CaptureLines(0, [], [])], TRUE_R, TRUE_T)
    assert len(matches.correspondences) == 0

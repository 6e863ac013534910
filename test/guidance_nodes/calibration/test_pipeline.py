# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Rounds of matching and solving over captures; an answer far from the start is refused."""
from __future__ import annotations

from calibration_fixtures import default_rig
from calibration_fixtures import TRUE_R
from calibration_fixtures import TRUE_T
from guidance_nodes.calibration.depth_lines import DepthLine
from guidance_nodes.calibration.fisheye_lines import arc_angles
from guidance_nodes.calibration.fisheye_lines import GreatCircle
from guidance_nodes.calibration.matching import CaptureLines
from guidance_nodes.calibration.pipeline import calibrate_extrinsics
from guidance_nodes.calibration.pipeline import CalibrationOptions
from guidance_nodes.calibration.pipeline import CalibrationResult
from guidance_nodes.calibration.rotations import rotation_angle_deg
from guidance_nodes.calibration.synthetic import random_lines
from guidance_nodes.calibration.synthetic import seen_normals
from guidance_nodes.calibration.synthetic import start_off
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import fisheye_model
import numpy as np


def _captures(rng: np.random.Generator, count: int = 3, lines: int = 15) -> list[CaptureLines]:
    """Make captures whose depth lines and fisheye circles are the same random 3-D segments."""
    model = fisheye_model(default_rig().fisheye)
    out = []
    for k in range(count):
        points, directions = random_lines(rng, lines)
        normals, covariances = seen_normals(points, directions, TRUE_R, TRUE_T, model, rng,
                                            noise_px=0.3)
        depth = [DepthLine(p, v, 0.5, 'planes', 0.001, 0.0005) for p, v in zip(points, directions)]
        circles = []
        for line, n, cov in zip(depth, normals, covariances):
            ends = line.ends @ TRUE_R.T + TRUE_T
            rays = ends[0] + np.linspace(0, 1, 30)[:, None] * (ends[1] - ends[0])
            rays /= np.linalg.norm(rays, axis=1, keepdims=True)
            circles.append(GreatCircle(n, np.zeros((30, 2)), rays, 0.3,
                                       float(np.degrees(np.ptp(arc_angles(n, rays)))), cov))
        # the fisheye's lines come in another order
        order = rng.permutation(lines)
        out.append(CaptureLines(k, depth, [circles[i] for i in order]))
    return out


def test_rounds_of_matching_recover_the_extrinsics_from_5_deg_and_5_cm_off():
    rng = np.random.default_rng(0)
    captures = _captures(rng)
    R0, t0 = start_off(TRUE_R, TRUE_T, rng)
    result = calibrate_extrinsics(captures, R0, t0)
    assert isinstance(result, CalibrationResult)
    s = result.solution
    assert rotation_angle_deg(s.R, TRUE_R) < 0.1 and np.linalg.norm(s.t - TRUE_T) < 0.003
    assert result.rounds == 3 and s.n_inliers >= 40 and result.solve_s > 0


def test_an_answer_far_from_the_start_is_refused():
    rng = np.random.default_rng(1)
    captures = _captures(rng)
    R0, t0 = start_off(TRUE_R, TRUE_T, rng)
    result = calibrate_extrinsics(captures, R0, t0, CalibrationOptions(max_shift_m=0.02))
    assert isinstance(result, Failure) and result.code == Reason.IMPLAUSIBLE_EXTRINSICS
    assert '--from' in result.message


def test_no_lines_are_refused():
    result = calibrate_extrinsics([CaptureLines(0, [], [])], TRUE_R, TRUE_T)
    assert isinstance(result, Failure) and result.code == Reason.TOO_FEW_LINES

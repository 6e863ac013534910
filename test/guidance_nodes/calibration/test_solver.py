# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The extrinsics solver: known answers, pixel noise, wrong matches, degenerate line sets."""
from __future__ import annotations

import math

from calibration_fixtures import synthetic_correspondences
from calibration_fixtures import TRUE_R
from calibration_fixtures import TRUE_T
from guidance_nodes.calibration.correspondences import LineCorrespondences
from guidance_nodes.calibration.correspondences import residual_angles
from guidance_nodes.calibration.rotations import exp_so3
from guidance_nodes.calibration.rotations import log_so3
from guidance_nodes.calibration.rotations import rotation_angle_deg
from guidance_nodes.calibration.solver import ExtrinsicsSolution
from guidance_nodes.calibration.solver import solve_extrinsics
from guidance_nodes.calibration.solver import SolverOptions
from guidance_nodes.calibration.synthetic import start_off
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
import numpy as np
import pytest


def _exact(rng: np.random.Generator, count: int) -> LineCorrespondences:
    points = rng.uniform([-1, -1, 1], [1, 1, 3], (count, 3))
    directions = rng.normal(size=(count, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    normals = np.cross(points @ TRUE_R.T + TRUE_T, directions @ TRUE_R.T)
    return LineCorrespondences.of(points, directions, normals)


def _errors(solution: ExtrinsicsSolution) -> tuple[float, float]:
    return rotation_angle_deg(solution.R, TRUE_R), float(np.linalg.norm(solution.t - TRUE_T))


def test_exp_and_log_of_so3_are_inverse():
    for w in (np.zeros(3), np.array([1e-9, 0, 0]), np.array([0.3, -0.2, 0.1]),
              np.array([0.0, 3.1, 0.0])):
        R = exp_so3(w)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_allclose(log_so3(R), w, atol=1e-7)


def test_exact_correspondences_give_the_known_answer_from_5_deg_and_5_cm_off():
    rng = np.random.default_rng(0)
    corr = _exact(rng, 12)
    R0, t0 = start_off(TRUE_R, TRUE_T, rng)
    for robust in (True, False):
        solution = solve_extrinsics(corr, R0, t0, robust=robust)
        assert isinstance(solution, ExtrinsicsSolution)
        rot_deg, trans_m = _errors(solution)
        assert rot_deg < 1e-6 and trans_m < 1e-8
        assert solution.n_inliers == 12
        assert np.abs(solution.rotation_residuals_deg).max() < 1e-6


@pytest.mark.parametrize('noise_px', [0.5, 1.0])
def test_pixel_noise_stays_within_0_2_deg_and_5_mm(noise_px):
    """The issue's target, over several random sets of 30 lines seen at 1-3 m."""
    worst = (0.0, 0.0)
    for seed in range(5):
        rng = np.random.default_rng(seed)
        corr = synthetic_correspondences(rng, 30, noise_px=noise_px)
        R0, t0 = start_off(TRUE_R, TRUE_T, rng)
        solution = solve_extrinsics(corr, R0, t0)
        assert isinstance(solution, ExtrinsicsSolution), solution
        rot_deg, trans_m = _errors(solution)
        worst = (max(worst[0], rot_deg), max(worst[1], trans_m))
        # the reported uncertainty is of the size of the error, not far below it
        sigma_deg = float(np.linalg.norm(solution.rotation_sigma_deg))
        assert rot_deg < 5 * sigma_deg + 0.01
        assert trans_m < 5 * float(np.linalg.norm(solution.translation_sigma_m)) + 0.001
    assert worst[0] <= 0.2 and worst[1] <= 0.005, worst


def test_wrong_matches_are_left_out():
    rng = np.random.default_rng(3)
    corr = synthetic_correspondences(rng, 40, noise_px=0.5)
    wrong = rng.choice(40, 14, replace=False)            # a third of the matches point elsewhere
    normals = corr.normals.copy()
    normals[wrong] = np.roll(normals[wrong], 1, axis=0)
    bad = LineCorrespondences.of(corr.points, corr.directions, normals)
    R0, t0 = start_off(TRUE_R, TRUE_T, rng)
    solution = solve_extrinsics(bad, R0, t0)
    assert isinstance(solution, ExtrinsicsSolution)
    rot_deg, trans_m = _errors(solution)
    assert rot_deg <= 0.2 and trans_m <= 0.005
    assert not solution.inliers[wrong].any()
    assert solution.inliers.sum() >= 24
    # trusting every match is far worse: the robust part is what saves it
    trusting = solve_extrinsics(bad, R0, t0, robust=False)
    assert _errors(trusting)[0] > 5 * rot_deg


def test_of_several_candidates_per_line_the_right_one_is_kept():
    rng = np.random.default_rng(4)
    corr = synthetic_correspondences(rng, 25, noise_px=0.5)
    decoys = exp_so3(rng.normal(scale=math.radians(4.0), size=(25, 3)))
    normals = np.concatenate([corr.normals, np.einsum('nij,nj->ni', decoys, corr.normals)])
    both = LineCorrespondences.of(np.tile(corr.points, (2, 1)), np.tile(corr.directions, (2, 1)),
                                  normals,
                                  groups=np.tile(np.arange(25), 2))
    solution = solve_extrinsics(both, *start_off(TRUE_R, TRUE_T, rng))
    assert isinstance(solution, ExtrinsicsSolution)
    assert _errors(solution)[0] <= 0.2
    assert solution.inliers[:25].sum() >= 22 and not solution.inliers[25:].any()


def test_parallel_lines_are_refused_with_a_reason():
    rng = np.random.default_rng(5)
    corr = _exact(rng, 20)
    direction = np.array([0.0, 1.0, 0.0])
    points = corr.points
    normals = np.cross(points @ TRUE_R.T + TRUE_T, np.tile(direction @ TRUE_R.T, (20, 1)))
    parallel = LineCorrespondences.of(points, np.tile(direction, (20, 1)), normals)
    result = solve_extrinsics(parallel, np.eye(3), TRUE_T)
    assert isinstance(result, Failure) and result.code == Reason.DEGENERATE_LINES
    assert 'parallel' in result.message and '20 lines' in result.message


def test_too_few_lines_are_refused():
    corr = _exact(np.random.default_rng(6), 4)
    result = solve_extrinsics(corr, np.eye(3), TRUE_T)
    assert isinstance(result, Failure) and result.code == Reason.TOO_FEW_LINES
    assert '4 line correspondences' in result.message
    assert isinstance(solve_extrinsics(corr, np.eye(3), TRUE_T,
                                       options=SolverOptions(min_lines=4)),
                      ExtrinsicsSolution)


def test_lines_through_one_point_leave_the_translation_free_and_are_refused():
    """Lines all through one point (a star): their planes share a direction, t along it is free."""
    rng = np.random.default_rng(7)
    centre = np.array([0.2, -0.1, 2.0])
    directions = rng.normal(size=(15, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    points = centre + 0.3 * directions
    normals = np.cross(points @ TRUE_R.T + TRUE_T, directions @ TRUE_R.T)
    result = solve_extrinsics(LineCorrespondences.of(points, directions, normals), TRUE_R, TRUE_T)
    assert isinstance(result, Failure) and result.code == Reason.DEGENERATE_LINES
    assert 'translation' in result.message


def test_residuals_are_of_the_equations():
    rng = np.random.default_rng(8)
    corr = _exact(rng, 6)
    rot, trans = residual_angles(TRUE_R, TRUE_T, corr)
    assert np.abs(rot).max() < 1e-12 and np.abs(trans).max() < 1e-12
    tilted = exp_so3(np.array([0.0, 0.0, 0.01])) @ TRUE_R
    rot, _trans = residual_angles(tilted, TRUE_T, corr)
    assert np.abs(rot).max() > 1e-4

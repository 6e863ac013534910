# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The rig's extrinsics from line correspondences: the paper's equations (1) and (2).

The method follows Perez-Yus et al.

A correspondence L_i = {p_i, v_i, n_i} is a point and the unit direction of a 3-D line in the depth
frame and the unit normal, in the fisheye frame, of the plane through the fisheye's centre and that
line. With the extrinsics (p_fisheye = R p_depth + t) the line lies in that plane:

    (1)  n_i . R v_i = 0            the rotation alone: Gauss-Newton on SO(3), R <- exp([mu]x) R
    (2)  n_i . (R p_i + t) = 0      then the translation: linear least squares in t, each equation
                                    divided by |R p_i + t| as in the paper's eq. (2)
                                    (a sine, not metres)

Wrong matches: RANSAC over minimal sets of three lines (drawn from distinct lines when a line has
several candidate matches), then Cauchy-weighted Gauss-Newton on the inliers, re-selected a few
times. Last (SolverOptions.joint, on by default) one Gauss-Newton over R and t together on both
equations: a short line fixes its plane's offset far better than its tilt, so eq. (2) pins R too.
The covariances come from the Gauss-Newton normal matrix (6x6 of the joint step; else eq. (1)'s,
and eq. (2)'s with what R's uncertainty moves t by), scaled by the residuals' variance. Too few or
degenerate lines (all parallel, planes that leave a translation free) are refused with a Failure
that says why, never answered.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import replace
import math

from guidance_nodes.calibration.correspondences import LineCorrespondences
from guidance_nodes.calibration.correspondences import residual_angles
from guidance_nodes.calibration.ransac import MIN_SET
from guidance_nodes.calibration.ransac import ransac
from guidance_nodes.calibration.rotations import exp_so3
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.options import option
import numpy as np

_MAX_STEP_RAD = 0.2       # a Gauss-Newton step is clipped to this (a far start)
_CONVERGED_RAD = 1e-10


@dataclass(frozen=True)
class SolverOptions:
    """Robust estimation of the extrinsics from line correspondences."""

    min_lines: int = option(
        6, 'fewest distinct lines an answer is given from (3 fix it, more check it)', low=3,
        high=1000)
    hypotheses: int = option(400, 'RANSAC minimal sets of three lines tried', low=1, high=100000)
    ransac_inlier_deg: float = option(
        1.0, 'residual angle (rotation and translation) of a RANSAC inlier', low=0.01, high=20.0
    )
    inlier_deg: float = option(0.5, 'residual angle of an inlier of the final solution, at least',
                               low=0.01, high=20.0)
    inlier_sigmas: float = option(
        3.0, 'final inliers lie within this many robust sigmas (or inlier_deg)', low=1.0, high=10.0
    )
    default_sigma_deg: float = option(
        0.25, 'residual sigma (deg) of correspondences that come without one', low=0.001, high=10.0
    )
    cauchy_sigmas: float = option(3.0, 'scale of the Cauchy loss, in residual sigmas', low=0.1,
                                  high=100.0)
    min_spread_deg: float = option(
        8.0, 'lines whose directions all lie within this of one direction are parallel (refused)',
        low=0.1, high=45.0)
    min_conditioning: float = option(1e-4,
                                     'smallest / largest eigenvalue of a normal matrix, at least',
                                     low=0.0, high=1.0)
    iterations: int = option(30, 'Gauss-Newton iterations at most', low=1, high=1000)
    refinements: int = option(4, 'inlier re-selections after RANSAC', low=1, high=50)
    joint: bool = option(
        True, 'after the two steps of the paper, refine R and t together on both equations '
        '(eq. (2) pins R as well; 3-5x smaller errors from short lines)')
    seed: int = option(0, 'random generator seed of the RANSAC sampling', low=0)


@dataclass(frozen=True)
class ExtrinsicsSolution:
    """R, t and how well the lines support them (residuals of every correspondence given)."""

    R: np.ndarray                          # (3, 3) depth -> fisheye
    t: np.ndarray                          # (3,) metres
    inliers: np.ndarray                    # (N,) bool, at most one per group
    rotation_residuals_deg: np.ndarray     # (N,) asin(n . R v): the line's tilt out of its plane
    translation_residuals_deg: np.ndarray  # (N,) asin(n . (R p + t) / |R p + t|), eq. (2)
    translation_residuals_m: np.ndarray    # (N,) n . (R p + t): p's distance from the plane
    # (3, 3) rad^2, of the rotation vector mu (fisheye frame)
    rotation_covariance: np.ndarray
    translation_covariance: np.ndarray     # (3, 3) m^2
    iterations: int                        # Gauss-Newton steps of the last refinement

    @property
    def n_inliers(self) -> int:
        return int(np.count_nonzero(self.inliers))

    @property
    def rotation_sigma_deg(self) -> np.ndarray:
        return np.degrees(np.sqrt(np.diag(self.rotation_covariance)))

    @property
    def translation_sigma_m(self) -> np.ndarray:
        return np.sqrt(np.diag(self.translation_covariance))

    def rms(self, values: np.ndarray) -> float:
        """RMS of per-correspondence values over the inliers."""
        v = values[self.inliers]
        return float(np.sqrt(np.mean(v * v))) if len(v) else math.nan


def gauss_newton_rotation(R: np.ndarray, directions: np.ndarray, normals: np.ndarray,
                          weights: np.ndarray,
                          iterations: int) -> tuple[np.ndarray, np.ndarray, int]:
    """
    Minimise sum w (n . exp(mu) R v)^2 over mu (eq. 1).

    Returns (R, the normal matrix J^T W J, steps).
    """
    H = np.zeros((3, 3))
    steps = 0
    for steps in range(1, iterations + 1):
        rv = directions @ R.T
        r = np.einsum('ij,ij->i', normals, rv)
        # d/dmu n . (mu x R v) = (R v x n) . mu
        J = np.cross(rv, normals)
        H = (J * weights[:, None]).T @ J
        mu = -np.linalg.solve(H + 1e-12 * np.eye(3), (J * weights[:, None]).T @ r)
        norm = float(np.linalg.norm(mu))
        if norm > _MAX_STEP_RAD:
            mu *= _MAX_STEP_RAD / norm
        R = exp_so3(mu) @ R
        if norm < _CONVERGED_RAD:
            break
    J = np.cross(directions @ R.T, normals)
    return R, (J * weights[:, None]).T @ J, steps


def translation_lsq(R: np.ndarray, points: np.ndarray, normals: np.ndarray, weights: np.ndarray,
                    t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """
    Solve n . t = -n . R p in least squares (eq. 2): (t, the normal matrix A^T W A).

    Each equation is divided by |R p + t| (from the previous t) as the paper's eq. (2) is, so that
    a far line weighs by its angle, not by its distance; two passes settle that weight.
    """
    rp = points @ R.T
    b = -np.einsum('ij,ij->i', normals, rp)
    N = np.zeros((3, 3))
    for _ in range(2):
        w = weights / np.maximum(np.einsum('ij,ij->i', rp + t, rp + t), 1e-6)
        N = (normals * w[:, None]).T @ normals
        t = np.linalg.solve(N + 1e-15 * np.eye(3), (normals * w[:, None]).T @ b)
    return t, N


# ----------------------------------------------------------------------------- degeneracy


def _conditioning(M: np.ndarray) -> tuple[float, np.ndarray]:
    """Smallest / largest eigenvalue of a symmetric 3x3 matrix and the weakest direction."""
    values, vectors = np.linalg.eigh(M)
    return float(values[0] / max(values[2], 1e-300)), vectors[:, 0]


def degeneracy(corr: LineCorrespondences, R: np.ndarray, options: SolverOptions) -> Failure | None:
    """Why these lines cannot fix the extrinsics (None when they can)."""
    n_lines = len(np.unique(corr.group_ids()))
    need = max(options.min_lines, MIN_SET)
    if n_lines < need:
        return Failure(Reason.TOO_FEW_LINES,
                       f'{n_lines} line correspondences; at least {need} are needed '
                       '(look at more straight edges: wall corners, box edges, door jambs)')
    v = corr.directions
    values, vectors = np.linalg.eigh(v.T @ v)
    spread_deg = math.degrees(math.asin(min(1.0, math.sqrt(max(values[0] + values[1],
                                                               0.0) / len(v)))))
    if spread_deg < options.min_spread_deg:
        axis = np.round(vectors[:, 2], 2).tolist()
        return Failure(
            Reason.DEGENERATE_LINES,
            f'all {len(v)} lines are parallel (within {spread_deg:.1f} deg of direction {axis} in'
            ' the depth frame): the rotation about that direction and the translation along it'
            ' are undetermined; add lines of other directions')
    J = np.cross(v @ R.T, corr.normals)
    ratio, weak = _conditioning(J.T @ J)
    if ratio < options.min_conditioning:
        return Failure(
            Reason.DEGENERATE_LINES,
            f'the {len(v)} lines leave the rotation about {np.round(weak, 2).tolist()} (fisheye'
            f' frame) undetermined (conditioning {ratio:.1e})')
    ratio, weak = _conditioning(corr.normals.T @ corr.normals)
    if ratio < options.min_conditioning:
        return Failure(
            Reason.DEGENERATE_LINES,
            f'the planes of the {len(v)} lines leave the translation along'
            f' {np.round(weak, 2).tolist()} (fisheye frame) undetermined (conditioning'
            f' {ratio:.1e}); add lines at other places')
    return None


# ----------------------------------------------------------------------------- the solver


def _select_inliers(rot: np.ndarray, trans: np.ndarray, groups: np.ndarray, threshold_rad: float,
                    limits: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """
    Select the correspondences within the threshold, the best of each group.

    A correspondence whose own limit is larger is held to that limit instead.
    """
    e = np.maximum(np.abs(rot), np.abs(trans))
    if limits is None:
        ok = e <= threshold_rad
    else:
        ok = (np.abs(rot) <= np.maximum(threshold_rad, limits[0])) & (
            np.abs(trans) <= np.maximum(threshold_rad, limits[1])
        )
    keep = np.zeros(len(e), bool)
    order = np.lexsort((e, groups))          # by group, then by residual
    first = np.ones(len(order), bool)
    first[1:] = groups[order][1:] != groups[order][:-1]
    best = order[first]
    keep[best[ok[best]]] = True
    return keep


def _cauchy(residuals_rad: np.ndarray, scale_rad: float) -> np.ndarray:
    return 1.0 / (1.0 + (residuals_rad / scale_rad) ** 2)


def _covariances(R: np.ndarray, t: np.ndarray, corr: LineCorrespondences, w_rot: np.ndarray,
                 w_t: np.ndarray, H_rot: np.ndarray,
                 N_t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Covariances of mu and t: residual variance x inverse normal matrix; t also through R."""
    dof = max(len(corr) - MIN_SET, 1)
    r_rot = np.einsum('ij,ij->i', corr.normals, corr.directions @ R.T)
    cov_mu = float(np.sum(w_rot * r_rot ** 2) / dof) * np.linalg.inv(H_rot)
    rp = corr.points @ R.T
    dist2 = np.maximum(np.einsum('ij,ij->i', rp + t, rp + t), 1e-6)
    w = w_t / dist2
    r_t = np.einsum('ij,ij->i', corr.normals, rp + t)
    N_inv = np.linalg.inv(N_t)
    cov_t = float(np.sum(w * r_t ** 2) / dof) * N_inv
    # b_i = -n_i . R p_i moves with mu by -(R p_i x n_i) . mu; t = N^-1 A^T W b follows it.
    dt_dmu = N_inv @ ((corr.normals * w[:, None]).T @ -np.cross(rp, corr.normals))
    return cov_mu, cov_t + dt_dmu @ cov_mu @ dt_dmu.T


def joint_gauss_newton(R: np.ndarray, t: np.ndarray, corr: LineCorrespondences, w_rot: np.ndarray,
                       w_t: np.ndarray, iterations: int) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray, int]:
    """
    Minimise sum w_rot (n . R v)^2 + w_t (n . (R p + t) / |R p + t|)^2 over R and t together.

    R <- exp([mu]x) R and t <- t + dt. Equation (2) depends on R as well: a line's plane offset is
    measured far better than its tilt (a short arc fixes where the plane is, not how it turns), so
    it pins R more than equation (1) alone can. Returns (R, t, the 6x6 normal matrix, steps).
    """
    H = np.eye(6)
    steps = 0
    for steps in range(1, iterations + 1):
        rv, rp = corr.directions @ R.T, corr.points @ R.T
        dist = np.maximum(np.linalg.norm(rp + t, axis=1), 1e-9)
        r = np.concatenate([np.einsum('ij,ij->i', corr.normals, rv),
                            np.einsum('ij,ij->i', corr.normals, rp + t) / dist])
        J = np.concatenate([np.concatenate([np.cross(rv, corr.normals), np.zeros_like(rv)],
                                           axis=1),
                            np.concatenate([np.cross(rp, corr.normals), corr.normals],
                                           axis=1) / dist[:, None]])
        w = np.concatenate([w_rot, w_t])
        H = (J * w[:, None]).T @ J
        dx = -np.linalg.solve(H + 1e-12 * np.eye(6), (J * w[:, None]).T @ r)
        R, t = exp_so3(dx[:3]) @ R, t + dx[3:]
        if np.linalg.norm(dx[:3]) < _CONVERGED_RAD and np.linalg.norm(dx[3:]) < 1e-9:
            break
    return R, t, H, steps


@dataclass(frozen=True)
class _Fit:
    """One weighted solve on a set of inliers, with its covariances."""

    R: np.ndarray
    t: np.ndarray
    inliers: np.ndarray
    rotation_covariance: np.ndarray
    translation_covariance: np.ndarray
    steps: int


def _fit(corr: LineCorrespondences, inliers: np.ndarray, R: np.ndarray, t: np.ndarray,
         options: SolverOptions) -> _Fit:
    """
    Fit R by Cauchy-weighted Gauss-Newton (eq. 1) and t by weighted least squares (eq. 2).

    Then (options.joint) both together.
    """
    scale = math.radians(options.default_sigma_deg)
    sub = corr.subset(inliers)
    s_rot, s_t = sub.sigmas(scale)
    # Weights: 1 / sigma^2 of each residual, times the Cauchy loss's on the residual in sigmas.
    rot, _trans = residual_angles(R, t, sub)
    w_rot = _cauchy(rot / s_rot, options.cauchy_sigmas) / s_rot ** 2
    R, H_rot, steps = gauss_newton_rotation(R, sub.directions, sub.normals, w_rot,
                                            options.iterations)
    w_t = 1.0 / s_t ** 2
    for _ in range(2):   # the Cauchy weights of t follow its own residuals
        t, N_t = translation_lsq(R, sub.points, sub.normals, w_t, t)
        w_t = _cauchy(residual_angles(R, t, sub)[1] / s_t, options.cauchy_sigmas) / s_t ** 2
    if not options.joint:
        cov_mu, cov_t = _covariances(R, t, sub, w_rot, w_t, H_rot, N_t)
        return _Fit(R, t, inliers, cov_mu, cov_t, steps)
    R, t, H, more = joint_gauss_newton(R, t, sub, w_rot, w_t, options.iterations)
    rot, trans = residual_angles(R, t, sub)
    variance = float(w_rot @ np.sin(rot) ** 2
                     + w_t @ np.sin(trans) ** 2) / max(2 * len(sub) - 6, 1)
    cov = variance * np.linalg.inv(H)
    return _Fit(R, t, inliers, cov[:3, :3], cov[3:, 3:], steps + more)


def _refine(corr: LineCorrespondences, R: np.ndarray, t: np.ndarray,
            options: SolverOptions) -> _Fit | None:
    """Re-select inliers (tightening to the residuals' robust spread) and re-solve a few times."""
    groups = corr.group_ids()
    threshold = math.radians(options.ransac_inlier_deg)
    # A line whose residuals are expected to be large (a short arc, a depth edge) may have them.
    limits = None
    if corr.rotation_sigma is not None and corr.translation_sigma is not None:
        limits = (options.inlier_sigmas * corr.rotation_sigma, options.inlier_sigmas
                  * corr.translation_sigma)
    fit = None
    for _ in range(options.refinements + 1):
        rot, trans = residual_angles(R, t, corr)
        inliers = _select_inliers(rot, trans, groups, threshold, limits)
        if np.count_nonzero(inliers) < MIN_SET:
            return None
        fit = _fit(corr, inliers, R, t, options)
        R, t = fit.R, fit.t
        rot, trans = residual_angles(R, t, corr.subset(inliers))
        robust_sigma = 1.4826 * float(np.median(np.maximum(np.abs(rot), np.abs(trans))))
        threshold = max(math.radians(options.inlier_deg), options.inlier_sigmas * robust_sigma)
    return fit


def solve_extrinsics(corr: LineCorrespondences, R0: np.ndarray, t0: np.ndarray | None = None, *,
                     options: SolverOptions = SolverOptions(),
                     robust: bool = True) -> ExtrinsicsSolution | Failure:
    """
    R and t from line correspondences, starting from R0 (and t0, which eq. (2) does not need).

    robust=False trusts every correspondence (the best of each group) and skips RANSAC.
    """
    R0 = np.asarray(R0, np.float64)
    refused = degeneracy(corr, R0, options)
    if refused is not None:
        return refused
    if robust:
        R, t = ransac(corr, R0, t0, hypotheses=options.hypotheses,
                      inlier_rad=math.radians(options.ransac_inlier_deg), seed=options.seed)
    else:
        R, t = R0, np.zeros(3) if t0 is None else np.asarray(t0, np.float64)
        options = replace(options, ransac_inlier_deg=90.0, inlier_deg=90.0, cauchy_sigmas=1e9)
    fit = _refine(corr, R, t, options)
    if fit is None:
        return Failure(
            Reason.TOO_FEW_LINES, f'no {MIN_SET} of the {len(corr)} correspondences agree on one '
            'set of extrinsics (is the starting rig far off, or are the matches wrong?)')
    refused = degeneracy(corr.subset(fit.inliers), fit.R, options)
    if refused is not None:
        dropped = len(np.unique(corr.group_ids())) - fit.inliers.sum()
        return Failure(refused.code,
                       f'with {dropped} lines left out as wrong matches: {refused.message}')
    rot, trans = residual_angles(fit.R, fit.t, corr)
    q = corr.points @ fit.R.T + fit.t
    return ExtrinsicsSolution(R=fit.R, t=fit.t, inliers=fit.inliers,
                              rotation_residuals_deg=np.degrees(rot),
                              translation_residuals_deg=np.degrees(trans),
                              translation_residuals_m=np.einsum('ij,ij->i', corr.normals, q),
                              rotation_covariance=fit.rotation_covariance,
                              translation_covariance=fit.translation_covariance,
                              iterations=fit.steps)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
RANSAC over minimal sets of three line correspondences, vectorised over the hypotheses.

Three lines fix R (each gives one equation (1)) and then t (one equation (2) each). A set is drawn
from three distinct groups (a depth line's candidate matches are a group: at most one of them is
right); each hypothesis is scored by MSAC over all groups (per group the best candidate's truncated
squared residual), so that a line with several candidates counts once.
"""
from __future__ import annotations

import math

from guidance_nodes.calibration.correspondences import LineCorrespondences
from guidance_nodes.calibration.rotations import exp_so3
import numpy as np

MIN_SET = 3              # lines that fix R (3 dof) and t (3 dof)
_MAX_STEP_RAD = 0.2      # a minimal set can be ill-conditioned: its Gauss-Newton steps are clipped


def _group_layout(groups: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Return the candidates' layout by group.

    (order sorting candidates by group, start of each group in that order, size of each group).
    """
    order = np.argsort(groups, kind='stable')
    _ids, starts, sizes = np.unique(groups[order], return_index=True, return_counts=True)
    return order, starts, sizes


def _minimal_sets(groups: np.ndarray, count: int, rng: np.random.Generator) -> np.ndarray:
    """(count, 3) candidate indices, the three of a set from three distinct groups."""
    order, starts, sizes = _group_layout(groups)
    picked = np.argsort(rng.random((count, len(starts))), axis=1)[:, :MIN_SET]
    offset = np.floor(rng.random(picked.shape) * sizes[picked]).astype(np.int64)
    return order[starts[picked] + offset]


def _batched_hypotheses(R0: np.ndarray, corr: LineCorrespondences, sets: np.ndarray,
                        iterations: int) -> tuple[np.ndarray, np.ndarray]:
    """(K, 3, 3) rotations and (K, 3) translations solved exactly from each minimal set."""
    v, n, p = corr.directions[sets], corr.normals[sets], corr.points[sets]
    R = np.broadcast_to(R0, (len(sets), 3, 3)).copy()
    eye = 1e-12 * np.eye(3)
    for _ in range(iterations):
        rv = np.einsum('kij,kmj->kmi', R, v)
        r = np.einsum('kmi,kmi->km', n, rv)
        J = np.cross(rv, n)
        mu = -np.linalg.solve(np.einsum('kmi,kmj->kij', J, J) + eye,
                              np.einsum('kmi,km->ki', J, r)[..., None])[..., 0]
        norm = np.linalg.norm(mu, axis=1, keepdims=True)
        mu *= np.minimum(1.0, _MAX_STEP_RAD / np.maximum(norm, 1e-300))
        R = exp_so3(mu) @ R
    b = -np.einsum('kmi,kmi->km', n, np.einsum('kij,kmj->kmi', R, p))
    t = np.linalg.solve(np.einsum('kmi,kmj->kij', n, n) + eye,
                        np.einsum('kmi,km->ki', n, b)[..., None])[..., 0]
    return R, t


def _set_costs(R: np.ndarray, t: np.ndarray, corr: LineCorrespondences,
               threshold_rad: float) -> np.ndarray:
    """MSAC cost of each hypothesis: per group, min over its candidates of min((e / thr)^2, 1)."""
    rv = np.einsum('kij,mj->kmi', R, corr.directions)
    rot = np.einsum('mi,kmi->km', corr.normals, rv)
    q = np.einsum('kij,mj->kmi', R, corr.points) + t[:, None, :]
    trans = np.einsum('mi,kmi->km', corr.normals, q) / np.maximum(np.linalg.norm(q, axis=2), 1e-9)
    e = np.minimum((np.maximum(np.abs(rot), np.abs(trans)) / math.sin(threshold_rad)) ** 2, 1.0)
    order, starts, _sizes = _group_layout(corr.group_ids())
    return np.minimum.reduceat(e[:, order], starts, axis=1).sum(axis=1)


def ransac(corr: LineCorrespondences, R0: np.ndarray, t0: np.ndarray | None, *, hypotheses: int,
           inlier_rad: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """
    Find the best (R, t) of minimal sets by MSAC cost.

    The start (R0, t0), when given, competes too.
    """
    rng = np.random.default_rng(seed)
    sets = _minimal_sets(corr.group_ids(), hypotheses, rng)
    R, t = _batched_hypotheses(R0, corr, sets, iterations=8)
    if t0 is not None:
        R = np.concatenate([R0[None], R])
        t = np.concatenate([np.asarray(t0, np.float64)[None], t])
    finite = np.isfinite(t).all(axis=1) & np.isfinite(R).all(axis=(1, 2))
    R, t = R[finite], t[finite]
    if not len(R):
        return R0, np.zeros(3)
    costs = np.concatenate([_set_costs(R[i:i + 128], t[i:i + 128], corr, inlier_rad)
                            for i in range(0, len(R), 128)])
    best = int(np.argmin(costs))
    return R[best], t[best]

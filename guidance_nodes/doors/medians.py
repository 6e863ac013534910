# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The median the door stages take of small arrays, without np.median's overhead."""
from __future__ import annotations

import numpy as np

SHORT_1D = 16   # a 1-D array up to this long: a sorted list (~0.6 us) beats np.partition (~5 us)


def fast_median(values: np.ndarray, axis: int = 0) -> np.ndarray | float:
    """
    Return np.median along an axis of a NaN-free array, faster on small arrays.

    np.median's own overhead dominates on the small arrays here: a short 1-D array gives a float,
    by sorting a list; otherwise np.partition.
    """
    a = np.asarray(values)
    n = a.shape[axis]
    if a.ndim == 1 and 0 < n <= SHORT_1D:
        v = sorted(a.tolist())
        k = n // 2
        return float(v[k]) if n % 2 else (v[k - 1] + v[k]) / 2
    if n == 0:
        return np.median(a, axis=axis)
    k = n // 2
    if n % 2:
        return np.take(np.partition(a, k, axis=axis), k, axis=axis)
    part = np.partition(a, (k - 1, k), axis=axis)
    return (np.take(part, k - 1, axis=axis) + np.take(part, k, axis=axis)) / 2

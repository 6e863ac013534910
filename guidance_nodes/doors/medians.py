"""The median the door stages take of small arrays, without np.median's overhead."""
from __future__ import annotations

import numpy as np


def fast_median(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """np.median along an axis of a NaN-free array, by np.partition (np.median's own overhead
    dominates on the small arrays here); a 1-D array gives a numpy scalar."""
    a = np.asarray(values)
    n = a.shape[axis]
    if n == 0:
        return np.median(a, axis=axis)
    k = n // 2
    if n % 2:
        return np.take(np.partition(a, k, axis=axis), k, axis=axis)
    part = np.partition(a, (k - 1, k), axis=axis)
    return (np.take(part, k - 1, axis=axis) + np.take(part, k, axis=axis)) / 2

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""fast_median is np.median (for NaN-free arrays), on both of its paths."""
from __future__ import annotations

from guidance_nodes.doors.medians import fast_median
from guidance_nodes.doors.medians import SHORT_1D
import numpy as np
import pytest


@pytest.mark.parametrize('n', [1, 2, 3, 4, SHORT_1D, SHORT_1D + 1, 40])
def test_fast_median_is_np_median(n):
    values = np.random.default_rng(n).normal(size=(n, 5, 3))
    assert np.allclose(fast_median(values, axis=0), np.median(values, axis=0))
    assert np.allclose(fast_median(values, axis=1), np.median(values, axis=1))
    assert fast_median(values[:, 0, 0]) == np.median(values[:, 0, 0])      # 1-D: exactly


def test_fast_median_of_nothing_is_nan_like_np_median():
    with pytest.warns(RuntimeWarning):
        assert np.isnan(fast_median(np.empty(0)))

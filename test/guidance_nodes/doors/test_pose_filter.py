# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""pose_filter: the constant-velocity filter of a door's (x, y, yaw) over stamp time."""
from __future__ import annotations

import math

from guidance_nodes.doors import pose_filter
from guidance_nodes.doors.pose_filter import FilterOptions
import numpy as np

NS = 1_000_000_000
OPTIONS = FilterOptions()


def _track(rate_hz: float, count: int, velocity_mps: tuple[float, float]):
    state = pose_filter.start(0, 4.0, 1.0, 0.5, OPTIONS)
    for k in range(1, count):
        t = k / rate_hz
        stamp = int(round(k * NS / rate_hz))
        state = pose_filter.update(pose_filter.predict(state, stamp, OPTIONS), 4.0
                                   + velocity_mps[0] * t,
                                   1.0 + velocity_mps[1] * t, 0.5, OPTIONS)
    return state


def test_the_velocity_is_learnt_and_predicted():
    state = _track(15.0, 30, (-1.0, 0.2))
    assert np.allclose(state.mean[:2, 1], (-1.0, 0.2), atol=0.05)
    ahead = pose_filter.predict(state, state.stamp_ns + NS // 5, OPTIONS)
    assert math.dist(ahead.xy, (4.0 - 1.0 * (29 / 15 + 0.2), 1.0 + 0.2 * (29 / 15 + 0.2))) < 0.02


def test_uncertainty_grows_with_the_time_predicted():
    state = _track(15.0, 30, (-1.0, 0.0))
    near = pose_filter.predict(state, state.stamp_ns + NS // 15, OPTIONS).sigmas()
    far = pose_filter.predict(state, state.stamp_ns + NS // 3, OPTIONS).sigmas()
    assert np.all(far > 2 * near)


def test_the_gain_follows_the_time_between_captures():
    # After 1/3 s the prediction is worth little: the estimate goes nearly to the measurement;
    # after 1/15 s it is worth about as much as the measurement.
    for rate_hz, low, high in ((3.0, 0.85, 1.0), (15.0, 0.3, 0.7)):
        state = _track(rate_hz, 20, (0.0, 0.0))
        dt = int(round(NS / rate_hz))
        moved = pose_filter.update(pose_filter.predict(state, state.stamp_ns + dt, OPTIONS), 4.1,
                                   1.0, 0.5, OPTIONS)
        assert low < (moved.xy[0] - 4.0) / 0.1 < high


def test_yaw_wraps_around_pi():
    state = pose_filter.start(0, 2.0, 0.0, math.pi - 0.02, OPTIONS)
    state = pose_filter.update(pose_filter.predict(state, NS // 15, OPTIONS), 2.0, 0.0, -math.pi
                               + 0.02, OPTIONS)
    assert abs(abs(state.yaw_rad) - math.pi) < 0.03
    assert abs(pose_filter.innovation(state, 2.0, 0.0, -math.pi + 0.02)[2]) < 0.05


def test_states_are_not_modified():
    state = _track(15.0, 5, (-1.0, 0.0))
    mean, cov = state.mean.copy(), state.cov.copy()
    predicted = pose_filter.predict(state, state.stamp_ns + NS // 15, OPTIONS)
    pose_filter.update(predicted, 3.0, 1.0, 0.4, OPTIONS)
    predicted_mean = predicted.mean.copy()
    pose_filter.update(predicted, 3.0, 1.0, 0.4, OPTIONS)
    assert np.array_equal(state.mean, mean) and np.array_equal(state.cov, cov)
    assert np.array_equal(predicted.mean, predicted_mean)


def test_an_earlier_stamp_predicts_nothing():
    state = _track(15.0, 5, (-1.0, 0.0))
    back = pose_filter.predict(state, state.stamp_ns - NS, OPTIONS)
    assert back.stamp_ns == state.stamp_ns and np.allclose(back.mean, state.mean)

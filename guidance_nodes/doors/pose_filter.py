# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A door's pose over captures.

A constant-velocity filter of (x, y, yaw) in user_footprint, in time.

There is no odometry: a door moves in user_footprint as the wearer walks and turns (about
0.35 m between 3 Hz captures, 0.07 m at 15 Hz). Each of x, y and yaw is filtered on its own
with a [value, rate] state and white-noise acceleration (the discrete model, Bar-Shalom's
DWNA): the prediction follows the door's apparent motion, and the gain weighs it against the
measurement by the time that passed, so one set of options serves a 3 Hz bag and a 15 Hz
camera. With the defaults the prediction is worth little after 1/3 s (the estimate moves nearly all
the way to the measurement, 97 %) and about as much as the measurement after 1/15 s (the detector's
scatter is smoothed by a third; benchmarks/eval_door_motion.py). Immutable states: every function
returns a new one.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.options import option
import numpy as np

NS_PER_S = 1_000_000_000
AXES = 3                   # x, y (m) and yaw (rad)
YAW = 2


@dataclass(frozen=True)
class FilterOptions:
    """How a tracked door's pose is smoothed: a constant-velocity filter over stamp time."""

    measurement_sigma_m: float = option(
        0.06, "the detector's error of a door's centre (m; median 0.08 m on the "
        "bundled bags with the graph's own floor)", low=0.001, high=2.0)
    measurement_sigma_deg: float = option(3.0, "the detector's error of a door's yaw (deg)",
                                          low=0.01, high=45.0)
    acceleration_sigma_mps2: float = option(
        4.5, "how fast a door's apparent velocity in user_footprint changes "
        "(the wearer's gait and turns; m/s^2): larger follows faster and smooths less",
        low=0.01, high=100.0)
    yaw_acceleration_sigma_dps2: float = option(50.0, "the same for the door's yaw (deg/s^2)",
                                                low=0.1, high=5000.0)
    initial_speed_sigma_mps: float = option(
        1.5, "a new door's unknown apparent speed (m/s): walking and turning", low=0.01, high=20.0
    )
    initial_yaw_rate_sigma_dps: float = option(15.0, "a new door's unknown yaw rate (deg/s)",
                                               low=0.01, high=720.0)


@dataclass(frozen=True)
class PoseState:
    """
    The filter's belief at stamp_ns.

    Mean (3, 2) [x, y, yaw] x [value, rate per s], cov (3, 2, 2).
    """

    stamp_ns: int
    mean: np.ndarray
    cov: np.ndarray

    @property
    def xy(self) -> tuple[float, float]:
        return float(self.mean[0, 0]), float(self.mean[1, 0])

    @property
    def yaw_rad(self) -> float:
        return float(self.mean[YAW, 0])

    def sigmas(self) -> np.ndarray:
        """Return the standard deviation of x, y (m) and yaw (rad) now."""
        return np.sqrt(self.cov[:, 0, 0])


def wrap_angle(angle_rad: float) -> float:
    """Wrap the angle into [-pi, pi)."""
    return (angle_rad + math.pi) % (2 * math.pi) - math.pi


def _measurement_variances(options: FilterOptions) -> np.ndarray:
    return np.array([options.measurement_sigma_m ** 2] * 2
                    + [math.radians(options.measurement_sigma_deg) ** 2])


def start(stamp_ns: int, x_m: float, y_m: float, yaw_rad: float,
          options: FilterOptions) -> PoseState:
    """Return the state of a new door measured at (x, y, yaw): its rate unknown."""
    mean = np.array([[x_m, 0.0], [y_m, 0.0], [wrap_angle(yaw_rad), 0.0]])
    rates = [options.initial_speed_sigma_mps**2] * 2 + [
        math.radians(options.initial_yaw_rate_sigma_dps) ** 2
    ]
    cov = np.zeros((AXES, 2, 2))
    cov[:, 0, 0] = _measurement_variances(options)
    cov[:, 1, 1] = rates
    return PoseState(int(stamp_ns), mean, cov)


def predict(state: PoseState, stamp_ns: int, options: FilterOptions) -> PoseState:
    """Return the belief moved on to stamp_ns (an earlier stamp is taken as the same time)."""
    dt = max(int(stamp_ns) - state.stamp_ns, 0) / NS_PER_S
    F = np.array([[1.0, dt], [0.0, 1.0]])
    noise = np.array([[dt ** 4 / 4, dt ** 3 / 2], [dt ** 3 / 2, dt ** 2]])
    accel = np.array([options.acceleration_sigma_mps2 ** 2] * 2
                     + [math.radians(options.yaw_acceleration_sigma_dps2) ** 2])
    mean = state.mean @ F.T
    mean[YAW, 0] = wrap_angle(mean[YAW, 0])
    cov = F @ state.cov @ F.T + accel[:, None, None] * noise
    return PoseState(max(int(stamp_ns), state.stamp_ns), mean, cov)


def innovation(predicted: PoseState, x_m: float, y_m: float, yaw_rad: float) -> np.ndarray:
    """Measurement minus prediction: dx, dy (m), dyaw (rad, wrapped)."""
    return np.array([x_m - predicted.mean[0, 0], y_m - predicted.mean[1, 0],
                     wrap_angle(yaw_rad - predicted.mean[YAW, 0])])


def update(predicted: PoseState, x_m: float, y_m: float, yaw_rad: float,
           options: FilterOptions) -> PoseState:
    """Return the predicted belief corrected by a measurement at its stamp."""
    residual = innovation(predicted, x_m, y_m, yaw_rad)
    variance = predicted.cov[:, 0, 0] + _measurement_variances(options)      # (3,)
    gain = predicted.cov[:, :, 0] / variance[:, None]                         # (3, 2)
    mean = predicted.mean + gain * residual[:, None]
    mean[YAW, 0] = wrap_angle(mean[YAW, 0])
    cov = predicted.cov - gain[:, :, None] * predicted.cov[:, None, 0, :]    # (I - K H) P
    cov = (cov + np.swapaxes(cov, 1, 2)) / 2                                  # keep it symmetric
    return PoseState(predicted.stamp_ns, mean, cov)

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
How far doors move in user_footprint between captures, and how well held poses keep up.

How well a pose held or predicted over missed captures stays within the door measure (0.3 m,
20 deg): the figures behind the door tracker's coast_max_s and its smoothing
(guidance_nodes/doors/tracker.py, pose_filter.py).

Usage: .venv/bin/python benchmarks/eval_door_motion.py [--rates 3 7.5 15] [--noise-m 0.05]
           [--noise-deg 2]

There is no odometry: a door's pose in user_footprint changes as the wearer walks and sways. The
simulated door cases (guidance_nodes/sim/cases.py: their scene, walk and gait, rebuilt from the
seed) give the true door poses at any time; each door is taken while within 8 m and inside the
fisheye's 182 deg. Per capture rate it prints, over every door and capture (median / p95 / max,
and the share beyond the measure, which would be a false door):
- step: how far a door moves between two captures;
- hold k: the pose of k captures ago taken for now (what publishing a stale pose does);
- cv k: a constant-velocity prediction over k captures from the two true poses before;
- filter: the tracker's pose filter fed with the true poses plus Gaussian noise (--noise-m per
  axis, --noise-deg; the detector's scatter on the bundled bags is about 0.045 m and 2 deg):
  its published error when measured every capture, and its prediction over 1 and 2 missed ones.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes.doors import pose_filter  # noqa: E402
from guidance_nodes.doors.pose_filter import FilterOptions  # noqa: E402
from guidance_nodes.geometry.floor_frame import invert_transform, transform_points  # noqa: E402
from guidance_nodes.scoring.doors import (  # noqa: E402  (below sys.path.insert)
    MAX_CENTRE_DISTANCE_M,
    MAX_YAW_DIFFERENCE_DEG,
)
from guidance_nodes.sim.cases import CASES  # noqa: E402
from guidance_nodes.sim.generate import build_world, case_stamps  # noqa: E402
from guidance_nodes.sim.truth import footprint_in_world, MAX_DOOR_DISTANCE_M  # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's package, below sys.path.insert)

HALF_FOV_RAD = math.radians(91.0)


def door_tracks(case, rate_hz: float) -> list[np.ndarray]:
    """
    Per door of the case.

    (T, 3) x, y, yaw in user_footprint at rate_hz over the case's walk, NaN where the door is out
    of reach (beyond 8 m or behind the fisheye's field of view).
    """
    world = build_world(case)
    stamps, _ = case_stamps(case)
    count = int((stamps[-1] - stamps[0]) * 1e-9 * rate_hz) + 1
    poses = np.full((len(world.scene.doors), count, 3), np.nan)
    for k in range(count):
        stamp = stamps[0] + int(round(k * 1e9 / rate_hz))
        _T_depth, T_world_footprint = footprint_in_world(world.pose_at(stamp).T_world_depth)
        T = invert_transform(T_world_footprint)
        for i, door in enumerate(world.scene.doors):
            c = transform_points(T, np.array([[door.centre_xy[0], door.centre_xy[1], 0.0]]))[0]
            n = T[:3, :3] @ np.array([math.cos(door.normal_yaw_rad), math.sin(door.normal_yaw_rad),
                                      0.0])
            n = -n if n[:2] @ c[:2] < 0 else n          # x through the door, away from the wearer
            if (
                    math.hypot(c[0], c[1]) <= MAX_DOOR_DISTANCE_M
                    and abs(math.atan2(c[1], c[0])) <= HALF_FOV_RAD):
                poses[i, k] = (c[0], c[1], math.atan2(n[1], n[0]))
    return list(poses)


def _errors(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    return math.hypot(a[0] - b[0], a[1]
                      - b[1]), abs(math.degrees(pose_filter.wrap_angle(a[2] - b[2])))


def prediction_errors(track: np.ndarray, out: dict[str, list]) -> None:
    """Hold and constant-velocity errors of one door's true poses (in place into out)."""
    for k in range(1, len(track)):
        if np.isnan(track[k]).any() or np.isnan(track[k - 1]).any():
            continue
        out.setdefault('step', []).append(_errors(track[k], track[k - 1]))
        for m in (1, 2):
            last, before = k - m, k - m - 1
            if before < 0 or np.isnan(track[last]).any() or np.isnan(track[before]).any():
                continue
            out.setdefault(f'hold {m}', []).append(_errors(track[k], track[last]))
            d = track[last] - track[before]
            d[2] = pose_filter.wrap_angle(d[2])
            out.setdefault(f'cv {m}', []).append(_errors(track[k], track[last] + m * d))


def filter_errors(track: np.ndarray, rate_hz: float, rng: np.random.Generator,
                  noise: tuple[float, float],
                  options: FilterOptions, out: dict[str, list]) -> None:
    """
    Run the pose filter on noisy measurements of one door.

    Its published and predicted errors go into `out`.
    """
    state = None
    step_ns = int(round(1e9 / rate_hz))
    for k, truth in enumerate(track):
        if np.isnan(truth).any():
            state = None
            continue
        stamp = k * step_ns
        if state is not None and k >= 3:
            for m in (1, 2):
                if k + m - 1 < len(track) and not np.isnan(track[k + m - 1]).any():
                    ahead = pose_filter.predict(state, stamp + (m - 1) * step_ns, options)
                    out.setdefault(f'filter, {m} missed', []).append(
                        _errors(track[k + m - 1], (*ahead.xy, ahead.yaw_rad)))
        x, y = truth[:2] + rng.normal(0.0, noise[0], 2)
        yaw = truth[2] + math.radians(rng.normal(0.0, noise[1]))
        out.setdefault('measured', []).append(_errors(truth, np.array([x, y, yaw])))
        if state is None:
            state = pose_filter.start(stamp, x, y, yaw, options)
            continue
        state = pose_filter.update(pose_filter.predict(state, stamp, options), x, y, yaw, options)
        if k >= 3:
            out.setdefault('filter, published',
                           []).append(_errors(truth, np.array([*state.xy, state.yaw_rad])))


def summary(name: str, values: list[tuple[float, float]]) -> str:
    v = np.array(values)
    false = np.mean((v[:, 0] > MAX_CENTRE_DISTANCE_M) | (v[:, 1] > MAX_YAW_DIFFERENCE_DEG))
    m, d = v[:, 0], v[:, 1]
    return (f'  {name:20s} {np.median(m):6.3f} {np.percentile(m, 95):6.3f} {m.max():6.3f} m   '
            f'{np.median(d):5.2f} {np.percentile(d, 95):5.2f} {d.max():5.2f} deg   '
            f'beyond {100 * false:5.1f} %  (n={len(v)})')


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--rates', type=float, nargs='+', default=[3.0, 7.5, 15.0])
    parser.add_argument('--noise-m', type=float, default=0.05)
    parser.add_argument('--noise-deg', type=float, default=2.0)
    args = parser.parse_args(argv)
    cases = [c for c in CASES.values() if build_world(c).scene.doors]
    print(
        f'{len(cases)} simulated cases with doors; per rate: median p95 max of the centre (m) and'
        ' the yaw (deg)')
    for rate in args.rates:
        out: dict[str, list] = {}
        rng = np.random.default_rng(12)
        for case in cases:
            for track in door_tracks(case, rate):
                prediction_errors(track, out)
                filter_errors(track, rate, rng, (args.noise_m, args.noise_deg), FilterOptions(),
                              out)
        print(f'{rate:g} Hz ({1 / rate:.3f} s between captures)')
        for name, values in out.items():
            print(summary(name, values))
    return 0


if __name__ == '__main__':
    sys.exit(main())

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The door tracker on simulated detections at several capture rates.

What it publishes, how often a door gets a second id (a second announcement), how long confirmation
takes, and false doors.

Usage: .venv/bin/python benchmarks/eval_door_tracker.py [--rates 3 7.5 15] [--detect 0.7]
           [--flash 0.05] [--noise-m 0.05] [--noise-deg 2] [--runs 5] [KEY=VALUE ...]

The true door poses come from the simulated door cases' walks (eval_door_motion.door_tracks, in
user_footprint, within 8 m and the fisheye's view). In each capture every such door is verified
with probability --detect, at its true pose plus Gaussian noise; a false door flashes with
probability --flash per capture at a random place within 6 m (never twice at one place). KEY=VALUE
sets a tracker option (gate.distance_m=0.4). Per rate it prints, pooled over cases and --runs
seeds: doors in view per capture found (published and true) before (every verification published)
and after the tracker, false doors published, ids per true door that was published (1 is ideal:
each extra id is a second announcement), true doors sharing one id (a swap), and the confirmation
delay from the first capture in view to the first published (median / max, captures and seconds).
"""

from __future__ import annotations

import argparse
from collections import defaultdict
import math
from pathlib import Path
import statistics
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from eval_door_motion import door_tracks  # noqa: E402
from guidance_nodes.doors.detector import Door, DoorResult  # noqa: E402
from guidance_nodes.doors.tracker import DoorTracker, TrackerOptions  # noqa: E402
from guidance_nodes.options import leaves, with_values  # noqa: E402
from guidance_nodes.scoring.doors import is_match  # noqa: E402
from guidance_nodes.sim.cases import CASES  # noqa: E402
from guidance_nodes.sim.generate import build_world  # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's modules, below sys.path.insert)

FLASH_RANGE_M = 6.0


def _door(x: float, y: float, yaw: float, width_m: float = 0.9) -> Door:
    return Door(centre_xyz=(x, y, 0.0), yaw_rad=yaw, width_m=width_m, height_m=2.05,
                thickness_m=0.12, score=1.0)


def simulated_captures(tracks: list[np.ndarray], rng: np.random.Generator, *, detect: float,
                       flash: float,
                       noise: tuple[float, float]) -> list[tuple[list[np.ndarray], list[Door]]]:
    """
    Per capture.

    The true doors in view (x, y, yaw, key: which door) and the verified doors the detector gives;
    tracks are (T, 4) per door, NaN where out of view.
    """
    out = []
    for k in range(len(tracks[0]) if tracks else 0):
        truth = [t[k] for t in tracks if not np.isnan(t[k]).any()]
        doors = [_door(p[0] + rng.normal(0, noise[0]), p[1] + rng.normal(0, noise[0]),
                       p[2] + math.radians(rng.normal(0, noise[1])), 0.9 + rng.normal(0, 0.03))
                 for p in truth if rng.random() < detect]
        if rng.random() < flash:
            r, bearing = rng.uniform(1.0, FLASH_RANGE_M), rng.uniform(-1.5, 1.5)
            doors.append(_door(r * math.cos(bearing), r * math.sin(bearing),
                               rng.uniform(-math.pi, math.pi)))
        out.append((truth, doors))
    return out


def run_case(captures, rate_hz: float, options: TrackerOptions, totals: dict) -> None:
    """Run the tracker over one case's captures; add its counts into totals."""
    tracker = DoorTracker(options=options)
    step_ns = int(round(1e9 / rate_hz))
    first_in_view: dict[int, int] = {}
    first_published: dict[int, int] = {}
    ids_of: dict[int, set] = defaultdict(set)
    doors_of: dict[int, set] = defaultdict(set)
    for k, (truth, doors) in enumerate(captures):
        published = tracker.update(k * step_ns, DoorResult(doors=doors))
        truths = [_door(*p[:3]).pose_matrix() for p in truth]
        keys = [int(p[3]) for p in truth]
        for key in keys:
            first_in_view.setdefault(key, k)
        totals['in view'] += len(truth)
        totals['found before'] += sum(any(is_match(d.pose_matrix(), t) for d in doors)
                                      for t in truths)
        totals['found after'] += sum(any(is_match(p.door.pose_matrix(), t) for p in published)
                                     for t in truths)
        for p in published:
            hits = [key for key, t in zip(keys, truths) if is_match(p.door.pose_matrix(), t)]
            totals['false after'] += not hits
            for key in hits:
                first_published.setdefault(key, k)
                ids_of[key].add(p.track_id)
                doors_of[p.track_id].add(key)
        totals['false before'] += sum(not any(is_match(d.pose_matrix(), t) for t in truths)
                                      for d in doors)
    for key, k in first_published.items():
        totals['delays'].append(k - first_in_view[key])
    totals['doors'] += len(first_in_view)
    totals['doors published'] += len(first_published)
    totals['extra ids'] += sum(len(ids) - 1 for ids in ids_of.values())
    totals['swaps'] += sum(len(keys) > 1 for keys in doors_of.values())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--rates', type=float, nargs='+', default=[3.0, 7.5, 15.0])
    parser.add_argument('--detect', type=float, default=0.7)
    parser.add_argument('--flash', type=float, default=0.05)
    parser.add_argument('--noise-m', type=float, default=0.05)
    parser.add_argument('--noise-deg', type=float, default=2.0)
    parser.add_argument('--runs', type=int, default=5)
    parser.add_argument('set', nargs='*', help='tracker options, KEY=VALUE')
    args = parser.parse_args(argv)
    kinds = {leaf.path: type(leaf.default) for leaf in leaves(TrackerOptions())}
    values = {}
    for item in args.set:
        key, _eq, value = item.partition('=')
        values[key] = value.lower() == 'true' if kinds[key] is bool else kinds[key](value)
    options = with_values(TrackerOptions(), values)
    cases = [c for c in CASES.values() if build_world(c).scene.doors]
    print(
        f'{len(cases)} simulated cases x {args.runs} runs; verified with p {args.detect}, flash p'
        f' {args.flash}, noise {args.noise_m} m / {args.noise_deg} deg; options'
        f' {values or "defaults"}')
    for rate in args.rates:
        totals: dict = defaultdict(int, delays=[])
        for run in range(args.runs):
            rng = np.random.default_rng([run, int(rate * 10)])
            for case_index, case in enumerate(cases):
                tracks = [np.column_stack([t, np.where(np.isnan(t[:, 0]), np.nan, 1000 * case_index
                                                       + i)])
                          for i, t in enumerate(door_tracks(case, rate))]
                captures = simulated_captures(tracks, rng, detect=args.detect, flash=args.flash,
                                              noise=(args.noise_m, args.noise_deg))
                run_case(captures, rate, options, totals)
        _print(rate, totals)
    return 0


def _print(rate: float, t: dict) -> None:
    delays = t['delays'] or [math.nan]
    share = {k: 100 * t[k] / t['in view'] for k in ('found before', 'found after')}
    print(
        f'{rate:g} Hz: found before {t["found before"]}/{t["in view"]}'
        f' ({share["found before"]:.1f} %), after {t["found after"]} ({share["found after"]:.1f}'
        f' %); false before {t["false before"]}, after {t["false after"]}; doors published'
        f' {t["doors published"]}/{t["doors"]}, extra ids {t["extra ids"]}, swaps {t["swaps"]};'
        f' delay median {statistics.median(delays):.0f} max {max(delays):.0f} captures'
        f' ({statistics.median(delays) / rate:.2f} / {max(delays) / rate:.2f} s)')


if __name__ == '__main__':
    sys.exit(main())

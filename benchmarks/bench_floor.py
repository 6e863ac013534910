#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark and score the two floor stages over the bundled bags' frames.

usage: bench_floor.py [--min-frames 50] [--bags DIR ...] [--no-open3d] [--pictures DIR] [--threads
N]

Runs stage 1 (floor_plane) on every depth frame and stage 2 (floor_expansion) on every fisheye
frame paired with it (exact stamp, else nearest within 0.04 s), looping over the bags until at
least --min-frames fisheye frames were timed. Prints per-stage medians (ms) and frames/s, the
machine's load, the Open3D voxel-grid + segment_plane alternative for comparison, and the floor
scores per case in the form of the paper's Table IV (from the first pass). BLAS runs
single-threaded, as the launcher runs the nodes; --threads sets OpenCV's threads (default: its
own).
"""
from __future__ import annotations

import one_blas_thread  # noqa: F401  (first: before numpy loads)

import argparse  # noqa: I100  (after one_blas_thread, which must come before numpy)
from dataclasses import dataclass
import os
from pathlib import Path
import statistics
import sys
import time

import cv2

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes import paths, topics   # noqa: E402
from guidance_nodes.bag_reading import bag_info, messages   # noqa: E402
from guidance_nodes.floor_drops import DropEdge, find_drops   # noqa: E402
from guidance_nodes.floor_expansion.expander import FloorExpander   # noqa: E402
from guidance_nodes.floor_plane import FloorEstimator, FloorResult   # noqa: E402
from guidance_nodes.floor_plane_options import FloorOptions   # noqa: E402
from guidance_nodes.geometry.camera_models import depth_model   # noqa: E402
from guidance_nodes.rig import load_rig, Rig   # noqa: E402
from guidance_nodes.scoring.floor import (  # noqa: E402  (below sys.path.insert)
    aggregate,
    as_mask,
    score_frame,
    TABLE_HEADER,
    table_row,
)
from guidance_nodes.stamp_pairing import seconds_to_ns, StampCache   # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's packages, below sys.path.insert)

PAIR_TOLERANCE_S = 0.04


@dataclass
class BagFrames:
    name: str
    purpose: str
    rig: Rig
    depth: dict[int, np.ndarray]     # stamp -> metres
    fisheye: dict[int, np.ndarray]   # stamp -> BGR
    truth: dict[int, np.ndarray]     # fisheye stamp -> bool


def read_bag(bag: Path) -> BagFrames:
    from msg_adapters import colour_image_to_bgr, depth_to_metres, image_to_array
    rig = load_rig(bag / 'rig.yaml')
    depth, fisheye, truth = {}, {}, {}
    wanted = {topics.DEPTH_IMAGE, topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED,
              topics.TRUTH_FLOOR_MASK}
    for message in messages(bag, wanted):
        msg, stamp = message.msg, message.stamp_ns
        if message.topic == topics.DEPTH_IMAGE:
            depth[stamp] = depth_to_metres(msg, rig.depth.depth_scale)
        elif message.topic == topics.TRUTH_FLOOR_MASK:
            truth[stamp] = as_mask(image_to_array(msg)).copy()
        else:
            fisheye[stamp] = colour_image_to_bgr(msg)
    purpose = bag_info(bag).custom_data.get('guidance_sim.purpose', '')
    return BagFrames(bag.name, purpose, rig, depth, fisheye, truth)


def is_floor_case(frames: BagFrames) -> bool:
    """Tell the paper's Table IV cases (indoor / outdoor floors), as the simulator names them."""
    return 'Table IV' in frames.purpose or frames.name.startswith(('indoor', 'outdoor'))


def error_picture(bgr: np.ndarray, mask: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Half-size picture: correct floor green, false floor red, missed floor yellow."""
    out = bgr.copy()
    for sel, colour in ((mask & truth, (0, 160, 0)), (mask & ~truth, (0, 0, 230)),
                        (~mask & truth, (0, 220, 220))):
        out[sel] = (0.45 * out[sel] + 0.55 * np.array(colour)).astype(np.uint8)
    return cv2.resize(out, None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA)


def run_pass(frames: BagFrames, timings: dict[str, list[float]], scores: list | None,
             pictures: Path | None = None) -> None:
    """One pass over a bag: stage 1 on every depth frame, stage 2 on every fisheye frame."""
    model = depth_model(frames.rig.depth)
    estimator = FloorEstimator.from_options(model, FloorOptions(), mount=frames.rig.mount)
    expander = FloorExpander(frames.rig)
    results = StampCache[tuple[FloorResult, DropEdge]](seconds_to_ns(PAIR_TOLERANCE_S),
                                                       capacity=64)
    events = sorted([(s, 0) for s in frames.depth] + [(s, 1) for s in frames.fisheye])
    for stamp, kind in events:
        if kind == 0:
            t0, c0 = time.perf_counter(), time.process_time()
            result = estimator.process(frames.depth[stamp], stamp)
            timings['floor_plane'].append((time.perf_counter() - t0) * 1e3)
            timings['floor_plane (cpu)'].append((time.process_time() - c0) * 1e3)
            for stage, ms in result.timings_ms.items():
                timings[f'  plane.{stage}'].append(ms)
            # the drop edge: the floor_plane node runs it after the estimator
            t0 = time.perf_counter()
            drops = find_drops(frames.depth[stamp], model, result.plane,
                               min_range_m=frames.rig.depth.min_range,
                               max_range_m=frames.rig.depth.max_range)
            timings['  plane.drops'].append((time.perf_counter() - t0) * 1e3)
            results.put(stamp, (result, drops))
            continue
        found = results.nearest(stamp)
        result, drops = found[1] if found else (None, None)
        t0, c0 = time.perf_counter(), time.process_time()
        expansion = expander.expand(frames.fisheye[stamp], result.plane if result else None,
                                    result.floor_mask if result else None,
                                    obstacle_points=result.obstacle_points if result else None,
                                    drops=drops)
        timings['floor_expansion'].append((time.perf_counter() - t0) * 1e3)
        timings['floor_expansion (cpu)'].append((time.process_time() - c0) * 1e3)
        for stage, ms in expansion.timings_ms.items():
            timings[f'  expansion.{stage}'].append(ms)
        if scores is not None and stamp in frames.truth:
            scores.append(score_frame(expansion.mask, frames.truth[stamp], a1_m2=expansion.a1_m2,
                                      a2_m2=expansion.a2_m2))
            if pictures is not None and len(scores) in (1, 5):
                cv2.imwrite(str(pictures / f'{frames.name}_{len(scores)}.png'),
                            error_picture(frames.fisheye[stamp], expansion.mask,
                                          frames.truth[stamp]))


def open3d_plane_ms(frames: list[BagFrames], *, voxel_m: float = 0.05) -> list[float]:
    """
    Time the Open3D way of stage 1's search, for comparison.

    Voxel grid + segment_plane (no floor rules).
    """
    try:
        import open3d as o3d
    except ImportError:
        return []
    out = []
    for f in frames:
        model = depth_model(f.rig.depth)
        for depth in f.depth.values():
            t0 = time.perf_counter()
            points = model.backproject(depth).reshape(-1, 3)
            points = points[np.isfinite(points[:, 2])].astype(np.float64)
            cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points)).voxel_down_sample(
                voxel_m
            )
            cloud.segment_plane(distance_threshold=0.03, ransac_n=3, num_iterations=300)
            out.append((time.perf_counter() - t0) * 1e3)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--min-frames', type=int, default=50)
    parser.add_argument('--bags', type=Path, nargs='*')
    parser.add_argument('--no-open3d', action='store_true')
    parser.add_argument('--pictures', type=Path,
                        help='write error pictures (green right, red false, '
                        'yellow missed) of two frames per case here')
    parser.add_argument('--threads', type=int, help="cv2.setNumThreads (default: OpenCV's own)")
    args = parser.parse_args()
    if args.threads is not None:
        cv2.setNumThreads(args.threads)
    bag_dirs = args.bags or sorted(p for p in paths.bags_dir().iterdir()
                                   if (p / 'metadata.yaml').is_file())
    if not bag_dirs:
        print(f'no bags in {paths.bags_dir()}')
        return 1
    load_before = os.getloadavg()
    bags = [read_bag(b) for b in bag_dirs]
    timings: dict[str, list[float]] = {'floor_plane': [], 'floor_plane (cpu)': [],
                                       'floor_expansion': [],
                                       'floor_expansion (cpu)': []}
    timings = _defaulting(timings)
    per_case = {}
    passes = 0
    while passes == 0 or len(timings['floor_expansion']) < args.min_frames:
        for frames in bags:
            scores = [] if passes == 0 else None
            if args.pictures:
                args.pictures.mkdir(parents=True, exist_ok=True)
            run_pass(frames, timings, scores, args.pictures if passes == 0 else None)
            if scores is not None:
                per_case[frames.name] = (aggregate(scores), is_floor_case(frames))
        passes += 1
    o3d_ms = [] if args.no_open3d else open3d_plane_ms(bags)
    load_after = os.getloadavg()

    print(
        f'{len(timings["floor_plane"])} depth frames, {len(timings["floor_expansion"])} fisheye'
        f' frames ({passes} passes over {len(bags)} bags); {os.cpu_count()} cores, load average'
        f' {load_before[0]:.2f} before, {load_after[0]:.2f} after (other work shares this'
        f' machine); OpenCV threads {cv2.getNumThreads()}')
    print(
        'wall-clock ms per frame; (cpu) = CPU time of this process, which the other work inflates'
        ' less')
    print(f'{"stage":28s} {"median ms":>10s} {"p90 ms":>8s} {"frames/s":>9s}')
    for stage, values in timings.items():
        med = statistics.median(values)
        p90 = float(np.percentile(values, 90))
        rate = f'{1e3 / med:9.1f}' if not stage.startswith(' ') and 'cpu' not in stage else ''
        print(f'{stage:28s} {med:10.1f} {p90:8.1f} {rate}')
    if o3d_ms:
        print(f'{"open3d voxel+segment_plane":28s} {statistics.median(o3d_ms):10.1f} '
              f'{float(np.percentile(o3d_ms, 90)):8.1f}   (search only, without the floor rules)')
    print()
    print(
        "Floor extraction per case (the paper's Table IV form; means over the frames of a case)"
    )
    print(TABLE_HEADER)
    for name, (score, _floor) in per_case.items():
        print(table_row(name, score))
    floor = [s for s, is_floor in per_case.values() if is_floor]
    if floor:
        print(
            f'floor cases: {len(floor)}, mean P {np.mean([s.precision for s in floor]):.3f}, mean'
            f' R {np.mean([s.recall for s in floor]):.3f}, lowest P'
            f' {min(s.precision for s in floor):.3f}')
    return 0


def _defaulting(d: dict[str, list[float]]) -> dict[str, list[float]]:
    from collections import defaultdict
    out: dict[str, list[float]] = defaultdict(list)
    out.update(d)
    return out


if __name__ == '__main__':
    sys.exit(main())

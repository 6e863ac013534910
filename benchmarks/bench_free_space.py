#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Free-space grid, scan and sectors: per-stage medians over many frames.

usage: .venv/bin/python benchmarks/bench_free_space.py [--frames N] [--rig FILE]

Frames are a synthetic walk: the default rig 1.3 m above a room floor whose far wall moves,
with the plane tilting a little each frame (so no per-plane cache can help) and a cloud of
depth obstacle points. Prints the median and 90th percentile ms of each stage and frames/s.
"""
from __future__ import annotations

import argparse
import math
import os
import statistics
import time

from guidance_nodes import paths
from guidance_nodes.free_space import compute_free_space
from guidance_nodes.free_space import GridSpec
from guidance_nodes.free_space import prepare_tables
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.rig import load_rig
from guidance_nodes.sectors import sector_free_distances
from guidance_nodes.voice_command import VoiceCommander
import numpy as np


def plane_at(k: int) -> FloorPlane:
    pitch = math.radians(45 + 3 * math.sin(k / 7))
    roll = math.radians(2 * math.sin(k / 5))
    n = np.array([math.sin(roll), -math.cos(pitch), -math.sin(pitch)])
    return FloorPlane(n / np.linalg.norm(n), 1.3 + 0.02 * math.sin(k / 3))


def floor_mask(rig, model, plane: FloorPlane, far_m: float) -> np.ndarray:
    """mono8 fisheye mask of a room floor 4 m wide reaching far_m ahead."""
    T = invert_transform(rig.T_fisheye_depth @ footprint_transform(plane))
    rays, valid = model.pixel_rays()
    d = rays.reshape(-1, 3).astype(np.float64) @ T[:3, :3].T
    down = valid.ravel() & (d[:, 2] < -1e-6)
    t = -T[2, 3] / np.where(down, d[:, 2], -1.0)
    x, y = T[0, 3] + t * d[:, 0], T[1, 3] + t * d[:, 1]
    floor = down & (x < far_m) & (np.abs(y) < 2.0)
    return np.where(floor, 255, 0).astype(np.uint8).reshape(model.height, model.width)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--frames', type=int, default=60)
    parser.add_argument('--rig', default=str(paths.default_rig_file()))
    args = parser.parse_args()
    rig = load_rig(args.rig)
    model = fisheye_model(rig.fisheye)
    spec = GridSpec()
    started = time.perf_counter()
    prepare_tables(model, spec)
    sector_free_distances(np.zeros(spec.shape, np.int8), spec.resolution_m, spec.origin_xy)
    print(
        f'start-up tables: {(time.perf_counter() - started) * 1e3:.0f} ms (once per model and'
        ' grid)')
    inputs = []
    rng = np.random.default_rng(1)
    for k in range(args.frames):   # inputs prepared outside the timed loop
        plane = plane_at(k)
        obstacles_fp = np.column_stack([rng.uniform(1, 3, 3000), rng.uniform(-1, 1, 3000),
                                        rng.uniform(0.1, 1, 3000)])
        inputs.append((floor_mask(rig, model, plane, 6.0 + 8.0 * (k % 10) / 10), plane,
                       transform_points(footprint_transform(plane), obstacles_fp)))
    commander = VoiceCommander()
    times = {'grid + scan': [], 'sectors': [], 'voice': [], 'total': []}
    cpu_ms = []
    for k, (mask, plane, obstacles) in enumerate(inputs):
        c0 = time.process_time()
        t0 = time.perf_counter()
        result = compute_free_space(mask, plane, rig.T_fisheye_depth, model, obstacles, spec)
        t1 = time.perf_counter()
        distances = sector_free_distances(result.cells, spec.resolution_m, spec.origin_xy)
        t2 = time.perf_counter()
        commander.update(distances, k * 33_000_000)
        t3 = time.perf_counter()
        cpu_ms.append((time.process_time() - c0) * 1e3)
        for name, dt in (('grid + scan', t1 - t0), ('sectors', t2 - t1), ('voice', t3 - t2),
                         ('total', t3 - t0)):
            times[name].append(dt * 1e3)
    print(
        f'{args.frames} frames, grid {spec.shape[1]}x{spec.shape[0]} cells at {spec.resolution_m}'
        f' m, fisheye {model.width}x{model.height}')
    for name, ms in times.items():
        p90 = sorted(ms)[int(0.9 * (len(ms) - 1))]
        print(f'  {name:12s} median {statistics.median(ms):6.2f} ms   p90 {p90:6.2f} ms')
    print(f'  frames/s (median total): {1e3 / statistics.median(times["total"]):.1f}')
    print(f'  CPU time per frame (all threads, median): {statistics.median(cpu_ms):.2f} ms')
    print(f'  load average while running: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores '
          '(wall times grow with other work on the machine)')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())

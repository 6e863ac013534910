# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Medians of msg_adapters conversions (ms) for the graph's big messages, rclpy and rosbags.

    .venv/bin/python benchmarks/bench_adapters.py [--reps 50]

Also times the naive ways the adapters avoid (bytes through Image's constructor, which copies twice
more; a memoryview, checked element by element), so the fast path's gain is visible. The machine
may be shared: read the figures as indicative.
"""
from __future__ import annotations

import argparse
import array
import statistics
import time
from typing import Callable

from msg_adapters import array_to_image
from msg_adapters import cloud_field
from msg_adapters import cloud_to_points
from msg_adapters import depth_to_metres
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import points_to_cloud
from msg_adapters import RCLPY
from msg_adapters import ROSBAGS
import numpy as np
from rclpy.serialization import serialize_message


def median_ms(fn: Callable[[], object], reps: int) -> float:
    fn()   # warm-up (imports, caches)
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


def row(label: str, ms: float, nbytes: int | None = None) -> None:
    rate = f'{nbytes / ms / 1e6:8.2f} GB/s' if nbytes else ''
    print(f'  {label:<52s} {ms:9.3f} ms  {rate}')


def bench_images(reps: int) -> None:
    rng = np.random.default_rng(0)
    cases = {'1280x960 bgr8': (rng.integers(0, 256, (960, 1280, 3)).astype(np.uint8), 'bgr8'),
             '640x480 16UC1': (rng.integers(0, 4000, (480, 640)).astype(np.uint16), '16UC1')}
    for name, (arr, encoding) in cases.items():
        print(f'Image {name} ({arr.nbytes / 1e6:.2f} MB)')
        for types in (RCLPY, ROSBAGS):
            header = make_header(1, 'frame', types=types)
            msg = array_to_image(arr, encoding, header, types=types)
            row(f'{types.name}: array_to_image', median_ms(
                lambda: array_to_image(arr, encoding, header, types=types), reps), arr.nbytes)
            row(f'{types.name}: image_to_array (view)', median_ms(lambda: image_to_array(msg),
                                                                  reps))
            row(f'{types.name}: image_to_array + copy', median_ms(
                lambda: np.array(image_to_array(msg)), reps), arr.nbytes)
        if encoding == '16UC1':
            msg = array_to_image(arr, encoding, make_header(1, 'd'))
            row('rclpy: depth_to_metres', median_ms(lambda: depth_to_metres(msg, 0.001), reps))
        msg = array_to_image(arr, encoding, make_header(1, 'frame'))
        row('rclpy: serialize_message (for reference)', median_ms(lambda: serialize_message(msg),
                                                                  reps))
        from sensor_msgs.msg import Image
        height, width = arr.shape[:2]
        step = arr.nbytes // height
        row('naive: Image(..., data=array.array(arr.tobytes()))', median_ms(
            lambda: Image(height=height, width=width, encoding=encoding, step=step,
                          data=array.array('B', arr.tobytes())), reps))
        slow = Image()
        row('naive: msg.data = memoryview(arr)', median_ms(
            lambda: setattr(slow, 'data', memoryview(arr.reshape(-1).view(np.uint8))),
            min(reps, 5)))


def bench_cloud(reps: int) -> None:
    rng = np.random.default_rng(1)
    points = rng.normal(size=(50_000, 3)).astype(np.float32)
    extra = {'intensity': rng.random(50_000).astype(np.float32)}
    print(f'PointCloud2 50k points ({points.nbytes / 1e6:.2f} MB xyz)')
    for types in (RCLPY, ROSBAGS):
        header = make_header(1, 'frame', types=types)
        msg = points_to_cloud(points, header, types=types)
        msg_extra = points_to_cloud(points, header, fields=extra, types=types)
        row(f'{types.name}: points_to_cloud xyz', median_ms(
            lambda: points_to_cloud(points, header, types=types), reps), points.nbytes)
        row(f'{types.name}: points_to_cloud xyz + intensity', median_ms(
            lambda: points_to_cloud(points, header, fields=extra, types=types), reps))
        row(f'{types.name}: cloud_to_points xyz', median_ms(lambda: cloud_to_points(msg), reps),
            points.nbytes)
        row(f'{types.name}: cloud_to_points + cloud_field (xyzi)', median_ms(
            lambda: (cloud_to_points(msg_extra), cloud_field(msg_extra, 'intensity')), reps))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--reps', type=int, default=50, help='repetitions per measure (median)')
    args = parser.parse_args()
    print(f'msg_adapters benchmark: medians over {args.reps} repetitions')
    bench_images(args.reps)
    bench_cloud(args.reps)


if __name__ == '__main__':
    main()

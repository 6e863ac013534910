#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Frames lost between processes: the sensor inputs' best-effort subscription against a reliable one.

    .venv/bin/python benchmarks/bench_sensor_qos.py [--frames N] [--rate HZ] [--depth-rate HZ]

A child process subscribes as the graph's nodes do (ros_support.sensor_inputs.sensor_qos: best
effort, keep last 10; and, for comparison, reliable keep last 10, what the inputs were before) to a
1280x960 bgr8 fisheye stream and a 640x480 16UC1 depth stream, and counts what its callbacks take.
This process publishes them at the camera rates, first reliable (the drivers here, the bag player),
then best effort (a third-party driver's SensorDataQoS). Printed per pairing: frames taken of
frames sent, how many of the lost ones were sent in the stream's first second (a best-effort writer
that matched the reader before the reader matched it: discovery, not transport), and the median
one-way latency. The machine may be shared with other work: the figures are of this run.
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import subprocess
import sys
import threading
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from guidance_nodes.ros_support.dds_isolation import isolate_dds  # noqa: E402
from guidance_nodes.ros_support.transport import ensure_transport_profile  # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's package, below sys.path.insert)

STREAMS = {'fisheye': ((960, 1280, 3), 'bgr8'), 'depth': ((480, 640), '16UC1')}
SUBSCRIBERS = ('best_effort', 'reliable')


def _qos(kind: str):
    from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from guidance_nodes.ros_support.sensor_inputs import sensor_qos
    return {'best_effort': sensor_qos(10),
            'reliable': QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
            'sensor_data': qos_profile_sensor_data}[kind]


def child_main() -> int:
    """
    Subscribe to every stream with both subscriber kinds.

    At stdin's EOF print what was taken (JSON).
    """
    import rclpy
    from sensor_msgs.msg import Image
    from msg_adapters import stamp_to_ns
    rclpy.init()
    node = rclpy.create_node('bench_sensor_qos_sink')
    taken: dict[str, list[tuple[int, float]]] = {}
    for stream in STREAMS:
        for kind in SUBSCRIBERS:
            key = f'{stream}/{kind}'
            taken[key] = []
            node.create_subscription(
                Image, f'/bench_qos/{stream}',
                lambda m, k=key: taken[k].append((stamp_to_ns(m.header.stamp), time.time())),
                _qos(kind))
    done = threading.Event()    # the parent closes our stdin when it has sent everything
    threading.Thread(target=lambda: (sys.stdin.read(), done.set()), daemon=True).start()
    print('ready', flush=True)
    while not done.is_set():
        rclpy.spin_once(node, timeout_sec=0.05)
    print(json.dumps(taken), flush=True)
    rclpy.try_shutdown()
    return 0


def publish(node, executor, publisher_kind: str, frames: int,
            rates: dict[str, float]) -> dict[str, dict[int, float]]:
    """
    Publish `frames` fisheye frames (and depth frames at its rate).

    {stream: {stamp: wall time sent}}.
    """
    from sensor_msgs.msg import Image
    from msg_adapters import array_to_image, make_header
    pubs = {s: node.create_publisher(Image, f'/bench_qos/{s}', _qos(publisher_kind))
            for s in STREAMS}
    # a reliable reader refuses best effort
    readers = len(SUBSCRIBERS) if publisher_kind == 'reliable' else 1
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(p.get_subscription_count() < readers
                                              for p in pubs.values()):
        executor.spin_once(timeout_sec=0.05)
    rng = np.random.default_rng(0)
    images = {s: rng.integers(0, 255, shape).astype(np.uint8 if enc == 'bgr8' else np.uint16)
              for s, (shape, enc) in STREAMS.items()}
    sent: dict[str, dict[int, float]] = {s: {} for s in STREAMS}
    duration_s = frames / rates['fisheye']
    start = time.monotonic()
    next_due = {s: start for s in STREAMS}
    base_ns = time.time_ns()
    while time.monotonic() - start < duration_s:
        now = time.monotonic()
        for s, due in next_due.items():
            if now >= due:
                stamp = base_ns + int((due - start) * 1e9)
                pubs[s].publish(array_to_image(images[s], STREAMS[s][1],
                                               make_header(stamp, 'bench')))
                sent[s][stamp] = time.time()
                next_due[s] = due + 1.0 / rates[s]
        executor.spin_once(timeout_sec=max(0.0, min(next_due.values()) - time.monotonic()))
    end = time.monotonic() + 2.0      # let the last frames arrive
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    for p in pubs.values():
        node.destroy_publisher(p)
    return sent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--child', action='store_true', help=argparse.SUPPRESS)
    parser.add_argument('--frames', type=int, default=300,
                        help='fisheye frames per publisher kind (default 300)')
    parser.add_argument('--rate', type=float, default=15.0, help='fisheye rate (Hz, default 15)')
    parser.add_argument('--depth-rate', type=float, default=30.0,
                        help='depth rate (Hz, default 30)')
    args = parser.parse_args()
    if args.child:
        return child_main()
    isolate_dds()
    ensure_transport_profile()
    print(f'machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at start')
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    results = {}
    for publisher_kind in ('reliable', 'sensor_data'):
        child = subprocess.Popen([sys.executable, __file__, '--child'], stdin=subprocess.PIPE,
                                 stdout=subprocess.PIPE,
                                 text=True, env=dict(os.environ))
        assert child.stdout.readline().strip() == 'ready'
        rclpy.init()
        node = rclpy.create_node('bench_sensor_qos_source')
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        sent = publish(node, executor, publisher_kind, args.frames, {'fisheye': args.rate,
                                                                     'depth': args.depth_rate})
        node.destroy_node()
        rclpy.try_shutdown()
        child.stdin.close()
        taken = json.loads(child.stdout.readline())
        child.wait(timeout=30)
        for key, got in taken.items():
            stream, kind = key.split('/')
            if publisher_kind == 'sensor_data' and kind == 'reliable':
                continue   # incompatible: a reliable reader never matches a best-effort writer
            latency = [t - sent[stream][s] for s, t in got if s in sent[stream]]
            stamps = sorted(sent[stream])
            lost = sorted(set(stamps) - {s for s, _ in got})
            # still matching when the stream began
            early = sum(1 for s in lost if s - stamps[0] < 1e9)
            results[publisher_kind, stream, kind] = (
                len(stamps) - len(lost), len(stamps), early,
                1e3 * float(np.median(latency)) if latency else float('nan'),)
    print(
        f'{"publisher":12s} {"stream":8s} {"subscription":13s} {"taken / sent":>13s}'
        f' {"lost in 1st s":>14s} {"median ms":>10s}')
    for (pub, stream, kind), (got, sent_n, early, med) in results.items():
        print(f'{pub:12s} {stream:8s} {kind:13s} {got:>6d} / {sent_n:<5d} {early:14d} {med:10.1f}')
    print(f'load average {os.getloadavg()[0]:.1f} at the end')
    return 0


if __name__ == '__main__':
    sys.exit(main())

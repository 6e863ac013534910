# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test-only peers of test_dds_exchange.py: two nodes, each its own process, exchanging over DDS.

    python dds_peers.py send --seed N             publish the payload until the receiver acks it
    python dds_peers.py receive --seed N --out F  take one of each message, save the arrays
                                                  to F (.npz)

The payload (payload(seed)) is a 1280x960 bgr8 image, a 640x480 16UC1 depth image and a 50k
point cloud with an intensity field, all random so that any corruption shows. Both sides go
through msg_adapters with rclpy messages; the sender waits for discovery by polling
subscription counts. Exit codes: 0 done, 2 timed out (a message says which step).
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # the repository, for a bare run

from guidance_nodes.ros_support.qos import STREAM_QOS  # noqa: E402
from msg_adapters import (  # noqa: E402  (below sys.path.insert)
    array_to_image, cloud_field, cloud_to_points, image_to_array, make_header, points_to_cloud,
    stamp_to_ns)
import numpy as np  # noqa: E402  (sorted after the checkout's packages, below sys.path.insert)
import rclpy  # noqa: E402
from rclpy.node import Node  # noqa: E402
from sensor_msgs.msg import Image, PointCloud2  # noqa: E402
from std_msgs.msg import String  # noqa: E402

COLOUR_TOPIC, DEPTH_TOPIC, CLOUD_TOPIC, ACK_TOPIC = (
    '/dds_test/colour', '/dds_test/depth', '/dds_test/cloud', '/dds_test/ack')
STAMP_NS = 1_700_000_000_123_456_789
TIMEOUT_S = 20.0


def payload(seed: int) -> dict[str, np.ndarray]:
    """Return the arrays both sides agree on."""
    rng = np.random.default_rng(seed)
    return {'colour': rng.integers(0, 256, (960, 1280, 3)).astype(np.uint8),
            'depth': rng.integers(0, 65536, (480, 640)).astype(np.uint16),
            'points': rng.normal(size=(50_000, 3)).astype(np.float32),
            'intensity': rng.random(50_000).astype(np.float32)}


def send(seed: int) -> int:
    data = payload(seed)
    node = Node('dds_sender')
    pubs = {COLOUR_TOPIC: node.create_publisher(Image, COLOUR_TOPIC, STREAM_QOS),
            DEPTH_TOPIC: node.create_publisher(Image, DEPTH_TOPIC, STREAM_QOS),
            CLOUD_TOPIC: node.create_publisher(PointCloud2, CLOUD_TOPIC, STREAM_QOS)}
    acked = []
    node.create_subscription(String, ACK_TOPIC, lambda m: acked.append(m.data), STREAM_QOS)
    messages = {COLOUR_TOPIC: array_to_image(data['colour'], 'bgr8',
                                             make_header(STAMP_NS, 'fisheye_optical_frame')),
                DEPTH_TOPIC: array_to_image(data['depth'], '16UC1',
                                            make_header(STAMP_NS, 'camera_depth_optical_frame')),
                CLOUD_TOPIC: points_to_cloud(data['points'],
                                             make_header(STAMP_NS, 'camera_depth_optical_frame'),
                                             fields={'intensity': data['intensity']})}
    deadline = time.monotonic() + TIMEOUT_S
    while any(p.get_subscription_count() == 0 for p in pubs.values()):   # discovery
        if time.monotonic() > deadline:
            print('sender: no subscriber discovered', file=sys.stderr)
            return 2
        rclpy.spin_once(node, timeout_sec=0.05)
    next_send = 0.0
    while not acked:
        now = time.monotonic()
        if now > deadline:
            print('sender: no acknowledgement from the receiver', file=sys.stderr)
            return 2
        if now >= next_send:    # resend now and then: robust to a subscriber that matched late
            for topic, msg in messages.items():
                pubs[topic].publish(msg)
            next_send = now + 1.0
        rclpy.spin_once(node, timeout_sec=0.05)
    print(f'sender: acknowledged ({acked[0]})', flush=True)
    return 0


def receive(out: Path) -> int:
    node = Node('dds_receiver')
    got: dict[str, object] = {}
    for topic, cls in ((COLOUR_TOPIC, Image), (DEPTH_TOPIC, Image), (CLOUD_TOPIC, PointCloud2)):
        node.create_subscription(cls, topic, lambda m, t=topic: got.setdefault(t, m), STREAM_QOS)
    ack = node.create_publisher(String, ACK_TOPIC, STREAM_QOS)
    deadline = time.monotonic() + TIMEOUT_S
    while len(got) < 3:
        if time.monotonic() > deadline:
            print(f'receiver: got only {sorted(got)}', file=sys.stderr)
            return 2
        rclpy.spin_once(node, timeout_sec=0.05)
    colour, depth, cloud = got[COLOUR_TOPIC], got[DEPTH_TOPIC], got[CLOUD_TOPIC]
    np.savez(out, colour=image_to_array(colour), depth=image_to_array(depth),
             points=cloud_to_points(cloud), intensity=cloud_field(cloud, 'intensity'),
             stamps=np.array([stamp_to_ns(m.header.stamp) for m in (colour, depth, cloud)],
                             np.int64),
             frames=np.array([m.header.frame_id for m in (colour, depth, cloud)]),
             encodings=np.array([colour.encoding, depth.encoding]))
    # Acknowledge until the sender has seen it: it exits then, and its subscription goes away.
    ack_deadline, matched = time.monotonic() + TIMEOUT_S, False
    while time.monotonic() < ack_deadline:
        if ack.get_subscription_count() > 0:
            matched = True
            ack.publish(String(data='received 3 messages'))
        elif matched:
            break
        rclpy.spin_once(node, timeout_sec=0.2)
    print('receiver: done', flush=True)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('role', choices=('send', 'receive'))
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--out', type=Path)
    args = parser.parse_args(argv)
    rclpy.init()
    try:
        return send(args.seed) if args.role == 'send' else receive(args.out)
    finally:
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())

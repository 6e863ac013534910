# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A subscriber process for the driver tests.

Records a driver's images, camera infos and diagnostics.

    python driver_probe.py --out R.pkl --ready R.ready --image-topic /depth/image_raw
        --info-topic /depth/camera_info --node depth_bridge --expect 8 --timeout 30

Touches --ready once the image and info publishers are matched, collects until --expect images
arrived (then --linger seconds more for diagnostics; with --until-rejected N, until an ERROR
status counts N rejected frames) or --timeout, and pickles what it got.
"""
from __future__ import annotations

import argparse
from pathlib import Path
import pickle
import time

from diagnostic_msgs.msg import DiagnosticArray
import rclpy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import CameraInfo
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image


def _stamp(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def main() -> int:
    parser = argparse.ArgumentParser()
    for name in ('--out', '--ready', '--image-topic', '--info-topic', '--node'):
        parser.add_argument(name, required=True)
    parser.add_argument('--expect', type=int, required=True)
    parser.add_argument('--timeout', type=float, required=True)
    parser.add_argument('--linger', type=float, default=0.5)
    parser.add_argument('--until-rejected', type=int, default=0)
    parser.add_argument('--compressed', action='store_true')
    args = parser.parse_args()
    got = {'images': [], 'infos': [], 'diagnostics': []}
    rclpy.init()
    node = rclpy.create_node('driver_probe')
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                     reliability=ReliabilityPolicy.RELIABLE)

    def on_image(msg) -> None:
        record = {'stamp_ns': _stamp(msg.header), 'frame_id': msg.header.frame_id,
                  'recv_s': time.time(), 'data': bytes(msg.data)}
        if args.compressed:
            record.update(format=msg.format)
        else:
            record.update(encoding=msg.encoding, height=msg.height, width=msg.width, step=msg.step,
                          is_bigendian=msg.is_bigendian)
        got['images'].append(record)

    def on_info(msg: CameraInfo) -> None:
        got['infos'].append({'stamp_ns': _stamp(msg.header), 'frame_id': msg.header.frame_id,
                             'width': msg.width, 'height': msg.height,
                             'distortion_model': msg.distortion_model,
                             'd': list(msg.d), 'k': list(msg.k), 'p': list(msg.p),
                             'recv_s': time.time()})

    def on_diagnostics(msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.hardware_id == args.node:
                got['diagnostics'].append({
                    'recv_s': time.time(),
                    'level': int.from_bytes(status.level, 'little')
                    if isinstance(status.level, bytes) else int(status.level),
                    'message': status.message, 'name': status.name,
                    'values': {kv.key: kv.value for kv in status.values}})

    image_sub = node.create_subscription(CompressedImage if args.compressed else Image,
                                         args.image_topic,
                                         on_image, qos)
    info_sub = node.create_subscription(CameraInfo, args.info_topic, on_info, qos)
    node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, qos)
    deadline = time.monotonic() + args.timeout
    ready = False
    done_at = None
    try:
        while time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
            if not ready and image_sub.get_publisher_count() and info_sub.get_publisher_count():
                Path(args.ready).touch()
                ready = True
            if ready and done_at is None and len(got['images']) >= args.expect:
                done_at = time.monotonic()
            if args.until_rejected:
                if done_at is not None and any(d['level'] == 2
                                               and int(d['values'].get('rejected', 0))
                                               >= args.until_rejected for d in got['diagnostics']):
                    break
            elif done_at is not None and time.monotonic() - done_at >= args.linger:
                break
    finally:
        with open(args.out, 'wb') as handle:
            pickle.dump(got, handle)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    raise SystemExit(main())

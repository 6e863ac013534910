# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The overlay node's work per capture over the bundled bags: ms per stage and in total (medians).

Usage: .venv/bin/python benchmarks/bench_overlay.py [--scale S ...] [--floor truth|pipeline]
                                                    [--floor-cache DIR] [--threads N] [--repeat N]
                                                    [--picture PNG] [BAG ...]

Per capture it does what the overlay node does in _draw: take the CDR bytes of the fisheye image
(/fisheye/image_raw/compressed, JPEG 1280x960), the floor mask, the plane, the doors (the bag's
true doors as a /doors/markers MarkerArray, 0.9 m x 2.0 m each) and the sectors
(/ground_truth/sectors) as rclpy takes them off DDS (deserialize), decode the image at the
picture's size (reduced JPEG decoding), draw the picture and build and serialize the bgr8 Image
(what publish does), with the node's malloc settings (keep_freed_image_memory). It prints, per
output scale, the median CPU ms of the whole work and the median wall ms of each stage over
every capture of the bags (default: all bundled bags), and the load average (the machine is
shared). --picture writes one picture per scale (the bag's middle capture) to look at.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path
import statistics
import sys
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'benchmarks'))

from bench_doors import bag_rig, Capture, lap_ms, machine_load, read_captures  # noqa: E402
import cv2  # noqa: E402  (sorted with the checkout's modules, below sys.path.insert)
from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.geometry.camera_models import fisheye_model  # noqa: E402
from guidance_nodes.overlay import OverlayOptions, render_overlay  # noqa: E402
from guidance_nodes.rig import Rig  # noqa: E402
import numpy as np  # noqa: E402  (sorted with the checkout's modules, below sys.path.insert)

STAGES = ('receive', 'decode', 'inputs', 'render', 'publish')


class OverlayNodeWork:
    """What the overlay node does per capture (see its _draw), stage by stage."""

    def __init__(self, rig: Rig, scale: float) -> None:
        from guidance_nodes.nodes.overlay_node import decode_reduction, picture_size
        self.rig = rig
        self.model = fisheye_model(rig.fisheye)
        self.size = picture_size(self.model.width, self.model.height, scale)
        self.reduction = decode_reduction(self.model.width, self.model.height, self.size)
        self.options = OverlayOptions()

    def run(self, capture: Capture, doors: bytes, stages: dict[str, float]) -> np.ndarray:
        from geometry_msgs.msg import TransformStamped
        from visualization_msgs.msg import MarkerArray
        from rclpy.serialization import deserialize_message, serialize_message
        from sensor_msgs.msg import Image, LaserScan
        from guidance_nodes.nodes.overlay_node import door_boxes, picture_bgr
        from msg_adapters import array_to_image, image_to_array, make_header, scan_to_ranges
        from guidance_nodes.plane_message import transform_to_floor_plane
        t = time.perf_counter()
        image_msg = deserialize_message(*capture.image)
        mask_msg = deserialize_message(capture.mask, Image)
        plane_msg = deserialize_message(capture.plane, TransformStamped) if capture.plane else None
        sectors_msg = deserialize_message(capture.sectors, LaserScan) if capture.sectors else None
        doors_msg = deserialize_message(doors, MarkerArray)
        t = lap_ms(stages, 'receive', t)
        bgr = picture_bgr(image_msg, self.size, self.reduction)
        t = lap_ms(stages, 'decode', t)
        mask = image_to_array(mask_msg)
        plane = transform_to_floor_plane(plane_msg) if plane_msg else None
        sectors = scan_to_ranges(sectors_msg) if sectors_msg else [20.0] * 5
        door_list = door_boxes(doors_msg)
        t = lap_ms(stages, 'inputs', t)
        picture = render_overlay(bgr, self.model, self.rig.T_fisheye_depth, floor_mask=mask,
                                 plane=plane,
                                 sector_distances_m=sectors, doors=door_list,
                                 command='Front 7',
                                 options=self.options)
        t = lap_ms(stages, 'render', t)
        serialize_message(array_to_image(picture, 'bgr8', make_header(capture.stamp_ns,
                                                                      self.rig.fisheye.frame_id)))
        lap_ms(stages, 'publish', t)
        return picture


def doors_message(capture: Capture) -> bytes:
    """Return the capture's true doors (0.9 m x 2.0 m) as /doors/markers MarkerArray CDR bytes."""
    from rclpy.serialization import serialize_message
    from guidance_nodes.doors.detector import Door
    from guidance_nodes.nodes.door_detection_node import door_markers
    from msg_adapters import make_header

    doors = [Door(tuple(T[:3, 3]), math.atan2(T[1, 0], T[0, 0]), 0.9, 2.0, 0.1, 1.0)
             for T in capture.truth]
    return serialize_message(door_markers(doors, make_header(capture.stamp_ns,
                                                             topics.FOOTPRINT_FRAME)))


def bench_scale(bags: list[tuple[Path, Rig, list[Capture]]], scale: float, *, repeat: int,
                picture: Path | None) -> tuple[list[float], list[dict], tuple[int, int]]:
    """CPU ms per capture and the stages' wall ms, over every capture of the bags."""
    cpu_ms, rows, size = [], [], (0, 0)
    for k, (bag, rig, captures) in enumerate(bags):
        work = OverlayNodeWork(rig, scale)
        size = work.size
        for i, capture in enumerate(captures):
            doors = doors_message(capture)
            for _ in range(repeat):
                stages: dict[str, float] = {}
                c0 = time.process_time()
                out = work.run(capture, doors, stages)
                cpu_ms.append((time.process_time() - c0) * 1e3)
                rows.append(stages)
            if picture is not None and k == 0 and i == len(captures) // 2:
                path = picture.with_name(f'{picture.stem}_{scale:g}{picture.suffix or ".png"}')
                cv2.imwrite(str(path), out)
    return cpu_ms, rows, size


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('bags', nargs='*', type=Path,
                        help='bag folders (default: every bundled bag)')
    parser.add_argument('--scale', type=float, nargs='+', default=[0.5, 1.0],
                        help='output scales to time')
    parser.add_argument('--floor', choices=('truth', 'pipeline'), default='truth')
    parser.add_argument('--floor-cache', type=Path, default=None)
    parser.add_argument('--threads', type=int, default=1, help='cv2.setNumThreads (nodes: 1)')
    parser.add_argument('--repeat', type=int, default=1, help='node runs per capture')
    parser.add_argument('--picture', type=Path, default=None,
                        help='write one picture per scale (PNG)')
    args = parser.parse_args(argv)
    bag_dirs = args.bags or sorted(p for p in paths.bags_dir().iterdir()
                                   if (p / 'metadata.yaml').is_file())
    cv2.setNumThreads(args.threads)
    from guidance_nodes.ros_support.process_memory import keep_freed_image_memory
    kept = keep_freed_image_memory()   # as run_node does for every node
    bags = []
    for bag in bag_dirs:
        rig = bag_rig(bag)
        bags.append((bag, rig, read_captures(bag, rig, floor=args.floor,
                                             floor_cache=args.floor_cache)))
    frames = sum(len(c) for *_x, c in bags) * args.repeat
    print(
        f'overlay node work per capture over {len(bags)} bags, {frames} captures; cv2 threads'
        f' {cv2.getNumThreads()}; freed memory kept: {kept}; shared machine ({machine_load()} at'
        ' start)')
    for scale in args.scale:
        cpu_ms, rows, size = bench_scale(bags, scale, repeat=args.repeat, picture=args.picture)
        stages = ' '.join(f'{n} {statistics.median(r.get(n, 0.0) for r in rows):.2f}'
                          for n in STAGES)
        total = statistics.median(sum(r.values()) for r in rows)
        print(f'scale {scale:g} ({size[0]}x{size[1]}): cpu ms {statistics.median(cpu_ms):.2f} '
              f'(wall total {total:.2f}); stages (median wall ms): {stages}')
    print(f'{machine_load()} at end')
    return 0


if __name__ == '__main__':
    sys.exit(main())

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A bag's fisheye captures as door_detection receives them, for running the detector offline.

    captures = read_captures(bag, rig, floor='recorded', recording=out_bag)

Each Capture holds CDR bytes as they come off DDS (the fisheye image, the floor mask, the
plane) and the true doors in view. The floor the detector is given is one of:
- 'truth': the bag's /ground_truth/fisheye_floor_mask and /ground_truth/floor_plane;
- 'pipeline': floor_plane and floor_expansion run here on the depth and fisheye frames (kept in
  floor_cache/<bag>.npz when given, so that runs compare on the same inputs);
- 'recorded': the /floor/expanded_mask and /floor/plane a replay of the whole graph recorded
  (what door_detection was given in that run).
benchmarks/bench_doors.py times the node on these; scoring/door_table.py scores the detector's
hypothesis kinds on them (the demo's Table III).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import messages
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import Rig
from guidance_nodes.scoring.case import stamp_cache
from guidance_nodes.scoring.doors import read_truth_doors
from guidance_nodes.sim.bag_writer import TRUTH_FLOOR_PLANE
import numpy as np

FLOORS = ('truth', 'pipeline', 'recorded')


@dataclass
class Capture:
    """One fisheye capture's inputs as the nodes receive them: CDR bytes and their rclpy type."""

    stamp_ns: int
    image: tuple[bytes, type]            # the fisheye image (CompressedImage or Image)
    mask: bytes                          # sensor_msgs/Image mono8 floor mask (truth or expanded)
    plane: bytes | None                  # geometry_msgs/TransformStamped depth -> user_footprint
    truth: list[np.ndarray]              # true door poses in view (4x4)
    sectors: bytes | None = None         # sensor_msgs/LaserScan /ground_truth/sectors (overlay)


def bag_rig(bag: Path) -> Rig:
    """Load the rig.yaml beside the bag, else the default rig."""
    return (
        load_rig(bag / 'rig.yaml') if (bag / 'rig.yaml').is_file()
        else load_rig(paths.default_rig_file()))


def nearest_item(by_stamp: dict, stamp: int):
    """Find the item stamped nearest to stamp within the scorer's pairing tolerance, else None."""
    found = stamp_cache(by_stamp).nearest(stamp)
    return None if found is None else found[1]


def read_captures(bag: Path, rig: Rig, *, floor: str, floor_cache: Path | None = None,
                  recording: Path | None = None) -> list[Capture]:
    """
    Read the bag's fisheye captures with their floor mask and plane from `floor`.

    `floor` is one of FLOORS.
    """
    from msg_adapters import array_to_image
    from msg_adapters import make_header
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import CompressedImage
    from sensor_msgs.msg import Image
    if floor not in FLOORS or (floor == 'recorded') != (recording is not None):
        raise ValueError(
            f'floor must be one of {FLOORS}, with a recording exactly when recorded; got {floor!r}'
        )
    images, masks, planes, sectors, depths = {}, {}, {}, {}, {}
    wanted = {topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED, topics.TRUTH_FLOOR_MASK,
              TRUTH_FLOOR_PLANE,
              topics.TRUTH_SECTORS, topics.DEPTH_IMAGE}
    for message in messages(bag, wanted):
        topic, stamp, raw, msg = message.topic, message.stamp_ns, message.data, message.msg
        if topic == topics.FISHEYE_COMPRESSED:
            images[stamp] = (raw, CompressedImage)
        elif topic == topics.FISHEYE_IMAGE:
            images[stamp] = (raw, Image)
        elif topic == topics.TRUTH_FLOOR_MASK:
            masks[stamp] = raw
        elif topic == TRUTH_FLOOR_PLANE:
            planes[stamp] = raw
        elif topic == topics.TRUTH_SECTORS:
            sectors[stamp] = raw
        else:
            depths[stamp] = msg
    if floor == 'pipeline':
        mask_arrays, planes = pipeline_floor(bag, rig, images, depths, floor_cache)
        masks = {s: serialize_message(array_to_image(m, 'mono8',
                                                     make_header(s, rig.fisheye.frame_id)))
                 for s, m in mask_arrays.items()}
    elif floor == 'recorded':
        masks, planes = recorded_floor(recording)
    truth = read_truth_doors(bag)
    out = []
    for stamp, image in sorted(images.items()):
        mask = masks.get(stamp)
        if mask is None:   # the node gets an all-zero mask then (per-capture protocol)
            mask = serialize_message(array_to_image(np.zeros((rig.fisheye.height,
                                                              rig.fisheye.width), np.uint8),
                                                    'mono8',
                                                    make_header(stamp, rig.fisheye.frame_id)))
        out.append(Capture(stamp, image, mask, nearest_item(planes, stamp), truth.get(stamp, []),
                           nearest_item(sectors, stamp)))
    return out


def recorded_floor(recording: Path) -> tuple[dict[int, bytes], dict[int, bytes]]:
    """
    Return a recorded replay's CDR /floor/expanded_mask and /floor/plane messages.

    The masks by fisheye stamp, the planes by depth stamp.
    """
    masks, planes = {}, {}
    for message in messages(recording, (topics.FLOOR_EXPANDED_MASK, topics.FLOOR_PLANE),
                            deserialise=False):
        (masks if message.topic == topics.FLOOR_EXPANDED_MASK
         else planes)[message.stamp_ns] = message.data
    return masks, planes


def pipeline_floor(bag: Path, rig: Rig, images: dict, depths: dict, cache: Path
                   | None) -> tuple[dict, dict]:
    """
    floor_plane + floor_expansion offline.

    Expanded masks by fisheye stamp, /floor/plane CDR bytes by depth stamp; read from / written to
    cache/<bag>.npz when a cache is given.
    """
    from guidance_nodes.floor_expansion.expander import FloorExpander
    from guidance_nodes.floor_plane import classify_depth
    from guidance_nodes.floor_plane import find_floor
    from guidance_nodes.geometry.camera_models import depth_model
    from guidance_nodes.geometry.floor_frame import footprint_transform
    from msg_adapters import colour_image_to_bgr
    from msg_adapters import depth_to_metres
    from msg_adapters import make_header
    from msg_adapters import matrix_to_transform
    from rclpy.serialization import deserialize_message
    from rclpy.serialization import serialize_message
    path = cache / f'{bag.name}.npz' if cache else None
    if path is not None and path.is_file():
        data = np.load(path)
        masks = {int(k[5:]): data[k] for k in data.files if k.startswith('mask_')}
        planes = {int(k[6:]): data[k].tobytes() for k in data.files if k.startswith('plane_')}
        return masks, planes
    model = depth_model(rig.depth)
    expander = FloorExpander(rig)
    plane_objs, depth_masks, obstacles, planes = {}, {}, {}, {}
    for stamp, msg in depths.items():
        depth_m = depth_to_metres(msg, rig.depth.depth_scale)
        plane, _reason = find_floor(depth_m, model)
        if plane is not None:
            plane_objs[stamp] = plane
            depth_masks[stamp], _points, obstacles[stamp] = classify_depth(depth_m, model, plane)
            header = make_header(stamp, rig.depth.frame_id)
            planes[stamp] = serialize_message(matrix_to_transform(footprint_transform(plane),
                                                                  header,
                                                                  topics.FOOTPRINT_FRAME))
    masks = {}
    for stamp, (raw, cls) in images.items():
        bgr = colour_image_to_bgr(deserialize_message(raw, cls))
        result = expander.expand(bgr, nearest_item(plane_objs, stamp),
                                 nearest_item(depth_masks, stamp),
                                 obstacle_points=nearest_item(obstacles, stamp))
        masks[stamp] = result.mask.view(np.uint8) * np.uint8(255)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(path, **{f'mask_{s}': m for s, m in masks.items()},
                            **{f'plane_{s}': np.frombuffer(b, np.uint8) for s,
                               b in planes.items()})
    return masks, planes

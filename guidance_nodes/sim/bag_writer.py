# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Write simulated samples to a rosbag2 folder (MCAP, zstd chunks) with its rig.yaml.

Topics: the contract's inputs (/depth/image_raw 16UC1, /depth/camera_info,
/fisheye/image_raw/compressed jpeg, /fisheye/camera_info), its ground truth
(/ground_truth/fisheye_floor_mask, /ground_truth/doors, /ground_truth/sectors) and one more
truth topic, /ground_truth/floor_plane (TransformStamped camera_depth_optical_frame ->
user_footprint of the true plane, stamped like the depth image it belongs to).
The bag is written to <out>.partial and renamed at the end, so a folder under the final name
is always complete; an existing folder is never overwritten.
"""
from __future__ import annotations

from dataclasses import dataclass
import json
import math
from pathlib import Path
import shutil
from typing import Iterable

from guidance_nodes import topics
from guidance_nodes.errors import GuidanceError
from guidance_nodes.rig import Rig
from guidance_nodes.rig import save_rig
from guidance_nodes.sim.generate import DepthSample
from guidance_nodes.sim.generate import FisheyeSample
from guidance_nodes.sim.truth import SECTOR_EDGES_DEG
import msg_adapters as ma
import numpy as np
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.rosbag2.enums import CompressionFormat
from rosbags.rosbag2.enums import CompressionMode
import yaml

TRUTH_FLOOR_PLANE = '/ground_truth/floor_plane'
T = ma.ROSBAGS

TOPIC_TYPES = {
    topics.DEPTH_IMAGE: 'sensor_msgs/msg/Image', topics.DEPTH_INFO: 'sensor_msgs/msg/CameraInfo',
    topics.FISHEYE_COMPRESSED: 'sensor_msgs/msg/CompressedImage',
    topics.FISHEYE_INFO: 'sensor_msgs/msg/CameraInfo',
    topics.TRUTH_FLOOR_MASK: 'sensor_msgs/msg/Image',
    topics.TRUTH_DOORS: 'visualization_msgs/msg/MarkerArray',
    topics.TRUTH_SECTORS: 'sensor_msgs/msg/LaserScan',
    TRUTH_FLOOR_PLANE: 'geometry_msgs/msg/TransformStamped'}


# custom data: JSON {"R": 3x3, "t": 3}
RENDERED_EXTRINSICS_KEY = 'guidance_sim.rendered_extrinsics'


def rendered_extrinsics_data(rig: Rig) -> dict[str, str]:
    """Return the custom data that records the extrinsics a bag was rendered with."""
    return {RENDERED_EXTRINSICS_KEY: json.dumps({'R': rig.R.tolist(), 't': rig.t.tolist()})}


def rendered_extrinsics(bag: Path) -> tuple[np.ndarray, np.ndarray] | None:
    """(R, t) a simulated bag was rendered with, when its metadata.yaml records them."""
    info = yaml.safe_load((Path(bag) / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    text = (info.get('custom_data') or {}).get(RENDERED_EXTRINSICS_KEY)
    if not text:
        return None
    data = json.loads(text)
    return np.asarray(data['R'], float), np.asarray(data['t'], float)


class BagExistsError(GuidanceError):
    """The output folder exists already; bags are never overwritten."""


@dataclass
class WriteSummary:
    path: Path
    depth_frames: int
    fisheye_frames: int


def door_markers(sample: FisheyeSample) -> object:
    """MarkerArray: one CUBE per true door, pose = centre of the opening at floor level."""
    header = ma.make_header(sample.stamp_ns, topics.FOOTPRINT_FRAME, types=T)
    markers = []
    for i, d in enumerate(sample.doors):
        closed = d.door.state == 'closed'
        markers.append(T.new(
            'visualization_msgs/msg/Marker', header=header, ns=f'door_{d.door.state}', id=i,
            type=1, action=0, pose=ma.matrix_to_pose(d.T_footprint_door, types=T),
            scale=T.new('geometry_msgs/msg/Vector3', x=float(d.door.thickness_m),
                        y=float(d.door.width_m), z=float(d.door.height_m)),
            color=T.new('std_msgs/msg/ColorRGBA', r=0.1 if closed else 1.0, g=0.9 if closed
                        else 0.6,
                        b=0.2, a=0.6)))
    return T.new('visualization_msgs/msg/MarkerArray', markers=markers)


def sector_scan(sample: FisheyeSample) -> object:
    header = ma.make_header(sample.stamp_ns, topics.FOOTPRINT_FRAME, types=T)
    first = 0.5 * sum(SECTOR_EDGES_DEG[0])
    return ma.ranges_to_scan(np.asarray(sample.sectors_m, np.float32), math.radians(first),
                             math.radians(36.0), 20.0, header, types=T)


def _messages(sample: DepthSample | FisheyeSample, rig: Rig, *, jpeg_quality: int):
    """(topic, message) pairs of one sample."""
    if isinstance(sample, DepthSample):
        header = ma.make_header(sample.stamp_ns, rig.depth.frame_id, types=T)
        yield topics.DEPTH_IMAGE, ma.array_to_image(sample.depth_units, '16UC1', header, types=T)
        yield topics.DEPTH_INFO, ma.camera_info_from_rig(rig.depth, header, types=T)
        yield TRUTH_FLOOR_PLANE, ma.matrix_to_transform(sample.T_depth_footprint, header,
                                                        topics.FOOTPRINT_FRAME, types=T)
        return
    header = ma.make_header(sample.stamp_ns, rig.fisheye.frame_id, types=T)
    yield topics.FISHEYE_COMPRESSED, ma.bgr_to_compressed(sample.bgr, header, fmt='jpeg',
                                                          quality=jpeg_quality, types=T)
    yield topics.FISHEYE_INFO, ma.camera_info_from_rig(rig.fisheye, header, types=T)
    yield topics.TRUTH_FLOOR_MASK, ma.array_to_image(sample.floor_mask, 'mono8', header, types=T)
    yield topics.TRUTH_DOORS, door_markers(sample)
    yield topics.TRUTH_SECTORS, sector_scan(sample)


def write_bag(out: Path, samples: Iterable[DepthSample | FisheyeSample], rig: Rig, *,
              jpeg_quality: int = 85, custom_data: dict[str, str] | None = None,
              on_sample=None, file_rig: Rig | None = None) -> WriteSummary:
    """
    Write samples (in stamp order) to the rosbag2 folder out, plus out/rig.yaml.

    file_rig: the rig written to rig.yaml when it is not the one the samples were rendered with
    (a calibration case); its intrinsics must be rig's, which the camera infos carry.
    """
    out = Path(out)
    if out.exists():
        raise BagExistsError(
            f'{out} exists already; not overwriting it (remove it or choose another --out)'
        )
    # Written under a hidden work folder with the final name (the .mcap file is named after
    # the folder), then moved into place.
    work = out.with_name(f'.{out.name}.partial')
    if work.exists():
        shutil.rmtree(work)   # our own leftover from an interrupted run, never a finished bag
    partial = work / out.name
    store = T.typestore
    writer = Writer(partial, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    for key, value in (custom_data or {}).items():
        writer.set_custom_data(key, value)
    counts = {DepthSample: 0, FisheyeSample: 0}
    try:
        writer.open()
        connections = {topic: writer.add_connection(topic, msgtype, typestore=store)
                       for topic, msgtype in TOPIC_TYPES.items()}
        for sample in samples:
            for topic, msg in _messages(sample, rig, jpeg_quality=jpeg_quality):
                writer.write(connections[topic], sample.stamp_ns,
                             store.serialize_cdr(msg, TOPIC_TYPES[topic]))
            counts[type(sample)] += 1
            if on_sample is not None:
                on_sample(sample)
        writer.close()
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    save_rig(file_rig or rig, partial / 'rig.yaml')
    partial.rename(out)
    work.rmdir()
    return WriteSummary(out, counts[DepthSample], counts[FisheyeSample])

# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Test helpers for the launcher: a tiny real rosbag2 folder and the environment of child nodes."""
from __future__ import annotations

import os
from pathlib import Path
import shutil
import sys

import cv2
from guidance_nodes import paths
import numpy as np
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.rosbag2.enums import CompressionFormat
from rosbags.rosbag2.enums import CompressionMode
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

HERE = Path(__file__).resolve().parent
TS = get_typestore(Stores.ROS2_JAZZY)
FRAME_PERIOD_NS = 66_666_667   # 15 Hz
FIRST_STAMP_NS = 1_700_000_000_000_000_000


def _header(stamp_ns: int, frame_id: str):
    Header, Time = TS.types['std_msgs/msg/Header'], TS.types['builtin_interfaces/msg/Time']
    sec, nanosec = divmod(stamp_ns, 1_000_000_000)
    return Header(stamp=Time(sec=sec, nanosec=nanosec), frame_id=frame_id)


def _camera_info(stamp_ns: int, frame_id: str, width: int, height: int):
    CameraInfo, RegionOfInterest = (
        TS.types['sensor_msgs/msg/CameraInfo'], TS.types['sensor_msgs/msg/RegionOfInterest'],)
    k = np.array([570.3, 0, 319.5, 0, 570.3, 239.5, 0, 0, 1], dtype=np.float64)
    return CameraInfo(header=_header(stamp_ns, frame_id), height=height, width=width,
                      distortion_model='plumb_bob',
                      d=np.zeros(5), k=k, r=np.eye(3).ravel(), p=np.zeros(12), binning_x=0,
                      binning_y=0,
                      roi=RegionOfInterest(x_offset=0, y_offset=0, height=0, width=0,
                                           do_rectify=False))


def depth_frame(i: int) -> np.ndarray:
    """
    Make a 640x480 16UC1 frame in millimetres.

    A floor-like ramp, far rows (top) deeper, a hole of zeros.
    """
    rows = np.linspace(3500, 900, 480, dtype=np.float32)[:, None] + 10 * i
    depth = np.broadcast_to(rows, (480, 640)).astype(np.uint16).copy()
    depth[:40, :40] = 0
    return depth


def fisheye_frame(i: int) -> np.ndarray:
    img = np.zeros((960, 1280, 3), np.uint8)
    img[480:] = (90, 110, 130)
    cv2.putText(img, f'frame {i}', (500, 300), cv2.FONT_HERSHEY_SIMPLEX, 3, (255, 255, 255), 5)
    return img


def write_tiny_bag(path: Path, *, frames: int = 4, compressed: bool = True,
                   storage: StoragePlugin = StoragePlugin.SQLITE3, with_rig: bool = True,
                   depth_offset_ns: int = 0, compression: str = 'none') -> list[int]:
    """
    Write a real rosbag2 folder of `frames` 16UC1 depth + fisheye (jpeg or bgr8) frames.

    Depth and fisheye frames share stamps. Returns the fisheye stamps. depth_offset_ns shifts depth
    stamps (unsynchronised rigs); compression 'message' or 'file' writes a zstd-compressed bag.
    """
    Image, CompressedImage = (
        TS.types['sensor_msgs/msg/Image'], TS.types['sensor_msgs/msg/CompressedImage'],)
    writer = Writer(path, version=9, storage_plugin=storage)
    if compression != 'none':
        writer.set_compression(CompressionMode[compression.upper()], CompressionFormat.ZSTD)
    writer.open()
    conns = {
        '/depth/image_raw': writer.add_connection('/depth/image_raw', 'sensor_msgs/msg/Image',
                                                  typestore=TS),
        '/depth/camera_info': writer.add_connection('/depth/camera_info',
                                                    'sensor_msgs/msg/CameraInfo', typestore=TS),
    }
    fisheye_topic = '/fisheye/image_raw/compressed' if compressed else '/fisheye/image_raw'
    fisheye_type = 'sensor_msgs/msg/CompressedImage' if compressed else 'sensor_msgs/msg/Image'
    conns[fisheye_topic] = writer.add_connection(fisheye_topic, fisheye_type, typestore=TS)
    stamps = []
    for i in range(frames):
        stamp = FIRST_STAMP_NS + i * FRAME_PERIOD_NS
        stamps.append(stamp)
        dstamp = stamp + depth_offset_ns
        depth = depth_frame(i)
        dmsg = Image(header=_header(dstamp, 'camera_depth_optical_frame'), height=480, width=640,
                     encoding='16UC1',
                     is_bigendian=0, step=1280, data=depth.view(np.uint8).ravel())
        writer.write(conns['/depth/camera_info'], dstamp,
                     TS.serialize_cdr(_camera_info(dstamp, 'camera_depth_optical_frame', 640, 480),
                                      'sensor_msgs/msg/CameraInfo'))
        writer.write(conns['/depth/image_raw'], dstamp,
                     TS.serialize_cdr(dmsg, 'sensor_msgs/msg/Image'))
        bgr = fisheye_frame(i)
        header = _header(stamp, 'fisheye_optical_frame')
        if compressed:
            ok, jpeg = cv2.imencode('.jpg', bgr, [cv2.IMWRITE_JPEG_QUALITY, 85])
            assert ok
            fmsg = CompressedImage(header=header, format='jpeg', data=jpeg.ravel())
        else:
            fmsg = Image(header=header, height=960, width=1280, encoding='bgr8', is_bigendian=0,
                         step=3840,
                         data=bgr.ravel())
        writer.write(conns[fisheye_topic], stamp + 1_000_000, TS.serialize_cdr(fmsg, fisheye_type))
    writer.close()
    if with_rig:
        shutil.copyfile(paths.default_rig_file(), path / 'rig.yaml')
    return stamps


def child_env() -> dict[str, str]:
    """Our environment (DDS isolation of test/conftest.py) plus this folder for the fake nodes."""
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join([str(HERE), str(paths.source_root()),
                                         env.get('PYTHONPATH', '')])
    return env


def launcher_cmd(*args: str) -> list[str]:
    return [sys.executable, '-m', 'guidance_nodes.launcher.cli', *args]


def process_gone(pid: int) -> bool:
    """Tell whether pid no longer runs (absent, or a zombie waiting to be reaped)."""
    try:
        state = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return True
    return state in ('Z', 'X')


def descendants(pid: int) -> list[int]:
    """Every process below pid, found through /proc/<pid>/task/*/children."""
    found, todo = [], [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f'/proc/{parent}/task').glob('*'):
            try:
                kids = [int(k) for k in (task / 'children').read_text().split()]
            except (FileNotFoundError, ProcessLookupError):
                continue
            found += kids
            todo += kids
    return found

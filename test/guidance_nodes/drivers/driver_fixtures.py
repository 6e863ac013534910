# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test helpers of the driver tests: a scripted FrameSource, a small real bag, a probe process.

Imported by path from test/guidance_nodes/{drivers,nodes,launcher} (see import_fixtures()).
"""
from __future__ import annotations

import os
from pathlib import Path
import pickle
import subprocess
import sys
import threading
import time

import cv2
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np

PROBE = Path(__file__).with_name('driver_probe.py')


class ScriptedSource:
    """
    FrameSource test double: frames, then an unplugged camera for outage_s, then more frames.

    Nothing is read before go() is called (so a subscriber can connect first). After the last
    frame, read() waits until end() and then reports the camera gone.
    """

    def __init__(self, before: list[np.ndarray], after: list[np.ndarray], *, outage_s: float,
                 fps: float = 30.0, name: str = 'scripted camera') -> None:
        self.before, self.after = list(before), list(after)
        self.outage_s, self.period_s, self.name = outage_s, 1.0 / fps, name
        self.emitted: list[tuple[int, np.ndarray]] = []
        self.opens = 0
        self.failed_opens: list[float] = []   # monotonic times of refused reconnection attempts
        self.closes = 0
        self._queue = list(self.before)
        self._outage_until: float | None = None
        self._unplugged = False
        self._go, self._end = threading.Event(), threading.Event()

    def go(self) -> None:
        self._go.set()

    def end(self) -> None:
        self._end.set()

    def open(self) -> None:  # noqa: A003  (the Source protocol's method name)
        if self._outage_until is not None and time.monotonic() < self._outage_until:
            self.failed_opens.append(time.monotonic())
            raise SourceUnavailable('no device (scripted: still unplugged)')
        if self._unplugged:                  # plugged back in: the second part of the script
            self._unplugged, self._queue = False, list(self.after)
        self.opens += 1

    def read(self) -> tuple[int, np.ndarray]:
        while not self._go.wait(0.05):
            if self._end.is_set():
                raise SourceUnavailable('ended')
        if self._unplugged:
            raise SourceUnavailable('read on a closed device')
        if not self._queue:
            if self.before and self._outage_until is None:   # first part done: pull the cable
                self._outage_until = time.monotonic() + self.outage_s
                self._unplugged = True
                raise SourceUnavailable('USB cable pulled (scripted)')
            self._end.wait()
            raise SourceUnavailable('ended')
        time.sleep(self.period_s)
        frame = self._queue.pop(0)
        stamp_ns = time.time_ns()
        self.emitted.append((stamp_ns, frame))
        return stamp_ns, frame

    def close(self) -> None:
        self.closes += 1


def depth_frames(count: int, *, seed: int, width: int = 640,
                 height: int = 480) -> list[np.ndarray]:
    """uint16 mm frames with no-return zeros and the full value range (catches byte-order bugs)."""
    rng = np.random.default_rng(seed)
    frames = []
    for _ in range(count):
        depth = rng.integers(0, 65535, size=(height, width), dtype=np.uint16, endpoint=True)
        depth[rng.random((height, width)) < 0.1] = 0
        frames.append(depth)
    return frames


def colour_frames(count: int, *, seed: int, width: int = 1280,
                  height: int = 960) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.integers(0, 256, size=(height, width, 3), dtype=np.uint8) for _ in range(count)]


def real_frames() -> tuple[np.ndarray, np.ndarray] | None:
    """Load a real depth frame (mm, 640x480) and a real fisheye image cut to the rig's 1280x960."""
    depth = cv2.imread(str(paths.real_data('cape_tunnel') / 'depth_0.png'), cv2.IMREAD_UNCHANGED)
    fisheye = cv2.imread(str(paths.real_data('ocam_corridor_komatsu') / 'img0.jpg'),
                         cv2.IMREAD_COLOR)
    if depth is None or fisheye is None:
        return None
    fisheye = cv2.resize(fisheye[200:1400], (1280, 960), interpolation=cv2.INTER_AREA)   # 4:3 band
    return depth, fisheye


def write_input_bag(
    path: Path,
    *,
    captures: int,
    fps: float,
    rig_file: Path | None = None,
    start_ns: int = 1_700_000_000_000_000_000,
) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """
    Write a rosbag2 folder of the contract's inputs from real frames, and its rig.yaml.

    The frames are shifted per capture. Depth and fisheye of one capture share a stamp (a
    synchronised rig). Returns the captures.
    """
    from guidance_nodes.rig import load_rig
    from msg_adapters import array_to_image
    from msg_adapters import camera_info_from_rig
    from msg_adapters import make_header
    from msg_adapters import ROSBAGS
    from rosbags.rosbag2 import Writer
    frames = real_frames()
    if frames is None:
        raise FileNotFoundError(f"real frames not found in {paths.real_data('cape_tunnel')} or "
                                f"{paths.real_data('ocam_corridor_komatsu')}")
    depth0, fisheye0 = frames
    rig_file = rig_file or paths.default_rig_file()
    rig = load_rig(rig_file)
    store = ROSBAGS.typestore
    written = []
    with Writer(path, version=9) as writer:
        conns = {t: writer.add_connection(t, m, typestore=store) for t, m in (
            (topics.DEPTH_IMAGE, 'sensor_msgs/msg/Image'), (topics.DEPTH_INFO,
                                                            'sensor_msgs/msg/CameraInfo'),
            (topics.FISHEYE_IMAGE, 'sensor_msgs/msg/Image'), (topics.FISHEYE_INFO,
                                                              'sensor_msgs/msg/CameraInfo'))}
        for i in range(captures):
            stamp_ns = start_ns + int(round(i * 1e9 / fps))
            depth, fisheye = np.roll(depth0, 4 * i, axis=1), np.roll(fisheye0, 8 * i, axis=1)
            dh, fh = (make_header(stamp_ns, rig.depth.frame_id, types=ROSBAGS),
                      make_header(stamp_ns, rig.fisheye.frame_id, types=ROSBAGS))
            for topic, msg in ((topics.DEPTH_INFO,
                                camera_info_from_rig(rig.depth, dh, types=ROSBAGS)),
                               (topics.DEPTH_IMAGE, array_to_image(depth, '16UC1', dh,
                                                                   types=ROSBAGS)),
                               (topics.FISHEYE_INFO,
                                camera_info_from_rig(rig.fisheye, fh, types=ROSBAGS)),
                               (topics.FISHEYE_IMAGE, array_to_image(fisheye, 'bgr8', fh,
                                                                     types=ROSBAGS))):
                writer.write(conns[topic], stamp_ns,
                             bytes(store.serialize_cdr(msg, msg.__msgtype__)))
            written.append((stamp_ns, depth, fisheye))
    (path / 'rig.yaml').write_bytes(Path(rig_file).read_bytes())
    return written


class Probe:
    """driver_probe.py in its own process: subscribes, records, writes a pickle when done."""

    def __init__(self, tmp: Path, *, image_topic: str, info_topic: str, node: str,
                 expect_images: int,
                 timeout_s: float, compressed: bool = False, linger_s: float = 0.5,
                 until_rejected: int = 0) -> None:
        self.out, self.ready = tmp / 'probe.pkl', tmp / 'probe.ready'
        argv = [sys.executable, str(PROBE), '--out', str(self.out), '--ready', str(self.ready),
                '--image-topic', image_topic, '--info-topic', info_topic, '--node', node,
                '--expect', str(expect_images), '--timeout', str(timeout_s), '--linger',
                str(linger_s),
                '--until-rejected', str(until_rejected)]
        if compressed:
            argv.append('--compressed')
        self.process = subprocess.Popen(argv, env=dict(os.environ), stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT)

    def wait_ready(self, timeout_s: float = 30.0) -> None:
        deadline = time.monotonic() + timeout_s
        while not self.ready.exists():
            if self.process.poll() is not None:
                raise RuntimeError(f'probe ended early: {self.process.stdout.read().decode()}')
            if time.monotonic() > deadline:
                raise TimeoutError('the probe did not see the publishers')
            time.sleep(0.05)

    def result(self, timeout_s: float = 60.0) -> dict:
        output, _ = self.process.communicate(timeout=timeout_s)
        assert self.process.returncode == 0, output.decode()
        with open(self.out, 'rb') as handle:
            return pickle.load(handle)

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


def image_array(record: dict) -> np.ndarray:
    """Return the pixels of a probe image record (16UC1 or bgr8, little-endian, unpadded)."""
    dtype = np.uint16 if record['encoding'] == '16UC1' else np.uint8
    channels = 3 if record['encoding'] == 'bgr8' else 1
    assert record['step'] == record['width'] * channels * np.dtype(dtype).itemsize
    shape = (record['height'], record['width']) + ((channels,) if channels > 1 else ())
    return np.frombuffer(record['data'], dtype=dtype).reshape(shape)

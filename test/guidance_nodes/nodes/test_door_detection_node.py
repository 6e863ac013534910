# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
door_detection as a real process over real DDS.

The test process plays the fisheye driver, floor_plane and floor_expansion for synthetic
captures of a room with a closed and an open door, and checks that every expanded mask is
answered by one PoseArray and one MarkerArray stamped by it: the doors where they are once
verified in two captures (the tracker), each marker's id the same from capture to capture,
empty arrays for a mask without floor, a malformed mask or a mask whose image never comes
(reported on /diagnostics), in whatever order the inputs arrive, raw or compressed.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.rig import save_rig
from msg_adapters import array_to_image
from msg_adapters import bgr_to_compressed
from msg_adapters import make_header
from msg_adapters import matrix_to_transform
from msg_adapters import pose_array_to_matrices
from msg_adapters import stamp_to_ns
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'doors'))
import door_scenes as synthetic  # noqa: E402, I100  (a sibling helper, after its sys.path line)

RELIABLE = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
STAMP0 = 1_700_000_500_000_000_000
PRIME_NS = 150_000_000       # one capture before (the node answers at most 7.5 captures a second)
# A reliable sample whose fragment is lost is repaired at Fast DDS's next heartbeat (3 s by
# default): a loaded CI machine delivered a first image after its mask had waited 3 s, so the
# capture went without doors and the next one was not confirmed. The wait is no speed claim here.
INPUT_WAIT_S = 10.0


@pytest.fixture(scope='module')
def room():
    scene, truth = synthetic.doors_scene()
    img, mask = synthetic.render(scene, synthetic.RIG, synthetic.PLANE)
    return img, mask, truth


class Harness:
    """The node under test (a subprocess) and a feeder/watcher node in this process."""

    def __init__(self, rig_file: Path) -> None:
        exe = str(Path(sys.executable).parent / 'door_detection')
        self.proc = subprocess.Popen(
            [exe, '--ros-args', '--params-file', str(paths.config_dir() / 'door_detection.yaml'),
             '-p', f'rig_file:={rig_file}', '-p', f'input_wait_s:={INPUT_WAIT_S}'],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('door_detection_test_feeder', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        pub = self.node.create_publisher
        self.pubs = {'image': pub(Image, topics.FISHEYE_IMAGE, RELIABLE),
                     'compressed': pub(CompressedImage, topics.FISHEYE_COMPRESSED, RELIABLE),
                     'plane': pub(TransformStamped, topics.FLOOR_PLANE, RELIABLE),
                     'mask': pub(Image, topics.FLOOR_EXPANDED_MASK, RELIABLE)}
        self.poses: dict[int, PoseArray] = {}
        self.markers: dict[int, MarkerArray] = {}
        self.diagnostics: list = []
        sub = self.node.create_subscription
        sub(PoseArray, topics.DOOR_POSES,
            lambda m: self.poses.setdefault(stamp_to_ns(m.header.stamp), m), RELIABLE)
        sub(MarkerArray, topics.DOOR_MARKERS, self._on_markers, RELIABLE)
        sub(DiagnosticArray, topics.DIAGNOSTICS, self.diagnostics.append, RELIABLE)

    def _on_markers(self, msg: MarkerArray) -> None:
        self.markers.setdefault(stamp_to_ns(msg.markers[0].header.stamp), msg)

    def spin_until(self, predicate, timeout_s: float = 30.0) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            assert self.proc.poll() is None, f'door_detection exited: {self.proc.stdout.read()}'
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def wait_connected(self) -> None:
        ok = self.spin_until(lambda: all(p.get_subscription_count() > 0
                                         for p in self.pubs.values())
                             and self.node.count_publishers(topics.DOOR_POSES) > 0
                             and self.node.count_publishers(topics.DOOR_MARKERS) > 0, 60.0)
        assert ok, 'door_detection did not come up'

    def send(self, stamp_ns: int, *, image=None, mask=None, plane: bool = True,
             compressed: bool = False,
             order: tuple[str, ...] = ('image', 'plane', 'mask')) -> None:
        fisheye = make_header(stamp_ns, topics.FISHEYE_FRAME)
        for what in order:
            if what == 'image' and image is not None:
                if compressed:
                    self.pubs['compressed'].publish(bgr_to_compressed(image, fisheye, fmt='png'))
                else:
                    self.pubs['image'].publish(array_to_image(image, 'bgr8', fisheye))
            elif what == 'plane' and plane:
                T = footprint_transform(synthetic.PLANE)
                self.pubs['plane'].publish(
                    matrix_to_transform(
                        T, make_header(stamp_ns, topics.DEPTH_FRAME), topics.FOOTPRINT_FRAME
                    )
                )
            elif what == 'mask' and mask is not None:
                self.pubs['mask'].publish(mask)

    def answered(self, stamp_ns: int) -> bool:
        return stamp_ns in self.poses and stamp_ns in self.markers

    def rejections(self) -> list[str]:
        out = []
        for d in self.diagnostics:
            for st in d.status:
                values = {kv.key: kv.value for kv in st.values}
                if st.name.startswith('door_detection') and values.get('last_rejection'):
                    out.append(values['last_rejection'])
        return out

    def close(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


@pytest.fixture(scope='module')
def harness(tmp_path_factory):
    rig_file = tmp_path_factory.mktemp('rig') / 'rig.yaml'
    save_rig(synthetic.RIG, rig_file)
    h = Harness(rig_file)
    try:
        h.wait_connected()
        yield h
    finally:
        h.close()


def _mask_msg(stamp_ns: int, mask: np.ndarray) -> Image:
    return array_to_image(mask, 'mono8', make_header(stamp_ns, topics.FISHEYE_FRAME))


def _check_doors(h: Harness, stamp_ns: int, truth) -> None:
    poses = pose_array_to_matrices(h.poses[stamp_ns])
    assert h.poses[stamp_ns].header.frame_id == topics.FOOTPRINT_FRAME
    assert len(poses) == len(truth), f'rejections so far: {h.rejections()}'
    for xy, yaw in truth:
        near = [T for T in poses if math.dist(T[:2, 3], xy) < 0.2]
        assert near, f'no door near {xy}: {poses[:, :2, 3]}'
        assert abs(math.atan2(near[0][1, 0], near[0][0, 0]) - yaw) < math.radians(6)
        assert near[0][2, 3] == 0.0
    markers = h.markers[stamp_ns].markers
    assert markers[0].action == 3                                  # DELETEALL first
    cubes = [m for m in markers[1:] if m.type == 1 and m.action == 0]
    assert len(cubes) == len(truth)
    for m in cubes:
        assert m.header.frame_id == topics.FOOTPRINT_FRAME
        assert (
            m.scale.x == pytest.approx(0.12) and 0.7 < m.scale.y < 1.1 and 1.95 < m.scale.z < 2.15
        )


def _prime(h: Harness, stamp_ns: int, img, mask) -> None:
    """
    Send a capture of the room PRIME_NS before stamp_ns and wait for its answer.

    The doors are confirmed by the next one.
    """
    before = stamp_ns - PRIME_NS
    h.send(before, image=img, mask=_mask_msg(before, mask))
    assert h.spin_until(lambda: h.answered(before)), 'no answer to a full capture'


def _ids(h: Harness, stamp_ns: int) -> list[int]:
    return sorted(m.id for m in h.markers[stamp_ns].markers[1:])


def test_a_door_verified_in_consecutive_captures_is_published(harness, room):
    img, mask, truth = room
    stamps = [STAMP0 + k * PRIME_NS for k in range(3)]
    for stamp in stamps:
        harness.send(stamp, image=img, mask=_mask_msg(stamp, mask))
        assert harness.spin_until(lambda: harness.answered(stamp)), 'no answer to a full capture'
    assert len(harness.poses[stamps[0]].poses) == 0              # seen once: not confirmed yet
    assert [m.action for m in harness.markers[stamps[0]].markers] == [3]
    for stamp in stamps[1:]:
        _check_doors(harness, stamp, truth)
    assert _ids(harness, stamps[1]) == _ids(harness,
                                            stamps[2]) and len(set(_ids(harness, stamps[1]))) == 2


def test_mask_before_its_image_and_plane_still_pairs(harness, room):
    img, mask, truth = room
    stamp = STAMP0 + 1_000_000_000
    _prime(harness, stamp, img, mask)
    harness.send(stamp, image=img, mask=_mask_msg(stamp, mask), order=('mask', 'plane', 'image'))
    assert harness.spin_until(lambda: harness.answered(stamp))
    _check_doors(harness, stamp, truth)


def test_compressed_fisheye_images_work(harness, room):
    img, mask, truth = room
    stamp = STAMP0 + 2_000_000_000
    _prime(harness, stamp, img, mask)
    harness.send(stamp, image=img, mask=_mask_msg(stamp, mask), compressed=True)
    assert harness.spin_until(lambda: harness.answered(stamp))
    _check_doors(harness, stamp, truth)


def test_no_floor_gives_empty_arrays_at_once(harness, room):
    img, mask, _ = room
    stamp = STAMP0 + 3_000_000_000
    harness.send(stamp, mask=_mask_msg(stamp, np.zeros_like(mask)), plane=False)
    assert harness.spin_until(lambda: harness.answered(stamp), 10.0)
    assert len(harness.poses[stamp].poses) == 0
    # only DELETEALL: stale doors go
    assert [m.action for m in harness.markers[stamp].markers] == [3]


def test_bad_inputs_are_answered_and_reported(harness, room):
    img, mask, truth = room
    bad = STAMP0 + 4_000_000_000
    wrong = array_to_image(np.zeros((*mask.shape, 3), np.uint8), 'bgr8',
                           make_header(bad, topics.FISHEYE_FRAME))
    harness.send(bad, image=img, mask=wrong)
    lonely = bad + 200_000_000                          # a mask with floor whose image never comes
    harness.send(lonely, mask=_mask_msg(lonely, mask))
    assert harness.spin_until(lambda: harness.answered(bad) and harness.answered(lonely),
                              INPUT_WAIT_S + 20.0)
    assert len(harness.poses[bad].poses) == 0 and len(harness.poses[lonely].poses) == 0
    assert harness.spin_until(lambda: any('no fisheye image' in r for r in harness.rejections()),
                              10.0), \
        harness.rejections()
    after = lonely + 2 * PRIME_NS                       # and it keeps working
    _prime(harness, after, img, mask)
    harness.send(after, image=img, mask=_mask_msg(after, mask))
    assert harness.spin_until(lambda: harness.answered(after))
    _check_doors(harness, after, truth)


def test_at_most_max_rate_hz_captures_a_second_of_stamp_time(harness, room):
    img, mask, truth = room
    first = STAMP0 + 6_000_000_000
    _prime(harness, first, img, mask)
    # the next capture of a 15 Hz camera: skipped
    close = first + 66_000_000
    later = first + 134_000_000                         # a 7.5 Hz period on: answered
    for stamp in (first, close, later):
        harness.send(stamp, image=img, mask=_mask_msg(stamp, mask))
        assert harness.spin_until(lambda: harness.answered(stamp), 10.0 if stamp != close
                                  else 3.0) == (stamp != close)
    _check_doors(harness, later, truth)

    def skipped() -> bool:
        return any(kv.key == 'skipped_by_max_rate' and int(kv.value) >= 1
                   for d in harness.diagnostics for st in d.status for kv in st.values)
    assert harness.spin_until(skipped, 10.0)
